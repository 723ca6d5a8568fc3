#include "follow/expected_score.h"

#include <algorithm>

namespace kenban::follow {
namespace {

constexpr double kFallbackBeatSec = 0.5;  // 120 bpm, when the piece has no beats
constexpr int kFallbackBeatsPerBar = 4;

}  // namespace

const char* handsToPlayName(HandsToPlay hands) {
  return hands == HandsToPlay::Right ? "right" : hands == HandsToPlay::Left ? "left" : "both";
}

int ExpectedScore::barAt(double sec) const {
  auto it = std::upper_bound(barStartsSec.begin(), barStartsSec.end(), sec);
  return it == barStartsSec.begin() ? 0 : static_cast<int>(it - barStartsSec.begin()) - 1;
}

int ExpectedScore::chordAtOrAfter(double sec) const {
  auto it = std::lower_bound(chords.begin(), chords.end(), sec,
                             [](const ExpectedChord& c, double s) { return c.onsetSec < s; });
  return static_cast<int>(it - chords.begin());
}

double ExpectedScore::beatLengthAt(double sec) const {
  if (beatStartsSec.size() < 2) return kFallbackBeatSec;
  auto it = std::upper_bound(beatStartsSec.begin(), beatStartsSec.end(), sec);
  std::size_t i = it == beatStartsSec.begin() ? 0 : static_cast<std::size_t>(it - beatStartsSec.begin()) - 1;
  if (i + 1 >= beatStartsSec.size()) i = beatStartsSec.size() - 2;
  const double len = beatStartsSec[i + 1] - beatStartsSec[i];
  return len > 0.0 ? len : kFallbackBeatSec;
}

ExpectedScore buildExpectedScore(const Piece& piece, HandsToPlay hands, double chordWindowSec) {
  ExpectedScore score;
  std::vector<Chord> handChords;
  const auto add = [&](Hand h) {
    std::vector<Chord> c = groupChords(piece, h, chordWindowSec);
    handChords.insert(handChords.end(), c.begin(), c.end());
  };
  if (hands != HandsToPlay::Left) add(Hand::Right);
  if (hands != HandsToPlay::Right) add(Hand::Left);
  if (hands == HandsToPlay::Both) add(Hand::Unknown);
  std::stable_sort(handChords.begin(), handChords.end(),
                   [](const Chord& a, const Chord& b) { return a.onsetSec < b.onsetSec; });

  // The hands' chords merge by the same window rule as the notes of one hand.
  std::vector<std::vector<int>> merged;
  std::vector<double> onsets;
  for (const Chord& c : handChords) {
    if (onsets.empty() || c.onsetSec - onsets.back() >= chordWindowSec) {
      onsets.push_back(c.onsetSec);
      merged.emplace_back();
    }
    merged.back().insert(merged.back().end(), c.notes.begin(), c.notes.end());
  }

  score.barStartsSec = piece.barStartsSec;
  score.beatStartsSec = piece.beatStartsSec;
  double endSec = 0.0;
  for (const Note& n : piece.notes) endSec = std::max(endSec, n.offsetSec);
  if (score.beatStartsSec.empty()) {
    for (int i = 0; i * kFallbackBeatSec <= endSec + kFallbackBeatSec; ++i) {
      score.beatStartsSec.push_back(i * kFallbackBeatSec);
    }
  }
  if (score.barStartsSec.empty()) {
    for (std::size_t i = 0; i < score.beatStartsSec.size(); i += kFallbackBeatsPerBar) {
      score.barStartsSec.push_back(score.beatStartsSec[i]);
    }
  }

  for (std::size_t c = 0; c < merged.size(); ++c) {
    std::vector<int>& idx = merged[c];
    std::stable_sort(idx.begin(), idx.end(),
                     [&](int a, int b) { return piece.notes[a].pitch < piece.notes[b].pitch; });
    ExpectedChord chord;
    chord.onsetSec = onsets[c];
    chord.firstNote = static_cast<int>(score.notes.size());
    chord.noteCount = static_cast<int>(idx.size());
    chord.bar = score.barAt(chord.onsetSec + 1e-6);
    for (int i : idx) {
      const Note& n = piece.notes[i];
      score.notes.push_back(ExpectedNote{i, n.pitch, n.hand, n.onsetSec, static_cast<int>(c), chord.bar});
      score.endSec = std::max(score.endSec, n.offsetSec);
    }
    score.chords.push_back(chord);
  }
  return score;
}

}  // namespace kenban::follow
