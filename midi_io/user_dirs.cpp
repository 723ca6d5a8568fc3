// XDG folders and the remembered port (see user_dirs.h).
#include "midi_io/user_dirs.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace kenban::midi {

namespace fs = std::filesystem;

namespace {

bool absoluteSet(const char* v) { return v != nullptr && v[0] == '/'; }

}  // namespace

UserDirs userDirsFrom(const char* xdgConfigHome, const char* xdgDataHome, const char* home) {
  const fs::path base = (home && *home) ? fs::path(home) : fs::path(".");
  UserDirs d;
  d.config = (absoluteSet(xdgConfigHome) ? fs::path(xdgConfigHome) : base / ".config") / "kenban";
  d.data = (absoluteSet(xdgDataHome) ? fs::path(xdgDataHome) : base / ".local" / "share") / "kenban";
  return d;
}

UserDirs userDirs() {
  return userDirsFrom(std::getenv("XDG_CONFIG_HOME"), std::getenv("XDG_DATA_HOME"), std::getenv("HOME"));
}

fs::path midiConfigFile(const UserDirs& dirs) { return dirs.config / "midi.toml"; }

std::optional<std::string> loadLastPort(const UserDirs& dirs) {
  std::ifstream in(midiConfigFile(dirs), std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    const toml::table t = toml::parse(ss.str());
    if (auto v = t["last_port"].value<std::string>(); v && !v->empty()) return *v;
  } catch (const toml::parse_error&) {
    // A damaged file is the same as none: the user picks a port again.
  }
  return std::nullopt;
}

Status saveLastPort(const UserDirs& dirs, const std::string& portName) {
  std::error_code ec;
  fs::create_directories(dirs.config, ec);
  if (ec) return Status::error(dirs.config.string() + ": cannot create the folder: " + ec.message());
  const fs::path target = midiConfigFile(dirs);
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    toml::table t;
    t.insert("last_port", portName);
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << "# kenban: the MIDI input port used last (rewritten when another is chosen)\n" << t << "\n";
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return Status::error(tmp.string() + ": cannot write");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Status::error(target.string() + ": cannot replace: " + ec.message());
  }
  return {};
}

}  // namespace kenban::midi
