// `kenban follow`: the whole live engine with no window. A player at a MIDI keyboard (or a
// recorded file replayed as if played live) is followed through a piece: a verdict and the planned
// finger for every note, the take recorded with its statistics, and on request a report of every
// note (--report) and a trace of where the follower thinks the player is (--trace). The tests run
// it too. `kenban stats` (stats_cmd.h) reads the takes back.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace kenban::app {

struct FollowArgs {
  std::string piece;            // optional: free play without it
  std::string input;            // MIDI input: number, name or part of a name; default the last used
  std::string api = "default";  // default (ALSA, else JACK), alsa or jack
  std::string replay;           // a MIDI file played into the session instead of a keyboard
  std::optional<double> speed;    // --replay only; default 1; 0 = as fast as possible (virtual clock)
  std::optional<double> fromSec;  // --replay only; default 0
  std::string mode;             // wait, follow, play-along, free; default follow with a piece, else free
  std::string hands = "both";   // both, right, left
  double tempoPercent = 100.0;  // of the score's tempo (play-along, wait's pacing, follow's first guess)
  double seconds = 0.0;         // end the take after this long; 0 = at the end of the replay, or a signal
  std::vector<double> loop;     // A B: loop the score seconds [A, B)
  double leadInBeats = 0.0;     // a count-in of this many beats before the first note is due
  std::string strictness = "one-wrong";  // wait mode: any, all, one-wrong
  std::string sound;            // a MIDI output port for the metronome and the other hand's part
  std::string report;           // OUT.json: every played and every score note, and the statistics
  std::string trace;            // OUT.csv: perf_time_s,score_time_s,tempo_bpm per received event
  bool quiet = false;           // no line per note
  bool json = false;            // the summary as one JSON document
};

// Registers the `follow` subcommand on `app`, filling `a`; returns it.
CLI::App* addFollowCommand(CLI::App& app, FollowArgs& a);
// Runs the take to its end; throws InputError on bad arguments or files (exit status 2, nothing
// written). Returns 0 when the take ended (the replay's end, --seconds, or a signal: INT, TERM or
// HUP end a live take as the player's "stop"), 1 when the take could not be written (its journal
// then stays, to be recovered at the next start).
//
// --speed 0 replays on a virtual clock (midi_io/replay.h): every event stamped with the time it
// would have had at speed 1, through the same ring, journal and session as a keyboard's events,
// with no waiting; the verdicts are those of a replay at speed 1, in the time the work takes.
int runFollow(const FollowArgs& a);

}  // namespace kenban::app
