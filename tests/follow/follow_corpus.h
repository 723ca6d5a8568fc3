// The three ASAP performances the corpus tests replay (performance MIDI, score MIDI, and beat
// annotations of both that align line by line), and what every corpus test needs to read them.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "music/piece.h"
#include "test_support.h"

namespace kenban::follow::corpus {

namespace fs = std::filesystem;

struct Event {
  double timeSec = 0.0;
  bool on = true;
  int pitch = 60;
  int velocity = 64;
  int note = -1;  // index of the note it comes from (the caller's numbering)
};

struct Case {
  std::string name;
  fs::path dir;
  std::string performance;  // file stem, e.g. "Shi05M"
};

inline const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"bach_846", "performances/asap/Bach/Prelude/bwv_846", "Shi05M"},
      {"chopin_10_3", "performances/asap/Chopin/Etudes_op_10/3", "SunMeiting08"},
      {"mozart_11_3", "performances/asap/Mozart/Piano_Sonatas/11-3", "Stahievitch02"},
  };
  return c;
}

inline Piece readPiece(const fs::path& p) {
  auto r = midi::readSmfFile(p);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().toString());
  if (!r.ok()) return {};
  Piece piece = midi::smfToPiece(*r);
  assignHands(piece);
  return piece;
}

// Note-ons and note-offs in time order, releases first at equal times; Event::note numbers the
// notes of `perf` in its order.
inline std::vector<Event> eventsOf(const Piece& perf) {
  std::vector<Event> ev;
  for (std::size_t i = 0; i < perf.notes.size(); ++i) {
    const Note& n = perf.notes[i];
    ev.push_back({n.onsetSec, true, n.pitch, n.velocity, static_cast<int>(i)});
    ev.push_back({n.offsetSec, false, n.pitch, 0, static_cast<int>(i)});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) {
    if (a.timeSec != b.timeSec) return a.timeSec < b.timeSec;
    return !a.on && b.on;
  });
  return ev;
}

// Beat times (first column) of an ASAP annotation file.
inline std::vector<double> beats(const fs::path& p) {
  std::vector<double> out;
  std::istringstream in(test::readText(p));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    out.push_back(std::stod(line.substr(0, line.find('\t'))));
  }
  return out;
}

struct Loaded {
  Piece score;
  Piece perf;
  std::vector<double> perfBeats;
  std::vector<double> scoreBeats;
};

inline Loaded load(const fs::path& corpusDir, const Case& c) {
  Loaded l;
  const fs::path dir = corpusDir / c.dir;
  l.score = readPiece(dir / "midi_score.mid");
  l.perf = readPiece(dir / (c.performance + ".mid"));
  l.perfBeats = beats(dir / (c.performance + "_annotations.txt"));
  l.scoreBeats = beats(dir / "midi_score_annotations.txt");
  return l;
}

}  // namespace kenban::follow::corpus
