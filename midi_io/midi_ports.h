// MIDI ports of the operating system's MIDI stack (ALSA sequencer or JACK, through RtMidi): the
// API setting, listing, and choosing a port by number, name or part of a name.
// Sections: API setting, listing, matching.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "midi_io/status.h"

namespace kenban::midi {

// --- API setting -------------------------------------------------------------------------------
enum class MidiApi {
  Default,  // ALSA, else JACK when ALSA cannot be opened
  Alsa,
  Jack,
};

// "default", "alsa" or "jack" (any case); nullopt for anything else.
std::optional<MidiApi> parseMidiApi(std::string_view name);
const char* midiApiName(MidiApi api);

// --- listing -----------------------------------------------------------------------------------
enum class PortDirection {
  Source,       // ports that send MIDI (a keyboard): what a live input opens
  Destination,  // ports that receive MIDI (a synth, kenban's own input): what `send` opens
};

struct PortList {
  Status status;                   // why the API could not be opened
  MidiApi api = MidiApi::Default;  // the API that answered (Alsa or Jack)
  std::vector<std::string> names;  // in the API's order; the index is the port number
};

PortList listPorts(PortDirection direction, MidiApi api);

// --- matching ----------------------------------------------------------------------------------
// The port `selector` names: a number (an index into `names`), else an exact name, else the first
// name that starts with it, else the first that contains it (the last two ignore case).
std::optional<std::size_t> matchPort(std::span<const std::string> names, std::string_view selector);

// A port's name without what changes when a device is plugged in again: ALSA appends the client
// and port numbers ("Piano:Piano MIDI 1 24:0"), and the client number changes.
std::string stablePortName(std::string_view name);

}  // namespace kenban::midi
