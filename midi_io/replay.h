// Replay: a Standard MIDI File played into an event ring at the wall-clock times of its events, so
// that downstream it cannot be told apart from a keyboard (or, on a virtual clock, as fast as the
// consumer takes the events, stamped with the times they would have had). Also the schedule that
// `kenban send` plays to a MIDI port. Sections: the schedule, the replay source.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "midi_io/event_ring.h"
#include "midi_io/smf.h"
#include "midi_io/status.h"

namespace kenban::midi {

// --- the schedule ------------------------------------------------------------------------------
struct ReplayOptions {
  double speed = 1.0;    // 2 = twice as fast; must be > 0
  double fromSec = 0.0;  // start this many seconds into the file
  // Virtual clock: no waiting; each event is stamped with startNs + its offset in the schedule
  // (after speed), so that what follows sees the timing of a replay at `speed`, computed as fast
  // as it can be. The source then waits for room when the ring is full instead of dropping.
  bool virtualClock = false;
};

struct TimedMessage {
  std::int64_t offsetNs = 0;        // from the start of playback, after speed and offset
  std::vector<std::uint8_t> bytes;  // one complete message (status byte first; SysEx with F0)
};

// Every channel message and SysEx of all tracks, ordered by time (ties keep track, then file
// order), meta events left out. Events before `fromSec` are skipped, except that the last
// controller and program values before it are sent at offset 0 (so the sustain pedal is right),
// and note-offs of notes that began before it are dropped.
std::vector<TimedMessage> buildReplaySchedule(const SmfFile& file, const ReplayOptions& options);
// Options outside their range (speed <= 0 or not finite, fromSec < 0) as a message; ok otherwise.
Status checkReplayOptions(const ReplayOptions& options);

// --- the replay source -------------------------------------------------------------------------
// Owns a thread that sleeps on a condition variable until each message is due, then stamps it
// with steady_clock and pushes it through the same normalisation as the keyboard callback (on a
// virtual clock: stamps it with its due time at once). It is the ring's only producer while it runs.
class ReplaySource {
 public:
  explicit ReplaySource(EventRing& ring, std::uint16_t sourceId = 2) : ring_(ring), sourceId_(sourceId) {}
  ~ReplaySource() { stop(); }
  ReplaySource(const ReplaySource&) = delete;
  ReplaySource& operator=(const ReplaySource&) = delete;

  // Starts playing `file` with offset 0 at steady_clock time `startNs` (now or later). A source
  // that is already playing is stopped first.
  Status start(const SmfFile& file, const ReplayOptions& options, std::int64_t startNs);
  // Stops within a few hundred microseconds; notes still sounding get their note-offs. Idempotent.
  void stop();

  bool finished() const { return finished_.load(std::memory_order_acquire); }
  bool virtualClock() const { return virtualClock_; }
  std::size_t pushedCount() const { return pushed_.load(std::memory_order_relaxed); }
  std::size_t scheduledCount() const { return schedule_.size(); }

 private:
  void run();
  void releaseSounding(std::int64_t nowNs);
  bool push(const MidiEvent& e);  // false when a stop was asked for while waiting for room

  EventRing& ring_;
  const std::uint16_t sourceId_;
  std::vector<TimedMessage> schedule_;
  std::int64_t startNs_ = 0;
  bool virtualClock_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopRequested_ = false;  // guarded by mutex_
  std::atomic<bool> finished_{true};
  std::atomic<std::size_t> pushed_{0};
  std::uint8_t sounding_[16][128] = {};  // replay thread only: note-ons without their note-off yet
  std::thread thread_;
};

}  // namespace kenban::midi
