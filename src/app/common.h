// Shared pieces of the command line: loading pieces and configs, atomic output, errors.
#pragma once
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "config/result.h"
#include "fingering/hand_share.h"
#include "fingering/planner.h"
#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "midi_io/smf.h"
#include "music/piece.h"

namespace kenban::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;

// Bad input found while running a command: printed as "kenban: <what>" with exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LoadedPiece {
  Piece piece;
  std::string name;        // the path, or "default piece (BWV 846)"
  std::string kind;        // "midi" or "pig"
  std::string handMethod;  // how the hands were assigned
};

// Reads a .mid/.midi/.kar/.rmi (SMF, lenient unless strict) or a PIG .txt; with no path, the
// embedded default piece. Throws InputError naming the file and the problem.
LoadedPiece loadPiece(const std::optional<std::filesystem::path>& path, bool strict);

// The pianist's part of a MIDI file, for a replay to play as if played live: the file without
// the channel messages of its accompaniment (the tracks the hand split drops, such as
// PianoBooster's drums, guitars and strings, and the percussion channel 10 of every track).
// Meta events (the tempo map) stay; a file with nothing else (a take recorded on channel 10)
// is played whole. `leftOutNotes` (optional) counts the notes left out.
midi::SmfFile pianistsPart(const midi::SmfFile& file, int* leftOutNotes = nullptr);

// The other hand takes notes of chords wider than a hand, and chords still too wide are rolled
// (fingering/hand_share.h), except in a PIG file, whose hands and times are a fingering's.
HandShare shareHands(LoadedPiece& piece, const Keyboard& keyboard, const HandModel& hand);

// The config folder: $KENBAN_CONFIG_DIR, else the one beside the executable
// (../share/kenban/config), else the source tree's config/.
std::filesystem::path configDir();

// A preset name (config/hands/NAME.toml) or a file path; empty = built-in default.
HandModel loadHand(const std::string& presetOrFile);
Keyboard loadKeyboard(const std::string& presetOrFile);
PlanOptions loadPlanOptions(const std::string& costKind, const std::string& costConfigFile);

// One number as printf's `format` (one conversion of a double) writes it: "%.1f", "%g" ...
std::string num(const char* format, double v);

// Writes `text` to `path` through a temporary file in the same folder and a rename, so that a
// failure never leaves partial output. Throws InputError when the folder cannot be written.
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace kenban::app
