// Incremental fingering: the planner's graph (planner.h) extended and solved a window at a time,
// for one hand, while a player moves through it.
//   score mode  the columns are known; plan() solves a window of W columns ahead of the player from
//               the last committed state, commit() fixes the columns behind the player.
//   free play   push() appends each played chord with one Viterbi step and commits the columns that
//               every surviving path agrees on (online Viterbi), or those a lag bound forces.
//   observation reanchor() restricts a column to the states consistent with what was seen (where the
//               hand evidently was), and the next solve starts from them.
// Sections: the planner, free-play chords.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "fingering/planner.h"

namespace kenban {

// Why a column holds the state it holds.
enum class CommitCause : std::uint8_t {
  Open,         // not committed: its state, if any, is a plan
  Plan,         // commit() took it from a window plan
  Convergence,  // free play: every surviving path passes through it
  Lag,          // free play: the lag bound forced the best path's state
  Finish,       // free play: finish() took the best path's state
};

class IncrementalPlanner {
 public:
  static constexpr int kUnbounded = std::numeric_limits<int>::max();

  // Score mode: the columns of one hand, every one playable (see playableLineChords).
  IncrementalPlanner(std::vector<LineChord> chords, const HandModel& hand,
                     const SpeedCostConfig& cfg, int lagColumns = 16);
  // Free play: no columns yet; push() adds them. lagColumns bounds how far behind the newest
  // column a column may stay uncommitted (kUnbounded: only convergence commits).
  IncrementalPlanner(const HandModel& hand, const SpeedCostConfig& cfg, int lagColumns = 16);

  int columns() const { return static_cast<int>(columns_.size()); }
  int committedColumns() const { return committed_; }        // columns [0, this) are fixed
  const LineChord& chord(int column) const;
  std::span<const ChordState> states(int column) const;      // the states still allowed
  CommitCause commitCause(int column) const;
  int lagColumns() const { return lag_; }

  // --- score mode ---
  // Solves columns [committed, min(fromColumn + windowColumns, columns)) from the last committed
  // state, ending in the window's best state (nothing beyond the window is seen). Returns the path
  // of columns [0, end): committed states, then the plan. With no commits and an unbounded window
  // it is solveLine's path, ties included.
  std::span<const ChordState> plan(int fromColumn, int windowColumns);
  // Fixes columns [committed, upToColumn) at the latest plan's states; a column the latest plan
  // does not reach is planned first with a window ending at upToColumn.
  void commit(int upToColumn);
  // The number of columns from fromColumn whose onsets lie within `seconds` of fromColumn's
  // (at least 1 while fromColumn is a column): a window of T seconds as a column count.
  int columnsWithin(int fromColumn, double seconds) const;

  // --- free play ---
  // Appends a played chord (made playable first, see makeChordPlayable) and takes one forward
  // step, O(states^2). Returns the states of the columns this committed, oldest first (valid until
  // the next call that changes the planner).
  std::span<const ChordState> push(LineChord chord);
  // Commits every open column along the best path (the end of play). Returns them, as push().
  std::span<const ChordState> finish();
  // The best path over every column now: committed states, then the best open path.
  std::span<const ChordState> current();

  // --- observations ---
  // Keeps only the states of `column` for which `consistent` holds; false (and no change) when
  // none does. A committed column is reopened, with every column after it: an observation is the
  // one thing that changes a commitment, since it says what was in fact played.
  bool reanchor(int column, const std::function<bool(const ChordState&)>& consistent);
  // The hand was seen at handMm (line coordinate u: x for the right hand, -x for the left): keeps
  // the states standing within toleranceMm of it, else the one nearest to it.
  bool reanchorHandAt(int column, double handMm, double toleranceMm);
  // The note at `slot` of the column (line order) was evidently not played with `finger`.
  bool excludeFinger(int column, int slot, int finger);

 private:
  static constexpr std::size_t kMaxStates = kMaxChordStates;  // the most states a column can hold
  struct Column {
    LineChord chord;
    std::vector<ChordState> states;
    std::array<std::uint8_t, kMaxStates> back{};  // online forward: best predecessor per state
    CommitCause cause = CommitCause::Open;
  };

  void addColumn(LineChord chord);
  // Viterbi over [begin, end) from the committed state of begin - 1 (node costs alone at 0),
  // writing the best path ending in the best end state into path_.
  void solveRange(int begin, int end);
  // Online forward over [committed_, columns): extends it, rebuilding it first when invalidated
  // (forwardEnd_ == committed_ with columns open).
  void ensureForward();
  void invalidate();  // drops the latest plan and the online forward (after a change of states)
  // Commits [committed_, upTo] along the back pointers from state t of column upTo.
  void commitAlong(int upTo, std::size_t t, CommitCause cause);
  std::span<const ChordState> newlyCommitted(int from) const;

  HandModel hand_;
  SpeedCostConfig cfg_;
  int lag_;
  std::vector<Column> columns_;
  std::vector<ChordState> path_;  // per column: committed, planned or traced state
  int committed_ = 0;
  int planEnd_ = 0;      // path_[committed_, planEnd_) is the latest plan from the committed prefix
  int forwardEnd_ = 0;   // the online forward covers [committed_, forwardEnd_)
  std::array<double, kMaxStates> cost_{};  // online forward: path cost per state of column forwardEnd_ - 1
  double baseCost_ = 0.0;          // forward cost of the committed state the forward restarts from
  std::vector<std::array<std::uint8_t, kMaxStates>> windowBack_;  // scratch for solveRange
};

// --- free-play chords ---------------------------------------------------------------------------
// A played chord as buildLineChords would make it, from what is known when it is played: pitches
// (with caller's ids in noteIndex), onset, and the chord before (for the gap and a repeated key).
// No tonic and no phrase opening are marked, since both need notes not yet played.
LineChord playedLineChord(std::span<const int> pitches, std::span<const int> noteIds, double onsetSec,
                          Hand hand, const Keyboard& keyboard, const LineChord* previous);

}  // namespace kenban
