#include "music/piece.h"

#include <algorithm>
#include <numeric>

namespace kenban {

std::vector<Chord> groupChords(const Piece& piece, Hand hand, double windowSec) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
    if (piece.notes[i].hand == hand) idx.push_back(i);
  }
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    const Note& na = piece.notes[a];
    const Note& nb = piece.notes[b];
    if (na.onsetSec != nb.onsetSec) return na.onsetSec < nb.onsetSec;
    return na.pitch < nb.pitch;
  });
  std::vector<Chord> chords;
  chords.reserve(idx.size());
  for (int i : idx) {
    const Note& n = piece.notes[i];
    if (chords.empty() || n.onsetSec - chords.back().onsetSec >= windowSec) {
      chords.push_back(Chord{n.onsetSec, {}});
    }
    chords.back().notes.push_back(i);
  }
  for (Chord& c : chords) {
    std::stable_sort(c.notes.begin(), c.notes.end(),
                     [&](int a, int b) { return piece.notes[a].pitch < piece.notes[b].pitch; });
  }
  return chords;
}

std::vector<std::vector<Chord>> groupRolls(const Piece& piece, const std::vector<Chord>& chords,
                                           int maxSemitones, std::span<const int> fingers) {
  auto counts = [&](int i) { return fingers.empty() || fingers[static_cast<std::size_t>(i)] != 0; };
  // First the runs of chords rolled one after another; then each run that is no held chord (a key
  // let go within kRollHeldSec of the last onset) or that a hand does not hold as one chord (more
  // than five keys, too wide, a finger twice) goes back to its chords one by one, as a whole: a
  // part of it taken as a chord would be fingered for that part alone.
  std::vector<std::vector<Chord>> runs;
  runs.reserve(chords.size());
  double last = 0.0;  // the latest onset in runs.back()
  int dir = 0;        // runs.back()'s direction: +1 up, -1 down, 0 one chord so far
  for (const Chord& c : chords) {
    bool joins = !runs.empty() && c.onsetSec - last <= kRollStepSec &&
                 c.onsetSec - runs.back().front().onsetSec <= kRollSpanSec;
    int d = 0;
    if (joins) {
      int lo = 128, hi = -1, clo = 128, chi = -1;
      for (const Chord& g : runs.back()) {
        for (int i : g.notes) {
          if (!counts(i)) continue;
          lo = std::min(lo, piece.notes[i].pitch);
          hi = std::max(hi, piece.notes[i].pitch);
          if (piece.notes[i].offsetSec < c.onsetSec + kRollHeldSec) joins = false;
        }
      }
      for (int i : c.notes) {
        if (!counts(i)) continue;
        clo = std::min(clo, piece.notes[i].pitch);
        chi = std::max(chi, piece.notes[i].pitch);
      }
      d = hi < 0 || chi < 0 ? 0 : clo > hi ? 1 : chi < lo ? -1 : 0;
      if (d == 0 || (dir != 0 && d != dir)) joins = false;
    }
    if (joins) {
      runs.back().push_back(c);
      dir = d;
    } else {
      runs.push_back({c});
      dir = 0;
    }
    last = c.onsetSec;
  }
  std::vector<std::vector<Chord>> groups;
  groups.reserve(chords.size());
  for (std::vector<Chord>& run : runs) {
    unsigned used = 0;
    int lo = 128, hi = -1, keys = 0;
    bool twice = false, short_ = false;
    for (const Chord& g : run) {
      for (int i : g.notes) {
        if (!counts(i)) continue;
        ++keys;
        short_ |= piece.notes[i].offsetSec < run.back().onsetSec + kRollHeldSec;
        lo = std::min(lo, piece.notes[i].pitch);
        hi = std::max(hi, piece.notes[i].pitch);
        if (fingers.empty()) continue;
        const unsigned bit = 1u << fingers[static_cast<std::size_t>(i)];
        twice |= (used & bit) != 0;
        used |= bit;
      }
    }
    if (run.size() > 1 && (keys > 5 || hi - lo > maxSemitones || twice || short_)) {
      for (Chord& g : run) groups.push_back({std::move(g)});
    } else {
      groups.push_back(std::move(run));
    }
  }
  return groups;
}

Chord joinChords(const Piece& piece, const std::vector<Chord>& group) {
  Chord c = group.front();
  for (std::size_t k = 1; k < group.size(); ++k) c.notes.insert(c.notes.end(), group[k].notes.begin(), group[k].notes.end());
  std::stable_sort(c.notes.begin(), c.notes.end(),
                   [&](int a, int b) { return piece.notes[a].pitch < piece.notes[b].pitch; });
  return c;
}

}  // namespace kenban
