// `kenban send FILE --port NAME`: plays a Standard MIDI File out to a MIDI port in real time;
// --log OUT.csv records when each message was handed to the MIDI system (steady clock, shared with
// `kenban follow` on the same machine), for latency measurements.
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace kenban::app {

struct SendArgs {
  std::string file;
  std::string port;             // destination: number, name or part of a name
  std::string api = "default";  // default (ALSA, else JACK), alsa or jack
  double speed = 1.0;
  double fromSec = 0.0;
  double waitSec = 3.0;  // how long to wait for the destination to appear
  std::string log;       // OUT.csv: steady_ns,file_time_s,bytes per message sent
  bool withAccompaniment = false;  // also the tracks and channel a replay leaves out (pianistsPart)
};

// Registers the `send` subcommand on `app`, filling `a`; returns it.
CLI::App* addSendCommand(CLI::App& app, SendArgs& a);
// Plays the file; throws InputError on bad arguments, a bad file or no such port (exit status 2).
// Returns 0 when the file was played to its end, 130 when a signal (INT, TERM, HUP) stopped it; the
// log is written in both cases (the notes released at a stop included).
int runSend(const SendArgs& a);

}  // namespace kenban::app
