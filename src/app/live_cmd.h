// `kenban live`: the companion at the keyboard (or a recorded file replayed as if played live):
// follows the player through a piece, says how each note went, records the take and its
// statistics. `kenban stats` (stats_cmd.h) reads them back.
#pragma once
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace kenban::app {

struct LiveArgs {
  std::string piece;            // optional: free play without it
  std::string port;             // MIDI input: number, name or part of a name
  std::string api = "default";  // default (ALSA, else JACK), alsa or jack
  std::string replay;           // a MIDI file played into the session instead of a keyboard
  std::optional<double> speed;    // --replay only; default 1
  std::optional<double> fromSec;  // --replay only; default 0
  std::string mode;             // wait, follow, play-along, free; default follow with a piece, else free
  std::string hands = "both";   // both, right, left
  double tempoPercent = 100.0;  // of the score's tempo (play-along, wait's pacing, follow's first guess)
  double seconds = 0.0;         // end the take after this long; 0 = at the end of the replay, or a signal
  bool quiet = false;           // no line per note
  bool json = false;            // the summary as one JSON document
};

// Registers the `live` subcommand on `app`, filling `a`; returns it.
CLI::App* addLiveCommand(CLI::App& app, LiveArgs& a);
// Runs the take to its end; throws InputError on bad arguments or files (exit status 2, nothing
// written). Returns 0 when the take ended (the replay's end, --seconds, or a signal: INT, TERM or
// HUP end a live take as the player's "stop"), 1 when the take could not be written (its journal
// then stays, to be recovered at the next start).
int runLive(const LiveArgs& a);

}  // namespace kenban::app
