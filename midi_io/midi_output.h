// MidiOutput: messages out to a MIDI destination port (a synth, or kenban's own input), as
// `kenban send` needs them. With JACK it creates its own port (e.g. "kenban-send:out") and
// connects it to the destination; with ALSA it subscribes to it.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "midi_io/midi_ports.h"
#include "midi_io/status.h"

namespace kenban::midi {

struct MidiOutputConfig {
  MidiApi api = MidiApi::Default;
  std::string clientName = "kenban-send";
  std::string portName = "out";
  std::string destination;  // number, name or part of a name (midi_ports.h matchPort)
  double waitSec = 3.0;     // how long to wait for the destination to appear
};

class MidiOutput {
 public:
  MidiOutput();
  ~MidiOutput();
  MidiOutput(const MidiOutput&) = delete;
  MidiOutput& operator=(const MidiOutput&) = delete;

  // Opens the client and connects to the destination, polling for it every 50 ms up to waitSec.
  // The error names the destination asked for and lists the ports there are.
  Status open(const MidiOutputConfig& config);
  // Sends one complete message now.
  Status send(std::span<const std::uint8_t> message);
  // Waits `drainSec` for queued messages to leave (JACK sends them on its next cycle), then closes.
  void close(double drainSec = 0.05);

  const std::string& destination() const { return destination_; }  // full name once open
  MidiApi api() const { return api_; }

 private:
  struct Rt;
  std::unique_ptr<Rt> rt_;
  std::string destination_;
  MidiApi api_ = MidiApi::Default;
};

}  // namespace kenban::midi
