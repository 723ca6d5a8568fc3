// RtMidi glue shared by live_input.cpp, midi_output.cpp and midi_ports.cpp. Internal to midi_io:
// nothing outside it includes RtMidi. Every RtMidi call made through these helpers reports errors
// into an ErrorSink instead of throwing or printing.
#pragma once
#include <RtMidi.h>

#include <memory>
#include <string>
#include <vector>

#include "midi_io/midi_ports.h"

namespace kenban::midi::detail {

// Collects RtMidi's errors and warnings (the error callback runs on the thread making the call).
struct ErrorSink {
  std::string last;
  bool failed = false;  // an error, not only a warning
  static void callback(RtMidiError::Type type, const std::string& text, void* self);
  void clear() {
    last.clear();
    failed = false;
  }
};

// Creates an RtMidiIn or RtMidiOut for `api` (Default: ALSA, then JACK) with `sink` installed.
// Null on failure, with the reason in `error`; `used` is the API that opened.
std::unique_ptr<RtMidiIn> makeInput(MidiApi api, const std::string& clientName, ErrorSink& sink,
                                    MidiApi& used, std::string& error);
std::unique_ptr<RtMidiOut> makeOutput(MidiApi api, const std::string& clientName, ErrorSink& sink,
                                      MidiApi& used, std::string& error);

// The port names in RtMidi's order (errors go to the sink installed on `midi`).
std::vector<std::string> portNames(RtMidi& midi);

}  // namespace kenban::midi::detail
