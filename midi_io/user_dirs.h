// Where kenban keeps the user's files (XDG base directories), and the remembered MIDI input port.
// Sections: folders, the last port.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "midi_io/status.h"

namespace kenban::midi {

// --- folders -----------------------------------------------------------------------------------
struct UserDirs {
  std::filesystem::path config;  // $XDG_CONFIG_HOME/kenban, default ~/.config/kenban
  std::filesystem::path data;    // $XDG_DATA_HOME/kenban, default ~/.local/share/kenban
  std::filesystem::path takes() const { return data / "takes"; }
};

// From explicit values (null or empty = unset), so that the rule is testable. XDG values that are
// not absolute paths are ignored, as the XDG spec asks; with no HOME either, the current folder.
UserDirs userDirsFrom(const char* xdgConfigHome, const char* xdgDataHome, const char* home);
// From this process's environment.
UserDirs userDirs();

// --- the last port -----------------------------------------------------------------------------
// The file is CONFIG/midi.toml with one key, last_port = "NAME".
std::filesystem::path midiConfigFile(const UserDirs& dirs);
// The remembered port name; nullopt when there is none or the file cannot be read.
std::optional<std::string> loadLastPort(const UserDirs& dirs);
// Remembers `portName` (creating the folder; temporary file, then rename).
Status saveLastPort(const UserDirs& dirs, const std::string& portName);

}  // namespace kenban::midi
