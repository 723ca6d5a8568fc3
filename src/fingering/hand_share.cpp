#include "fingering/hand_share.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

std::vector<std::vector<int>> rollWideChords(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                                             std::vector<int>* keep, const HandShareOptions& options,
                                             std::vector<double>* writtenOnsetSec) {
  std::vector<double> written(piece.notes.size());
  for (std::size_t i = 0; i < written.size(); ++i) written[i] = piece.notes[i].onsetSec;
  const double comfort = hand.spanComfortMm[0][4], most = hand.spanMaxMm[0][4];
  const double beyond = comfort + options.rollBeyondShare * (most - comfort);
  auto x = [&](int i) { return keyboard.key(piece.notes[i].pitch).lateralMm; };
  std::vector<std::vector<int>> rolled;
  for (Hand h : {Hand::Right, Hand::Left}) {
    const std::vector<Chord> chords = groupChords(piece, h);
    for (std::size_t c = 0; c < chords.size(); ++c) {
      std::vector<int> ns;
      bool fixed = false;
      for (int i : chords[c].notes) {
        if (!keyboard.contains(piece.notes[i].pitch)) continue;
        if (!ns.empty() && piece.notes[ns.back()].pitch == piece.notes[i].pitch) continue;  // a doubled key
        ns.push_back(i);
        fixed = fixed || piece.notes[i].finger != 0;
      }
      if (fixed || ns.size() < 3 || x(ns.back()) - x(ns.front()) <= beyond) continue;
      const double next = c + 1 < chords.size() ? chords[c + 1].onsetSec : std::numeric_limits<double>::infinity();
      const double room = 0.5 * (next - chords[c].onsetSec);
      bool any = false;
      for (std::size_t k = 1; k < ns.size(); ++k) {
        Note& n = piece.notes[ns[k]];
        const double by = std::min({options.rollStepSec * static_cast<double>(k), 0.5 * (n.offsetSec - n.onsetSec), room});
        if (by <= 0.0) continue;
        // (Other notes of the same key struck with it go too.)
        for (int i : chords[c].notes) {
          if (piece.notes[i].pitch == n.pitch && i != ns[k]) {
            piece.notes[i].onsetSec = chords[c].onsetSec + by;
          }
        }
        n.onsetSec = chords[c].onsetSec + by;
        any = true;
      }
      if (any) rolled.push_back(ns);
    }
  }
  if (rolled.empty()) return rolled;
  // Sorted again, the indices following their notes.
  std::vector<int> order(piece.notes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const Note& na = piece.notes[static_cast<std::size_t>(a)];
    const Note& nb = piece.notes[static_cast<std::size_t>(b)];
    if (na.onsetSec != nb.onsetSec) return na.onsetSec < nb.onsetSec;
    return na.pitch < nb.pitch;
  });
  std::vector<int> where(order.size());
  std::vector<Note> sorted;
  sorted.reserve(order.size());
  if (writtenOnsetSec) writtenOnsetSec->clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    where[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    sorted.push_back(piece.notes[static_cast<std::size_t>(order[k])]);
    if (writtenOnsetSec) writtenOnsetSec->push_back(written[static_cast<std::size_t>(order[k])]);
  }
  piece.notes = std::move(sorted);
  for (std::vector<int>& c : rolled) {
    for (int& i : c) i = where[static_cast<std::size_t>(i)];
  }
  std::sort(rolled.begin(), rolled.end());
  if (keep) {
    for (int& i : *keep) i = where[static_cast<std::size_t>(i)];
  }
  return rolled;
}

HandShare shareAndRoll(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                       const HandShareOptions& options) {
  HandShare out;
  out.taken = shareWideChords(piece, keyboard, hand, options);
  out.rolled = rollWideChords(piece, keyboard, hand, &out.taken, options, &out.writtenOnsetSec);
  return out;
}

}  // namespace kenban
