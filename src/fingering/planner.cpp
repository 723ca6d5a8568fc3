// Sections: line chords, chord states, transition cost, Viterbi, chord reduction, planFingering.
#include "fingering/planner.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>

#include "fingering/parncutt.h"
#include "music/key.h"
#include "music/pitch.h"

namespace kenban {

namespace {

constexpr double kSemitoneMm = 164.5 / 12.0;

// Cost of two fingertips lo < hi (0-based) standing d mm apart along the line, without crossing.
inline double spanCost(int lo, int hi, double d, const HandModel& hand, const SpeedCostConfig& cfg) {
  const double rel = hand.refOffsetMm[hi] - hand.refOffsetMm[lo];
  double c = 0.0;
  if (d > rel) {
    c += (lo == 0 ? cfg.largeSpanThumb : cfg.largeSpan) * (d - rel) / kSemitoneMm;
  } else {
    c += cfg.smallSpan * (rel - d) / kSemitoneMm;
  }
  const double comfort = hand.spanComfortMm[lo][hi], max = hand.spanMaxMm[lo][hi];
  if (d > comfort) c += cfg.stretchWeight * (d - comfort) / kSemitoneMm;
  if (d > max) c += cfg.stretchBeyondMax * (d - max) / kSemitoneMm;
  return c;
}

// Cost of a crossing between fingers a and b (1-based) over d mm.
inline double crossingCost(int a, int b, double d, const SpeedCostConfig& cfg) {
  const int other = a == 1 ? b : (b == 1 ? a : 0);
  const double comfort = other ? cfg.crossingComfortMm[other - 1] : 0.0;
  double c = 0.0;
  if (d > comfort) c += cfg.stretchWeight * (d - comfort) / kSemitoneMm;
  if (d > cfg.crossingMaxMm) c += cfg.stretchBeyondMax * (d - cfg.crossingMaxMm) / kSemitoneMm;
  return c;
}

}  // namespace

// --- line chords -----------------------------------------------------------------------------
std::vector<LineChord> buildLineChords(const Piece& piece, Hand hand, const Keyboard& keyboard,
                                       double keyWindowSec, double phraseGapSec, int rollSemitones) {
  const double sign = hand == Hand::Left ? -1.0 : 1.0;
  std::vector<Chord> grouped = groupChords(piece, hand);
  if (rollSemitones >= 0) {
    std::vector<Chord> joined;
    for (const std::vector<Chord>& g : groupRolls(piece, grouped, rollSemitones)) joined.push_back(joinChords(piece, g));
    grouped = std::move(joined);
  }
  std::vector<LineChord> out;
  out.reserve(grouped.size());
  for (const Chord& c : grouped) {
    LineChord lc;
    lc.onsetSec = c.onsetSec;
    lc.notes.reserve(c.notes.size());
    for (int idx : c.notes) {
      const Note& n = piece.notes[idx];
      bool dup = false;
      for (const LineNote& ln : lc.notes) {
        if (ln.pitch == n.pitch) {
          lc.duplicateOf.push_back(idx);
          lc.duplicateOf.push_back(ln.noteIndex);
          dup = true;
          break;
        }
      }
      if (dup) continue;
      LineNote ln;
      ln.noteIndex = idx;
      ln.pitch = n.pitch;
      ln.uMm = sign * keyboard.lateralMm(std::clamp(n.pitch, 0, 127));
      ln.black = Keyboard::isBlack(n.pitch);
      ln.fixedFinger = (n.finger >= 1 && n.finger <= 5) ? n.finger : 0;
      ln.offsetSec = n.offsetSec;
      lc.notes.push_back(ln);
    }
    std::sort(lc.notes.begin(), lc.notes.end(),
              [](const LineNote& a, const LineNote& b) { return a.uMm < b.uMm; });
    out.push_back(std::move(lc));
  }
  // The tonic counts in scale-wise (stepwise) motion only: a single note a step or less from the
  // single notes before and after it (one of them at the ends of the line). Keys are estimated
  // for those notes only; a window of 0 turns the tonic off.
  const auto step = [&](std::size_t i, std::size_t j) {
    return out[i].notes.size() == 1 && out[j].notes.size() == 1 &&
           std::abs(out[i].notes[0].pitch - out[j].notes[0].pitch) <= 2;
  };
  if (keyWindowSec > 0.0) {
    std::vector<bool> wanted(piece.notes.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < out.size(); ++i) {
      if ((i == 0 || step(i - 1, i)) && (i + 1 == out.size() || step(i, i + 1)) &&
          out[i].notes.size() == 1) {
        wanted[out[i].notes[0].noteIndex] = any = true;
      }
    }
    if (any) {
      const std::vector<KeyEstimate> keys = localKeys(piece, keyWindowSec, &wanted);
      for (LineChord& c : out) {
        LineNote& ln = c.notes[0];
        if (c.notes.size() == 1 && wanted[ln.noteIndex]) {
          const int tonic = keys[ln.noteIndex].tonic;
          ln.tonic = tonic >= 0 && ((ln.pitch % 12) + 12) % 12 == tonic;
        }
      }
    }
  }
  for (std::size_t i = 1; i < out.size(); ++i) {
    out[i].gapBeforeSec = out[i].onsetSec - out[i - 1].onsetSec;
    out[i].repeat = out[i].notes.size() == 1 && out[i - 1].notes.size() == 1 &&
                    out[i].notes[0].pitch == out[i - 1].notes[0].pitch;
  }
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    if (out[i].notes.size() != 1) continue;
    if (i > 0 && out[i].onsetSec - out[i - 1].onsetSec < phraseGapSec) continue;
    const double d = out[i + 1].notes.front().uMm - out[i].notes[0].uMm;
    out[i].phraseDir = d > 0 ? 1 : (d < 0 ? -1 : 0);
  }
  markCarriedNotes(out);
  return out;
}

void markCarriedNotes(std::vector<LineChord>& chords) {
  std::vector<LineNote> live;  // notes of the chords so far that may still sound
  for (LineChord& c : chords) {
    c.carriedNote = -1;
    std::erase_if(live, [&](const LineNote& n) { return n.offsetSec < c.onsetSec + kCarriedMinSec; });
    const LineNote* best = nullptr;
    for (const LineNote& n : live) {
      if (!best || n.offsetSec > best->offsetSec || (n.offsetSec == best->offsetSec && n.noteIndex < best->noteIndex)) best = &n;
    }
    if (best) {
      c.carriedNote = best->noteIndex;
      c.carriedPitch = best->pitch;
      c.carriedUMm = best->uMm;
      c.carriedOffsetSec = best->offsetSec;
    }
    live.insert(live.end(), c.notes.begin(), c.notes.end());
  }
}

// --- chord states ----------------------------------------------------------------------------
namespace {

// Appends every valid state of `chord` to `out`, leaving its carried note aside. Fingers are
// 1-based in ChordState.
void appendBaseStates(const LineChord& chord, const HandModel& hand, const SpeedCostConfig& cfg,
                      bool honourFixed, std::vector<ChordState>& out) {
  const int n = static_cast<int>(chord.notes.size());
  if (n == 0 || n > 5) return;
  if (n == 1) {
    const LineNote& ln = chord.notes[0];
    for (int f = 1; f <= 5; ++f) {
      if (honourFixed && ln.fixedFinger && ln.fixedFinger != f) continue;
      ChordState s;
      s.size = 1;
      s.fingers[0] = static_cast<std::uint8_t>(f);
      s.handMm = static_cast<float>(ln.uMm - hand.refOffsetMm[f - 1]);
      // A key played again costs its finger nothing more: the weak-finger cost spreads the work
      // of a passage, and a repetition adds none.
      double c = chord.repeat ? 0.0 : cfg.fingerUse[f - 1];
      if (ln.black && f == 1) c += cfg.thumbOnBlack;
      if (ln.black && f == 5) c += cfg.fifthOnBlack;
      if (ln.tonic && f == 1) c += cfg.thumbOnTonic;
      if (chord.phraseDir > 0) c += cfg.phraseStart * (f - 1);
      if (chord.phraseDir < 0) c += cfg.phraseStart * (5 - f);
      s.nodeCost = static_cast<float>(c);
      out.push_back(s);
    }
    return;
  }
  // Every increasing n-subset of {1..5}, in mask order (deterministic ties).
  for (int mask = 0; mask < 32; ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) != n) continue;
    ChordState s;
    s.size = static_cast<std::uint8_t>(n);
    int k = 0;
    for (int f = 1; f <= 5; ++f) {
      if (mask & (1 << (f - 1))) s.fingers[k++] = static_cast<std::uint8_t>(f);
    }
    bool ok = true;
    double c = 0.0, h = 0.0;
    for (int i = 0; i < n && ok; ++i) {
      const LineNote& ln = chord.notes[i];
      const int f = s.fingers[i];
      if (honourFixed && ln.fixedFinger && ln.fixedFinger != f) ok = false;
      h += ln.uMm - hand.refOffsetMm[f - 1];
      // No finger-use cost inside a chord: which fingers a chord takes is a matter of its spans
      // (the weak-finger cost is about passages, where it spreads the work).

      if (ln.black && f == 1) c += cfg.thumbOnBlack;
      if (ln.black && f == 5) c += cfg.fifthOnBlack;
      if (ln.tonic && f == 1) c += cfg.thumbOnTonic;
      for (int j = i + 1; j < n && ok; ++j) {
        const double span = chord.notes[j].uMm - ln.uMm;
        if (span > hand.spanMaxMm[f - 1][s.fingers[j] - 1]) ok = false;
        if (span < hand.chordMinSpanMm[f - 1][s.fingers[j] - 1]) ok = false;
        const double comfort = hand.spanComfortMm[f - 1][s.fingers[j] - 1];
        if (span > comfort) c += cfg.chordStretchWeight * (span - comfort) / kSemitoneMm;
      }
      if (i + 1 < n) {
        const int g = s.fingers[i + 1];
        const double span = chord.notes[i + 1].uMm - ln.uMm;
        c += cfg.chordSpanWeight * spanCost(f - 1, g - 1, span, hand, cfg);
        c += cfg.chordFingerGap * (g - f - 1);
      }
    }
    if (!ok) continue;
    s.handMm = static_cast<float>(h / n);
    s.nodeCost = static_cast<float>(c);
    out.push_back(s);
  }
}

// The distance from finger f's key (at u) to finger g's (at v), positive where g lies on its own
// side of f (toward the little finger for g > f), and whether it is beyond the pair's widest span.
double fingerSpan(int f, double u, int g, double v) { return (g > f ? 1.0 : -1.0) * (v - u); }
bool beyondWidestSpan(int f, double u, int g, double v, const HandModel& hand) {
  return fingerSpan(f, u, g, v) > hand.spanMaxMm[std::min(f, g) - 1][std::max(f, g) - 1];
}

// Whether finger f (holding the chord's carried note) can keep it while state s plays the chord.
bool carriedFits(const LineChord& chord, const ChordState& s, int f, const HandModel& hand) {
  for (int j = 0; j < s.size; ++j) {
    const int g = s.fingers[j];
    const LineNote& n = chord.notes[static_cast<std::size_t>(j)];
    if (g == f || n.pitch == chord.carriedPitch) return false;
    if (f > 1 && g > 1 && fingerSpan(f, chord.carriedUMm, g, n.uMm) < 0.0) return false;  // two long fingers crossing
    if (beyondWidestSpan(f, chord.carriedUMm, g, n.uMm, hand)) return false;
  }
  return true;
}

// appendBaseStates, each state once per finger that could be holding the carried note (first
// with none).
void appendStates(const LineChord& chord, const HandModel& hand, const SpeedCostConfig& cfg,
                  bool honourFixed, std::vector<ChordState>& out) {
  const std::size_t first = out.size();
  appendBaseStates(chord, hand, cfg, honourFixed, out);
  if (chord.carriedNote < 0) return;
  const std::vector<ChordState> base(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.resize(first);
  for (const ChordState& s : base) {
    out.push_back(s);
    for (int f = 1; f <= 5; ++f) {
      if (!carriedFits(chord, s, f, hand)) continue;
      ChordState c = s;
      c.carried = static_cast<std::uint8_t>(f);
      out.push_back(c);
    }
  }
}

inline double pairBias(int a, double ua, bool blackA, int pa, int b, double ub, bool blackB, int pb,
                       const HandModel& hand, const SpeedCostConfig& cfg) {
  if (pa == pb) return a == b ? cfg.repeatSameFinger : cfg.repeatOtherFinger;
  if (a == b) return cfg.sameFingerNewKey;
  const bool up = ub > ua;
  const double d = std::fabs(ub - ua);
  double c = up ? cfg.up[a - 1][b - 1] : cfg.down[a - 1][b - 1];
  const bool crossing = up ? (b < a) : (b > a);
  if (crossing) {
    c += crossingCost(a, b, d, cfg);
    if (up && b == 1 && blackB && !blackA) c += cfg.crossingWhiteToBlackThumb;
    if (!blackA && !blackB && std::abs(pb - pa) >= 2) c += cfg.crossingAcrossBlack;
  } else {
    // (Beyond the two fingers' widest span no hand stretches: it is placed anew, as it is for the
    // same finger on a new key, and that is all it costs at most.)
    const int lo = std::min(a, b) - 1, hi = std::max(a, b) - 1;
    const double span = spanCost(lo, hi, d, hand, cfg);
    c += d > hand.spanMaxMm[lo][hi] ? std::min(span, cfg.sameFingerNewKey) : span;
  }
  return c;
}

}  // namespace

std::vector<ChordState> chordStates(const LineChord& chord, const HandModel& hand,
                                    const SpeedCostConfig& cfg, bool honourFixed) {
  std::vector<ChordState> out;
  appendStates(chord, hand, cfg, honourFixed, out);
  return out;
}

// --- transition cost --------------------------------------------------------------------------
double transitionCost(const LineChord& a, const ChordState& sa, const LineChord& b,
                      const ChordState& sb, const HandModel& hand, const SpeedCostConfig& cfg) {
  const double gap = b.onsetSec - a.onsetSec;
  const double dt = std::max(gap, cfg.minDtSec);
  const double speed = cfg.speedWeight * std::fabs(double(sb.handMm) - double(sa.handMm)) / dt / 1000.0;
  const double full = cfg.biasFullRatio * a.gapBeforeSec;
  const double fade = a.gapBeforeSec > 0.0 && gap > full ? full / gap : 1.0;
  const int na = sa.size, nb = sb.size;
  // The carried note keeps the finger the path gave it (struck in a, or carried by a) while that
  // finger can keep it; let go, it is cut short as a held note is (below; for a note of a, the
  // held-note terms below count it already).
  double held = 0.0;
  {
    int f = 0;
    bool ofA = false;
    if (b.carriedNote >= 0) {
      for (int i = 0; i < na; ++i) {
        if (a.notes[static_cast<std::size_t>(i)].noteIndex == b.carriedNote) f = sa.fingers[i], ofA = true;
      }
      if (!ofA && a.carriedNote == b.carriedNote) f = sa.carried;
    }
    if (sb.carried != 0 && sb.carried != f) return std::numeric_limits<double>::infinity();  // (cheap first)
    const int keeps = f != 0 && carriedFits(b, sb, f, hand) ? f : 0;
    if (sb.carried != keeps) return std::numeric_limits<double>::infinity();
    if (f != 0 && keeps == 0 && !ofA) held += cfg.heldFinger * std::min(b.carriedOffsetSec - b.onsetSec, cfg.heldFingerCapSec);
  }
  // A finger taken to another key while its note still sounds cuts that note short (not faded:
  // the note is as long at any tempo).
  if (cfg.heldFinger > 0.0 || cfg.heldCrossing > 0.0 || cfg.heldStretch > 0.0) {
    for (int i = 0; i < na; ++i) {
      const double cut = std::min(a.notes[i].offsetSec - b.onsetSec, cfg.heldFingerCapSec);
      if (cut <= 0.0) continue;
      const int fa = sa.fingers[i];
      for (int j = 0; j < nb; ++j) {
        const int fb = sb.fingers[j];
        if (fa == fb && a.notes[i].pitch != b.notes[j].pitch) held += cfg.heldFinger * cut;
        // (The thumb passes under the others, and they over it: that is no such crossing.)
        if (fa > 1 && fb > 1 && fa != fb && (fb - fa) * (b.notes[j].uMm - a.notes[i].uMm) < 0.0) held += cfg.heldCrossing;
        // (Nor can a hand keep a key farther from the new one than the two fingers' widest span.)
        if (fa != fb && beyondWidestSpan(fa, a.notes[i].uMm, fb, b.notes[j].uMm, hand)) held += cfg.heldStretch * cut;
      }
    }
  }
  if (na == 1 && nb == 1) {
    const LineNote& x = a.notes[0];
    const LineNote& y = b.notes[0];
    return speed + held + fade * pairBias(sa.fingers[0], x.uMm, x.black, x.pitch, sb.fingers[0], y.uMm,
                                          y.black, y.pitch, hand, cfg);
  }
  // Outer voices: the thumb-side notes and the little-finger-side notes, averaged.
  const LineNote& lo0 = a.notes[0];
  const LineNote& lo1 = b.notes[0];
  const LineNote& hi0 = a.notes[na - 1];
  const LineNote& hi1 = b.notes[nb - 1];
  double c = 0.5 * pairBias(sa.fingers[0], lo0.uMm, lo0.black, lo0.pitch, sb.fingers[0], lo1.uMm,
                            lo1.black, lo1.pitch, hand, cfg);
  c += 0.5 * pairBias(sa.fingers[na - 1], hi0.uMm, hi0.black, hi0.pitch, sb.fingers[nb - 1],
                      hi1.uMm, hi1.black, hi1.pitch, hand, cfg);
  // Inner fingers kept on a different key.
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      if (sa.fingers[i] == sb.fingers[j] && a.notes[i].pitch != b.notes[j].pitch) {
        const bool outer = (i == 0 && j == 0) || (i == na - 1 && j == nb - 1);
        if (!outer) c += cfg.sameFingerInChords;
      }
    }
  }
  return speed + held + fade * c;
}

double pathCost(std::span<const LineChord> chords, std::span<const ChordState> states,
                const HandModel& hand, const SpeedCostConfig& cfg) {
  assert(chords.size() == states.size());
  double total = 0.0;
  for (std::size_t i = 0; i < chords.size(); ++i) {
    total += states[i].nodeCost;
    if (i > 0) total += transitionCost(chords[i - 1], states[i - 1], chords[i], states[i], hand, cfg);
  }
  return total;
}

// --- Viterbi -----------------------------------------------------------------------------------
std::vector<ChordState> solveLine(std::span<const LineChord> chords, const HandModel& hand,
                                  const SpeedCostConfig& cfg, double* totalCost) {
  const std::size_t m = chords.size();
  std::vector<ChordState> result(m);
  if (totalCost) *totalCost = 0.0;
  if (m == 0) return result;

  // Forward pass over two rolling columns of states and path costs (a column holds at most
  // kMaxChordStates); only the back pointers are kept per column, and the states of the chosen
  // path are generated again on the way back. This keeps memory at ~40 bytes per chord.
  constexpr std::size_t kMaxColumn = kMaxChordStates;
  std::vector<ChordState> prevStates, curStates;
  prevStates.reserve(kMaxColumn);
  curStates.reserve(kMaxColumn);
  std::array<double, kMaxColumn> prev{}, cur{};
  std::vector<std::array<std::uint8_t, kMaxColumn>> back(m);
  appendStates(chords[0], hand, cfg, true, prevStates);
  assert(!prevStates.empty() && prevStates.size() <= kMaxColumn);
  for (std::size_t s = 0; s < prevStates.size(); ++s) prev[s] = prevStates[s].nodeCost;
  for (std::size_t c = 1; c < m; ++c) {
    curStates.clear();
    appendStates(chords[c], hand, cfg, true, curStates);
    assert(!curStates.empty() && curStates.size() <= kMaxColumn && "every column needs a state");
    for (std::size_t t = 0; t < curStates.size(); ++t) {
      double best = std::numeric_limits<double>::infinity();
      std::size_t arg = 0;
      for (std::size_t s = 0; s < prevStates.size(); ++s) {
        const double v =
            prev[s] + transitionCost(chords[c - 1], prevStates[s], chords[c], curStates[t], hand, cfg);
        if (v < best) {
          best = v;
          arg = s;
        }
      }
      cur[t] = best + curStates[t].nodeCost;
      back[c][t] = static_cast<std::uint8_t>(arg);
    }
    prev = cur;
    std::swap(prevStates, curStates);
  }
  std::size_t bestT = 0;
  for (std::size_t t = 1; t < prevStates.size(); ++t) {
    if (prev[t] < prev[bestT]) bestT = t;
  }
  if (totalCost) *totalCost = prev[bestT];
  std::size_t t = bestT;
  result[m - 1] = prevStates[t];
  for (std::size_t c = m - 1; c-- > 0;) {
    t = back[c + 1][t];
    curStates.clear();
    appendStates(chords[c], hand, cfg, true, curStates);
    result[c] = curStates[t];
  }
  return result;
}

// --- chord reduction ---------------------------------------------------------------------------
ChordReduction makeChordPlayable(LineChord& c, const HandModel& hand, const SpeedCostConfig& cfg) {
  ChordReduction out;
  if (c.notes.size() == 1) return out;  // one key: every finger can play it (fixed ones are 1..5)
  std::vector<ChordState> tmp;
  appendStates(c, hand, cfg, true, tmp);
  if (!tmp.empty()) return out;
  tmp.clear();
  appendStates(c, hand, cfg, false, tmp);
  if (!tmp.empty()) {
    for (LineNote& ln : c.notes) {
      if (ln.fixedFinger) {
        out.released.push_back(ln);
        ln.fixedFinger = 0;
      }
    }
    return out;
  }
  // Greedy reduction.
  std::vector<LineNote> all = c.notes;
  for (LineNote& ln : all) ln.fixedFinger = 0;
  std::vector<int> order;
  const int n = static_cast<int>(all.size());
  order.push_back(n - 1);
  if (n > 1) order.push_back(0);
  for (int i = n - 2; i >= 1; --i) order.push_back(i);
  LineChord kept;
  kept.onsetSec = c.onsetSec;
  kept.duplicateOf = c.duplicateOf;
  for (int i : order) {
    LineChord trial = kept;
    trial.notes.push_back(all[i]);
    std::sort(trial.notes.begin(), trial.notes.end(),
              [](const LineNote& x, const LineNote& y) { return x.uMm < y.uMm; });
    tmp.clear();
    appendStates(trial, hand, cfg, false, tmp);
    if (!tmp.empty()) {
      kept = std::move(trial);
    } else {
      out.dropped.push_back(all[i]);
    }
  }
  c = std::move(kept);
  return out;
}

namespace {

// Makes every chord playable (makeChordPlayable), reporting what was released or dropped.
void makePlayable(std::vector<LineChord>& chords, const Piece& piece, const HandModel& hand,
                  const SpeedCostConfig& cfg, std::vector<int>& dropped,
                  std::vector<std::string>& concerns) {
  for (LineChord& c : chords) {
    const ChordReduction r = makeChordPlayable(c, hand, cfg);
    for (const LineNote& ln : r.released) {
      concerns.push_back("note " + std::to_string(ln.noteIndex) + " (" + spellPitch(ln.pitch) +
                         "): fixed finger " + std::to_string(ln.fixedFinger) +
                         " cannot play this chord; released");
    }
    for (const LineNote& ln : r.dropped) {
      dropped.push_back(ln.noteIndex);
      concerns.push_back("note " + std::to_string(ln.noteIndex) + " (" + spellPitch(ln.pitch) +
                         " at " + std::to_string(piece.notes[ln.noteIndex].onsetSec) +
                         " s): chord wider than the hand or more than five keys; not fingered");
    }
  }
}

// Rolled chords are fingered as one chord up to an octave, and no wider than the hand's widest
// span (thumb to little finger).
int rollSemitones(const HandModel& hand, const Keyboard& keyboard) {
  const double semitoneMm = keyboard.config().whiteKeyPitchMm * 7.0 / 12.0;
  return std::min(12, static_cast<int>(std::floor(hand.spanMaxMm[0][kFingers - 1] / semitoneMm)));
}

}  // namespace

std::vector<LineChord> playableLineChords(const Piece& piece, Hand h, const Keyboard& keyboard,
                                          const HandModel& hand, const PlanOptions& opt,
                                          std::vector<int>* dropped,
                                          std::vector<std::string>* concerns) {
  std::vector<LineChord> chords =
      buildLineChords(piece, h, keyboard, opt.speed.thumbOnTonic != 0.0 ? opt.speed.keyWindowSec : 0.0,
                      opt.speed.phraseGapSec, rollSemitones(hand, keyboard));
  std::vector<int> droppedHere;
  std::vector<std::string> concernsHere;
  makePlayable(chords, piece, hand, opt.speed, dropped ? *dropped : droppedHere,
               concerns ? *concerns : concernsHere);
  markCarriedNotes(chords);  // again: a note left out of its chord is carried by none
  return chords;
}

void applyPath(std::span<const LineChord> chords, std::span<const ChordState> path,
               std::vector<int>& fingerPerNote) {
  assert(chords.size() == path.size());
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const LineChord& c = chords[i];
    const ChordState& s = path[i];
    for (std::size_t k = 0; k < c.notes.size() && k < s.size; ++k) {
      fingerPerNote[c.notes[k].noteIndex] = s.fingers[k];
    }
    for (std::size_t k = 0; k + 1 < c.duplicateOf.size(); k += 2) {
      fingerPerNote[c.duplicateOf[k]] = fingerPerNote[c.duplicateOf[k + 1]];
    }
  }
}

namespace {

void planHand(const Piece& piece, Hand h, const Keyboard& keyboard, const HandModel& hand,
              const PlanOptions& opt, PlanResult& res) {
  HandPlanStats& st = h == Hand::Right ? res.right : res.left;
  std::vector<int> dropped;
  std::vector<LineChord> chords =
      playableLineChords(piece, h, keyboard, hand, opt, &dropped, &res.notesOfConcern);
  for (const Note& n : piece.notes) st.notes += n.hand == h ? 1 : 0;
  st.chords = static_cast<int>(chords.size());
  if (chords.empty()) return;
  st.unfingered = static_cast<int>(dropped.size());

  std::vector<ChordState> path;
  if (opt.model == CostModelKind::Parncutt) {
    std::vector<std::vector<int>> pitches, fixed;
    for (const LineChord& c : chords) {
      std::vector<int> p, f;
      // Parncutt works in pitch order (ascending); line order is ascending u, which for the left
      // hand is descending pitch.
      for (const LineNote& ln : c.notes) {
        p.push_back(ln.pitch);
        f.push_back(ln.fixedFinger);
      }
      if (h == Hand::Left) {
        std::reverse(p.begin(), p.end());
        std::reverse(f.begin(), f.end());
      }
      pitches.push_back(std::move(p));
      fixed.push_back(std::move(f));
    }
    ParncuttChordSolution sol = parncuttSolveChords(pitches, h, fixed);
    st.cost = sol.cost;
    path.resize(chords.size());
    for (std::size_t i = 0; i < chords.size(); ++i) {
      std::vector<int> fs = sol.fingers[i];
      if (h == Hand::Left) std::reverse(fs.begin(), fs.end());
      ChordState s;
      s.size = static_cast<std::uint8_t>(fs.size());
      for (std::size_t k = 0; k < fs.size() && k < 5; ++k) s.fingers[k] = static_cast<std::uint8_t>(fs[k]);
      path[i] = s;
    }
  } else {
    path = solveLine(chords, hand, opt.speed, &st.cost);
  }

  applyPath(chords, path, res.finger);
  for (std::size_t i = 0; i < chords.size(); ++i) {
    const LineChord& c = chords[i];
    const ChordState& s = path[i];
    // Hard span limits: within the chord (the state space already excludes them; counted as a check).
    for (std::size_t x = 0; x < c.notes.size() && x < s.size; ++x) {
      for (std::size_t y = x + 1; y < c.notes.size() && y < s.size; ++y) {
        const int fa = s.fingers[x], fb = s.fingers[y];
        if (fa >= fb || c.notes[y].uMm - c.notes[x].uMm > hand.spanMaxMm[fa - 1][fb - 1]) {
          ++st.spanViolations;
        }
      }
    }
  }
}

}  // namespace

PlanResult planFingering(const Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                         const PlanOptions& options) {
  PlanResult res;
  res.finger.assign(piece.notes.size(), 0);
  planHand(piece, Hand::Right, keyboard, hand, options, res);
  planHand(piece, Hand::Left, keyboard, hand, options, res);
  return res;
}

}  // namespace kenban
