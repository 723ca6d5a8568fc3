// Sections: config folder, pieces, hand and keyboard, plan options, atomic output.
#include "app/common.h"

#include <cstdio>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include "app/app.h"
#include "fingering/hand_share.h"
#include "midi_io/musicxml.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "music/pig.h"

namespace kenban::app {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::filesystem::path exeDir() {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : p.parent_path();
}

}  // namespace

// --- config folder -------------------------------------------------------------------------
std::filesystem::path configDir() {
  if (const char* env = std::getenv("KENBAN_CONFIG_DIR"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path installed = exeDir() / ".." / "share" / "kenban" / "config";
  if (std::filesystem::is_directory(installed, ec)) return installed;
  return KENBAN_CONFIG_DIR;
}

// --- pieces ----------------------------------------------------------------------------------
LoadedPiece loadPiece(const std::optional<std::filesystem::path>& path, bool strict) {
  LoadedPiece out;
  const midi::SmfMode mode = strict ? midi::SmfMode::Strict : midi::SmfMode::Lenient;
  if (!path) {
    std::span<const unsigned char> bytes = kDefaultPieceMid();
    midi::SmfOptions opt;
    opt.mode = mode;
    opt.name = "default piece";
    Result<midi::SmfFile> f = midi::readSmf(bytes, opt);
    if (!f) throw std::logic_error("the embedded default piece does not parse: " + f.error().toString());
    out.piece = midi::smfToPiece(f.value());
    out.name = "default piece (J. S. Bach, Prelude in C major, BWV 846)";
    out.kind = "midi";
  } else {
    std::error_code ec;
    if (!std::filesystem::exists(*path, ec)) throw InputError(path->string() + ": no such file");
    if (std::filesystem::is_directory(*path, ec)) throw InputError(path->string() + ": is a folder, not a piece");
    const std::string ext = lower(path->extension().string());
    out.name = path->string();
    if (ext == ".txt" || ext == ".pig") {
      Result<Piece> p = loadPig(*path);
      if (!p) throw InputError(p.error().toString());
      out.piece = std::move(p.value());
      out.kind = "pig";
      out.handMethod = "PIG channel column";
      return out;
    }
    if (ext == ".musicxml" || ext == ".xml" || ext == ".mxl") {
      Result<Piece> p = midi::readMusicXmlFile(*path);
      if (!p) throw InputError(p.error().toString());
      out.piece = std::move(p.value());
      out.kind = "musicxml";
    } else if (ext == ".mid" || ext == ".midi" || ext == ".kar" || ext == ".rmi" || ext == ".smf") {
      Result<midi::SmfFile> f = midi::readSmfFile(*path, mode);
      if (!f) throw InputError(f.error().toString());
      out.piece = midi::smfToPiece(f.value());
      out.kind = "midi";
    } else {
      throw InputError(path->string() + ": unknown file type '" + ext +
                       "' (expected .mid, .midi, .kar, .rmi, .musicxml, .xml, .mxl, or a PIG .txt)");
    }
  }
  HandSplitReport rep = assignHands(out.piece);
  out.handMethod = rep.summary();
  if (out.piece.notes.empty()) {
    throw InputError(out.name + ": the piece has no notes");
  }
  return out;
}

midi::SmfFile pianistsPart(const midi::SmfFile& file, int* leftOutNotes) {
  Piece piece = midi::smfToPiece(file);
  const HandSplitReport rep = assignHands(piece);
  midi::SmfFile out = file;
  int left = 0;
  if (leftOutNotes) *leftOutNotes = 0;
  if (piece.notes.empty()) return out;  // nothing but "accompaniment" (a take on channel 10): all of it
  for (std::size_t t = 0; t < out.tracks.size(); ++t) {
    const bool accompaniment =
        std::find(rep.droppedTracks.begin(), rep.droppedTracks.end(), static_cast<int>(t)) != rep.droppedTracks.end();
    std::vector<midi::SmfEvent>& events = out.tracks[t].events;
    std::erase_if(events, [&](const midi::SmfEvent& e) {
      const bool channel = e.status >= 0x80 && e.status < 0xF0;
      const bool drop = channel && (accompaniment || (e.status & 0x0F) == 9);
      if (drop && (e.status & 0xF0) == 0x90 && e.data.size() == 2 && e.data[1] > 0) ++left;
      return drop;
    });
  }
  if (leftOutNotes) *leftOutNotes = left;
  return out;
}

HandShare shareHands(LoadedPiece& piece, const Keyboard& keyboard, const HandModel& hand) {
  if (piece.kind == "pig") return {};
  return shareAndRoll(piece.piece, keyboard, hand);
}

// --- hand and keyboard -------------------------------------------------------------------------
namespace {

std::filesystem::path presetPath(const std::string& presetOrFile, const char* folder) {
  std::filesystem::path p(presetOrFile);
  std::error_code ec;
  if (p.has_extension() || p.has_parent_path()) return p;  // a file
  return configDir() / folder / (presetOrFile + ".toml");
}

}  // namespace

HandModel loadHand(const std::string& presetOrFile) {
  if (presetOrFile.empty()) return defaultHandModel();
  const std::filesystem::path p = presetPath(presetOrFile, "hands");
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) {
    throw InputError("--hand " + presetOrFile + ": no such preset or file (" + p.string() +
                     "); presets: adult-large, adult-medium, adult-small, child-8");
  }
  Result<HandModel> h = loadHandModel(p);
  if (!h) throw InputError(h.error().toString());
  return h.value();
}

Keyboard loadKeyboard(const std::string& presetOrFile) {
  if (presetOrFile.empty()) return Keyboard();
  const std::filesystem::path p = presetPath(presetOrFile, "keyboards");
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) {
    throw InputError("--keyboard " + presetOrFile + ": no such preset or file (" + p.string() +
                     "); presets: 88, 76, 61");
  }
  Result<KeyboardConfig> k = loadKeyboardConfig(p);
  if (!k) throw InputError(k.error().toString());
  return Keyboard(k.value());
}

// --- plan options ---------------------------------------------------------------------------------
PlanOptions loadPlanOptions(const std::string& costKind, const std::string& costConfigFile) {
  PlanOptions opt;
  if (costKind == "speed" || costKind.empty()) {
    opt.model = CostModelKind::Speed;
  } else if (costKind == "parncutt") {
    opt.model = CostModelKind::Parncutt;
  } else {
    throw InputError("--cost " + costKind + ": unknown cost model (expected speed or parncutt)");
  }
  if (!costConfigFile.empty()) {
    Result<SpeedCostConfig> c = loadSpeedCostConfig(costConfigFile);
    if (!c) throw InputError(c.error().toString());
    opt.speed = c.value();
  }
  return opt;
}

// --- atomic output ---------------------------------------------------------------------------------
void writeFileAtomic(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(path.string() + ": the folder " + dir.string() + " does not exist");
  }
  const std::filesystem::path tmp =
      dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot write in " + dir.string());
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw InputError(path.string() + ": write failed (disk full?)");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path.string() + ": cannot replace the file: " + ec.message());
  }
}

std::string num(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace kenban::app
