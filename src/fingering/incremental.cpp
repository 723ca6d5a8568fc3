// Sections: the Viterbi step, construction and access, score mode, free play, observations,
// free-play chords.
#include "fingering/incremental.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>

namespace kenban {

namespace {

// --- the Viterbi step ----------------------------------------------------------------------------
// cur[t] = min over s of prev[s] + edge(s, t), plus t's node cost; ties go to the lowest s. The
// arithmetic is solveLine's, term for term, so that equal inputs give bit-equal costs and paths.
void stepColumn(const LineChord& a, std::span<const ChordState> sa, const double* prev,
                const LineChord& b, std::span<const ChordState> sb, double* cur, std::uint8_t* back,
                const HandModel& hand, const SpeedCostConfig& cfg) {
  for (std::size_t t = 0; t < sb.size(); ++t) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t arg = 0;
    for (std::size_t s = 0; s < sa.size(); ++s) {
      const double v = prev[s] + transitionCost(a, sa[s], b, sb[t], hand, cfg);
      if (v < best) {
        best = v;
        arg = s;
      }
    }
    cur[t] = best + sb[t].nodeCost;
    back[t] = static_cast<std::uint8_t>(arg);
  }
}

std::size_t argMin(const double* cost, std::size_t n) {
  std::size_t best = 0;
  for (std::size_t t = 1; t < n; ++t) {
    if (cost[t] < cost[best]) best = t;
  }
  return best;
}

bool sameState(const ChordState& a, const ChordState& b) {
  return a.size == b.size && std::equal(a.fingers.begin(), a.fingers.begin() + a.size, b.fingers.begin());
}

}  // namespace

// --- construction and access ---------------------------------------------------------------------
IncrementalPlanner::IncrementalPlanner(std::vector<LineChord> chords, const HandModel& hand,
                                       const SpeedCostConfig& cfg, int lagColumns)
    : hand_(hand), cfg_(cfg), lag_(lagColumns) {
  assert(lagColumns >= 0 && "the lag bound counts columns behind the newest");
  columns_.reserve(chords.size());
  path_.reserve(chords.size());
  for (LineChord& c : chords) addColumn(std::move(c));
}

IncrementalPlanner::IncrementalPlanner(const HandModel& hand, const SpeedCostConfig& cfg, int lagColumns)
    : hand_(hand), cfg_(cfg), lag_(lagColumns) {
  assert(lagColumns >= 0 && "the lag bound counts columns behind the newest");
}

void IncrementalPlanner::addColumn(LineChord chord) {
  assert(!chord.notes.empty() && "a column needs a note");
  Column col;
  col.states = chordStates(chord, hand_, cfg_);
  if (col.states.empty()) {  // planFingering's reduction, so both see the same columns
    makeChordPlayable(chord, hand_, cfg_);
    col.states = chordStates(chord, hand_, cfg_);
  }
  assert(!col.states.empty() && col.states.size() <= kMaxStates);
  col.chord = std::move(chord);
  columns_.push_back(std::move(col));
  path_.emplace_back();
}

const LineChord& IncrementalPlanner::chord(int column) const {
  assert(column >= 0 && column < columns());
  return columns_[column].chord;
}

std::span<const ChordState> IncrementalPlanner::states(int column) const {
  assert(column >= 0 && column < columns());
  return columns_[column].states;
}

CommitCause IncrementalPlanner::commitCause(int column) const {
  assert(column >= 0 && column < columns());
  return columns_[column].cause;
}

void IncrementalPlanner::invalidate() {
  planEnd_ = committed_;
  forwardEnd_ = committed_;
  baseCost_ = 0.0;
}

// --- score mode -----------------------------------------------------------------------------------
void IncrementalPlanner::solveRange(int begin, int end) {
  if (begin >= end) return;
  const std::size_t len = static_cast<std::size_t>(end - begin);
  if (windowBack_.size() < len) windowBack_.resize(len);
  std::array<double, kMaxStates> prev{}, cur{};
  const Column& first = columns_[begin];
  for (std::size_t t = 0; t < first.states.size(); ++t) {
    if (begin == 0) {
      prev[t] = first.states[t].nodeCost;
    } else {  // the committed state is the column before's only state, at cost 0
      const Column& before = columns_[begin - 1];
      prev[t] = transitionCost(before.chord, path_[begin - 1], first.chord, first.states[t], hand_, cfg_) +
                first.states[t].nodeCost;
    }
  }
  for (int c = begin + 1; c < end; ++c) {
    const Column& a = columns_[c - 1];
    const Column& b = columns_[c];
    stepColumn(a.chord, a.states, prev.data(), b.chord, b.states, cur.data(),
               windowBack_[c - begin].data(), hand_, cfg_);
    prev = cur;
  }
  std::size_t t = argMin(prev.data(), columns_[end - 1].states.size());
  path_[end - 1] = columns_[end - 1].states[t];
  for (int c = end - 1; c > begin; --c) {
    t = windowBack_[c - begin][t];
    path_[c - 1] = columns_[c - 1].states[t];
  }
}

std::span<const ChordState> IncrementalPlanner::plan(int fromColumn, int windowColumns) {
  assert(windowColumns >= 1 && "a window holds at least one column");
  const int n = columns();
  const int from = std::clamp(fromColumn, committed_, n);
  const int end = windowColumns >= n - from ? n : from + windowColumns;
  solveRange(committed_, end);
  planEnd_ = std::max(end, committed_);
  return {path_.data(), static_cast<std::size_t>(planEnd_)};
}

void IncrementalPlanner::commit(int upToColumn) {
  const int upTo = std::min(upToColumn, columns());
  if (upTo <= committed_) return;
  if (upTo > planEnd_) {
    solveRange(committed_, upTo);
    planEnd_ = upTo;
  }
  for (int c = committed_; c < upTo; ++c) columns_[c].cause = CommitCause::Plan;
  committed_ = upTo;
  // The plan beyond stays valid (it starts from these states); the online forward does not.
  forwardEnd_ = committed_;
  baseCost_ = 0.0;
}

int IncrementalPlanner::columnsWithin(int fromColumn, double seconds) const {
  const int n = columns();
  if (fromColumn < 0 || fromColumn >= n) return 0;
  const double limit = columns_[fromColumn].chord.onsetSec + seconds;
  int c = fromColumn + 1;
  while (c < n && columns_[c].chord.onsetSec < limit) ++c;
  return c - fromColumn;
}

// --- free play ------------------------------------------------------------------------------------
void IncrementalPlanner::ensureForward() {
  const int n = columns();
  if (forwardEnd_ <= committed_) {
    forwardEnd_ = committed_;
    if (committed_ >= n) return;
    const Column& first = columns_[committed_];
    for (std::size_t t = 0; t < first.states.size(); ++t) {
      if (committed_ == 0) {
        cost_[t] = first.states[t].nodeCost;
      } else {
        // baseCost_ keeps the costs bit-equal to solveLine's when every open column converged.
        const Column& before = columns_[committed_ - 1];
        const double v = baseCost_ + transitionCost(before.chord, path_[committed_ - 1], first.chord,
                                                    first.states[t], hand_, cfg_);
        cost_[t] = v + first.states[t].nodeCost;
      }
    }
    forwardEnd_ = committed_ + 1;
  }
  std::array<double, kMaxStates> next{};
  for (; forwardEnd_ < n; ++forwardEnd_) {
    const Column& a = columns_[forwardEnd_ - 1];
    Column& b = columns_[forwardEnd_];
    stepColumn(a.chord, a.states, cost_.data(), b.chord, b.states, next.data(), b.back.data(), hand_,
               cfg_);
    cost_ = next;
  }
}

void IncrementalPlanner::commitAlong(int upTo, std::size_t t, CommitCause cause) {
  for (int c = upTo; c >= committed_; --c) {
    path_[c] = columns_[c].states[t];
    columns_[c].cause = cause;
    if (c > committed_) t = columns_[c].back[t];
  }
  committed_ = upTo + 1;
  planEnd_ = committed_;
}

std::span<const ChordState> IncrementalPlanner::newlyCommitted(int from) const {
  from = std::min(from, committed_);
  return {path_.data() + from, static_cast<std::size_t>(committed_ - from)};
}

std::span<const ChordState> IncrementalPlanner::push(LineChord chord) {
  const int before = committed_;
  addColumn(std::move(chord));
  ensureForward();
  const int newest = columns() - 1;
  // Converge: the states the newest column's best paths pass through, column by column back; the
  // first column where they are one state is decided, with everything before it.
  std::uint32_t alive = (1u << columns_[newest].states.size()) - 1u;
  int c = newest;
  while (std::popcount(alive) > 1 && c > committed_) {
    std::uint32_t prev = 0;
    for (std::uint32_t m = alive; m; m &= m - 1) prev |= 1u << columns_[c].back[std::countr_zero(m)];
    alive = prev;
    --c;
  }
  if (std::popcount(alive) == 1) {
    if (c == newest) baseCost_ = cost_[0];  // the forward restarts after it: keep its cost
    commitAlong(c, static_cast<std::size_t>(std::countr_zero(alive)), CommitCause::Convergence);
  } else if (newest - committed_ >= lag_) {
    // The lag bound: the best state's path at the lag is taken, and the open columns are solved
    // again from it (their best paths may have run through states now excluded).
    const int d = newest - lag_;
    std::size_t t = argMin(cost_.data(), columns_[newest].states.size());
    for (int k = newest; k > d; --k) t = columns_[k].back[t];
    commitAlong(d, t, CommitCause::Lag);
    forwardEnd_ = committed_;
    baseCost_ = 0.0;
    ensureForward();
  }
  return newlyCommitted(before);
}

std::span<const ChordState> IncrementalPlanner::finish() {
  const int before = committed_;
  ensureForward();
  const int n = columns();
  if (committed_ < n) {
    const std::size_t t = argMin(cost_.data(), columns_[n - 1].states.size());
    baseCost_ = cost_[t];
    commitAlong(n - 1, t, CommitCause::Finish);
  }
  return newlyCommitted(before);
}

std::span<const ChordState> IncrementalPlanner::current() {
  ensureForward();
  const int n = columns();
  if (committed_ < n) {
    std::size_t t = argMin(cost_.data(), columns_[n - 1].states.size());
    for (int c = n - 1; c >= committed_; --c) {
      path_[c] = columns_[c].states[t];
      if (c > committed_) t = columns_[c].back[t];
    }
    planEnd_ = committed_;  // the open columns now hold the traced path, not a window plan
  }
  return {path_.data(), path_.size()};
}

// --- observations ---------------------------------------------------------------------------------
bool IncrementalPlanner::reanchor(int column, const std::function<bool(const ChordState&)>& consistent) {
  assert(column >= 0 && column < columns());
  std::vector<ChordState> kept;
  for (const ChordState& s : columns_[column].states) {
    if (consistent(s)) kept.push_back(s);
  }
  if (kept.empty()) return false;
  columns_[column].states = std::move(kept);
  if (column < committed_) {
    for (int c = column; c < committed_; ++c) columns_[c].cause = CommitCause::Open;
    committed_ = column;
  }
  invalidate();
  return true;
}

bool IncrementalPlanner::reanchorHandAt(int column, double handMm, double toleranceMm) {
  assert(column >= 0 && column < columns());
  const auto near = [&](const ChordState& s) { return std::fabs(s.handMm - handMm) <= toleranceMm; };
  if (reanchor(column, near)) return true;
  const std::vector<ChordState>& st = columns_[column].states;
  const ChordState nearest = *std::min_element(st.begin(), st.end(), [&](const ChordState& a, const ChordState& b) {
    return std::fabs(a.handMm - handMm) < std::fabs(b.handMm - handMm);
  });
  return reanchor(column, [&](const ChordState& s) { return sameState(s, nearest); });
}

bool IncrementalPlanner::excludeFinger(int column, int slot, int finger) {
  return reanchor(column, [&](const ChordState& s) { return slot >= s.size || s.fingers[slot] != finger; });
}

// --- free-play chords -----------------------------------------------------------------------------
LineChord playedLineChord(std::span<const int> pitches, std::span<const int> noteIds, double onsetSec,
                          Hand hand, const Keyboard& keyboard, const LineChord* previous) {
  assert(pitches.size() == noteIds.size());
  const double sign = hand == Hand::Left ? -1.0 : 1.0;
  LineChord lc;
  lc.onsetSec = onsetSec;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    const auto dup = std::find_if(lc.notes.begin(), lc.notes.end(),
                                  [&](const LineNote& ln) { return ln.pitch == pitches[i]; });
    if (dup != lc.notes.end()) {
      lc.duplicateOf.push_back(noteIds[i]);
      lc.duplicateOf.push_back(dup->noteIndex);
      continue;
    }
    LineNote ln;
    ln.noteIndex = noteIds[i];
    ln.pitch = pitches[i];
    ln.uMm = sign * keyboard.lateralMm(std::clamp(pitches[i], 0, 127));
    ln.black = Keyboard::isBlack(pitches[i]);
    lc.notes.push_back(ln);
  }
  std::sort(lc.notes.begin(), lc.notes.end(), [](const LineNote& a, const LineNote& b) { return a.uMm < b.uMm; });
  if (previous) {
    lc.gapBeforeSec = onsetSec - previous->onsetSec;
    lc.repeat = lc.notes.size() == 1 && previous->notes.size() == 1 &&
                lc.notes[0].pitch == previous->notes[0].pitch;
  }
  return lc;
}

}  // namespace kenban
