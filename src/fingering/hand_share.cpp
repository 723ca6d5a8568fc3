#include "fingering/hand_share.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace kenban {

std::vector<int> shareWideChords(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                                 const HandShareOptions& options) {
  std::vector<int> moved;
  const double comfort = hand.spanComfortMm[0][4];
  const int count = static_cast<int>(piece.notes.size());
  auto onKeys = [&](int i) { return keyboard.contains(piece.notes[i].pitch); };
  auto x = [&](int i) { return keyboard.key(piece.notes[i].pitch).lateralMm; };
  // Both hands' chords in onset order; each decision sees the hands as the earlier ones left them.
  std::vector<std::pair<Hand, Chord>> chords;
  for (Hand h : {Hand::Right, Hand::Left}) {
    for (Chord& c : groupChords(piece, h)) chords.emplace_back(h, std::move(c));
  }
  std::stable_sort(chords.begin(), chords.end(),
                   [](const auto& a, const auto& b) { return a.second.onsetSec < b.second.onsetSec; });
  for (const auto& [h, chord] : chords) {
    std::vector<int> ns;
    for (int i : chord.notes) {
      if (onKeys(i)) ns.push_back(i);
    }
    if (ns.size() < 2 || x(ns.back()) - x(ns.front()) <= comfort) continue;
    const bool left = h == Hand::Left;
    const int n = left ? ns.back() : ns.front();
    const Note& note = piece.notes[n];
    if (note.finger != 0) continue;
    const int inner = left ? ns[ns.size() - 2] : ns[1];
    if (piece.notes[inner].pitch == note.pitch) continue;  // a doubled key: not split between hands
    if ((left ? x(inner) - x(ns.front()) : x(ns.back()) - x(inner)) > comfort) continue;
    const Hand other = left ? Hand::Right : Hand::Left;
    const int toward = left ? 1 : -1;  // the other hand's notes lie this way of the note (in pitch)
    int together = 0;
    bool ok = true;
    for (int j = 0; j < count && ok; ++j) {
      const Note& m = piece.notes[j];
      if (m.hand != other || !onKeys(j)) continue;
      const bool with = std::abs(m.onsetSec - note.onsetSec) <= kChordWindowSec;
      const bool held = m.onsetSec < note.onsetSec - kChordWindowSec && m.offsetSec > note.onsetSec + kChordWindowSec;
      const bool during = m.onsetSec > note.onsetSec + kChordWindowSec && m.onsetSec < note.offsetSec;
      if ((with || held || during) && (m.pitch - note.pitch) * toward <= 0) ok = false;
      if (std::abs(m.onsetSec - note.onsetSec) <= options.nearSec && std::abs(x(j) - x(n)) > comfort) ok = false;
      together += with ? 1 : 0;
    }
    if (!ok || together >= 5) continue;
    piece.notes[n].hand = other;
    moved.push_back(n);
  }
  return moved;
}

}  // namespace kenban
