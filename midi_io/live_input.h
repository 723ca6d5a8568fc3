// LiveInput: a MIDI keyboard (or any MIDI source port) as a stream of stamped events in an event
// ring, that follows the device as it goes and comes back. Sections: configuration, connection
// reports, the live input.
//
// Threads: RtMidi calls the input callback on its own thread (ALSA's input thread, JACK's process
// thread). The callback stamps the message with steady_clock, normalises it (midi_event.h) and
// pushes it into the ring: no allocation, no lock, no output. Everything else (start, poll, stop)
// runs on one control thread, usually the one that drains the ring.
//
// Connection: poll() rescans the ports every rescanPeriodNs, and at once after a USB hot-plug
// event. When the connected port vanishes the input reports it and waits, the ring and whatever
// drains it going on; when a port of the same name appears it connects again and reports that.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "midi_io/event_ring.h"
#include "midi_io/midi_ports.h"
#include "midi_io/status.h"
#include "midi_io/usb_devices.h"

namespace kenban::midi {

// --- configuration -----------------------------------------------------------------------------
struct LiveInputConfig {
  MidiApi api = MidiApi::Default;
  std::string clientName = "kenban";          // our client's name (JACK: "kenban:in")
  std::string portName = "in";                // our input port's name
  std::string source;                         // the port to open: number, name or part of a name;
                                              // empty = none (listen only)
  bool listen = false;                        // open our own port at start so that others can connect
  std::uint16_t sourceId = 1;                 // written into every event
  std::int64_t rescanPeriodNs = 250'000'000;  // the fallback when hot-plug is not available
  bool usbHotplug = true;                     // rescan at once on USB arrivals and departures
};

// --- connection reports ------------------------------------------------------------------------
enum class InputState {
  Closed,     // not started, or stopped
  Waiting,    // started; the source has not appeared yet (or none was asked for)
  Connected,  // receiving from the source
  Lost,       // the source vanished; waiting for a port of the same name
};
const char* inputStateName(InputState s);

struct InputEvent {
  enum class Kind { Connected, Disconnected, Reconnected, Error };
  Kind kind = Kind::Connected;
  std::string port;     // the port concerned (full name)
  std::string message;  // in words, for the status line
  std::int64_t timeNs = 0;
};

struct LiveInputStats {
  std::uint64_t pushed = 0;         // events in the ring
  std::uint64_t overflow = 0;       // events lost to a full ring
  std::uint64_t activeSensing = 0;  // 0xFE dropped
  std::uint64_t clock = 0;          // 0xF8 dropped
  std::uint64_t truncated = 0;      // SysEx cut to kMaxEventBytes
  std::uint64_t malformed = 0;      // stray data bytes, wrong lengths: dropped
  std::uint64_t reconnects = 0;
};

// --- the live input ----------------------------------------------------------------------------
class LiveInput {
 public:
  // `ring` must outlive this input; the input is its only producer while started.
  LiveInput(EventRing& ring, LiveInputConfig config);
  ~LiveInput();
  LiveInput(const LiveInput&) = delete;
  LiveInput& operator=(const LiveInput&) = delete;

  // Opens the client (and our own port when listening) and connects to the source when it is
  // there; when it is not, the input waits for it (state Waiting). An error when MIDI cannot be
  // opened at all.
  Status start(std::int64_t nowNs);
  // Rescans when due and (re)connects; returns what happened since the last call (or start).
  std::vector<InputEvent> poll(std::int64_t nowNs);
  void stop();

  InputState state() const { return state_; }
  MidiApi api() const { return usedApi_; }                    // the API in use (Alsa or Jack) once started
  const std::string& connectedPort() const { return port_; }  // full name, empty if none
  LiveInputStats stats() const;
  bool hotplugActive() const { return hotplug_.running(); }
  // Why USB hot-plug is not watched (then only the periodic rescan finds returning devices).
  const Status& hotplugStatus() const { return hotplugStatus_; }

  // Steady-clock time now, in the events' unit.
  static std::int64_t nowNs();

 private:
  struct Rt;      // RtMidi objects (kept out of this header)
  struct Shared;  // what the callback touches

  void rescan(std::int64_t nowNs, std::vector<InputEvent>& out);
  bool connect(std::size_t index, const std::string& name, std::vector<InputEvent>& out, std::int64_t nowNs);

  EventRing& ring_;
  LiveInputConfig config_;
  std::unique_ptr<Shared> shared_;
  std::unique_ptr<Rt> rt_;
  UsbHotplugWatch hotplug_;
  Status hotplugStatus_;
  std::uint64_t hotplugSeen_ = 0;
  InputState state_ = InputState::Closed;
  MidiApi usedApi_ = MidiApi::Default;
  std::string port_;        // full name of the connected port
  std::string stableName_;  // what a returning port must be called (set on first connect)
  std::int64_t nextScanNs_ = 0;
  std::uint64_t reconnects_ = 0;
  std::vector<InputEvent> pending_;  // from start(), returned by the first poll
};

}  // namespace kenban::midi
