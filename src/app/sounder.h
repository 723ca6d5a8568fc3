// Sounder: what kenban plays out to a MIDI port (a synthesiser, or the digital piano itself) in a
// take: the metronome's clicks (play-along, and the count-in of any mode) and, when one hand is
// practised, the other hand's part, at the timeline's position.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "midi_io/midi_output.h"
#include "session/session.h"

namespace kenban::app {

class Sounder {
 public:
  // Opens `port` (number, name or part of one) with `api`; the error names the port.
  midi::Status open(const std::string& port, midi::MidiApi api);
  // Plays what is due by performance time nowSec (the session's clock): clicks of the beats since
  // the last call, the other hand's notes whose onsets the timeline has passed, and their releases.
  void update(const session::Session& session, double nowSec);
  // Releases every sounding note.
  void stop();

  int clicksSent() const { return clicks_; }
  int notesSent() const { return notes_; }

 private:
  void send(std::uint8_t s, std::uint8_t d1, std::uint8_t d2);

  midi::MidiOutput out_;
  bool open_ = false;
  double lastSec_ = -1e9;     // performance time of the last update
  double lastPos_ = -1e9;     // timeline position of the last update
  std::size_t next_ = 0;      // the next other-hand note (by onset) not yet sounded
  std::vector<int> order_;    // the other hand's notes, by onset
  bool ordered_ = false;
  struct Off {
    double atSec;             // performance time (clicks) or timeline position (notes)
    bool timeline;
    std::uint8_t status, pitch;
  };
  std::vector<Off> offs_;
  int clicks_ = 0, notes_ = 0;
};

}  // namespace kenban::app
