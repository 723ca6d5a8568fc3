// The online alignment of played notes with the expected chords: a chord-state hidden Markov
// model, decoded by Viterbi one played note at a time over a bounded window of chords.
// Sections: options, timelines and steps, the follower.
//
// The model (after Nakamura et al.'s performance HMM, reduced to what runs online):
//  - A state is a chord of the expected score, plus "before the first chord". Each hypothesis
//    (the best path into a state) carries what a path knows: which notes of its chord and of the
//    chord before it were played, when its chord began, and its own tempo.
//  - A played note moves a path by one of: stay in the chord (its next note, or an extra note),
//    advance to the next chord, skip up to maxSkipChords chords (skipLogP each), or jump anywhere
//    in the window (jumpLogP: a jump back of several bars, a restart, a jump ahead). Leaving a
//    chord with notes unplayed costs unplayedLogP per note.
//  - The note's pitch is then scored against the state: an unplayed note of the chord (0), an
//    unplayed note of the chord before (a late note of it, leftoverLogP) or of a chord a little
//    earlier in the score (nearChordsSec: the notes of a rolled chord or of two hands slightly
//    apart come in any order), a note already played or nothing left to play (extra), another
//    pitch (wrong, cheaper within 2 semitones).
//  - Timing: the log ratio of the played to the expected inter-onset interval (expected from the
//    path's tempo), or, against a fixed timeline, the onset's distance from its due time; notes
//    of one chord should come close together. Each term is capped, so a pause is no catastrophe.
//  - Tempo (performance seconds per score second) is smoothed per path over about
//    tempoMemoryScoreSec of score.
// Work per note is O(window x (maxSkipChords + 3) x (chord size + kMaxOlder)), independent of the
// piece length.
// In a loop the chords of the loop form a cycle: its last chord advances to its first.
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "follow/expected_score.h"

namespace kenban::follow {

// --- options ------------------------------------------------------------------------------------
struct FollowerOptions {
  int windowBackChords = 256;   // jump targets behind the position (a jump back of several bars)
  int windowAheadChords = 32;   // ... and ahead of it
  int restartChords = 4;        // the first chords of the piece (or loop) stay jump targets
  int maxSkipChords = 3;        // chords one ordinary transition may skip
  // Log-probabilities of the transitions and of the pitch given the state.
  double skipLogP = -3.0;       // per skipped chord
  double jumpLogP = -12.0;      // a jump anywhere in the window ...
  double jumpPerChordLogP = -0.01;  // ... and per chord of its length: of two like passages, the
                                    // nearer wins (the restart chords are exempt)
  double unplayedLogP = -0.7;   // per note left unplayed when a path leaves its chord
  double leftoverLogP = -1.0;   // a note of the chord before, played after this one began
  // Chords closer than this in the score (a rolled chord written out, the hands a little apart)
  // are often played together in any order: skipping one costs skipNearLogP, and its unplayed notes
  // stay playable, at leftoverNearLogP, while the path is within this distance of them.
  double nearChordsSec = 0.15;
  double skipNearLogP = -0.5;
  double leftoverNearLogP = -0.3;
  double wrongNearLogP = -3.5;  // a wrong pitch within 2 semitones of an unplayed one
  double wrongLogP = -5.5;      // another wrong pitch
  double extraLogP = -4.0;      // an inserted note: a repeat, or the chord had nothing left
  double pruneLogP = -30.0;     // hypotheses this far below the best are dropped
  // Timing costs (negative log-probabilities), each capped at timingCapCost.
  double timingWeight = 1.0;          // 0 in wait mode: the player may take any time
  double ioiSigma = 0.5;              // spread of log(played IOI / expected IOI)
  double ioiSoftSec = 0.1;            // added to both IOIs, so that short ones do not dominate
  double absoluteSigmaSec = 0.2;      // spread of an onset around a fixed timeline's due time
  double chordSpreadSec = 0.08;       // notes of one chord this close to its first cost nothing
  double chordSpreadScaleSec = 0.15;  // ... and beyond it cost ((dt - spread) / scale)^2
  double timingCapCost = 4.0;
  // Tempo: performance seconds per score second.
  bool adaptTempo = true;
  double tempoMemoryScoreSec = 2.0;   // a step of dS score seconds moves the tempo by dS / this
  double minTempo = 0.2;
  double maxTempo = 5.0;
};

// --- timelines and steps ------------------------------------------------------------------------
// A timeline the player is measured against (play-along): score time originScoreSec is due at
// originPerfSec, and the timeline runs at `tempo` performance seconds per score second (wrapping
// inside a loop).
struct FixedTimeline {
  double originPerfSec = 0.0;
  double originScoreSec = 0.0;
  double tempo = 1.0;
};

// How a played note was read.
enum class NoteMatch : std::uint8_t {
  Match,     // an unplayed note of the follower's chord
  Leftover,  // an unplayed note of the chord before it (played late, or out of order)
  Wrong,     // a wrong pitch in place of an unplayed note
  Extra,     // an inserted note
};

// How the best path reached its chord with the latest note.
enum class Move : std::uint8_t { None, Stay, Advance, Skip, Jump, Wrap };

struct FollowStep {
  NoteMatch match = NoteMatch::Extra;
  int expectedNote = -1;       // ExpectedScore::notes index: matched (Match, Leftover), meant (Wrong)
  int noteChord = -1;          // the chord of expectedNote (-1 for Extra)
  int chord = -1;              // the follower's chord after this note (-1: before the first)
  int previousChord = -1;      // ... and before it
  Move move = Move::None;
  double dueSec = 0.0;         // when noteChord was due (performance time); NaN when unknown
  double chordStartSec = 0.0;  // when the first note of noteChord was played
  double tempo = 1.0;
};

// --- the follower -------------------------------------------------------------------------------
class ScoreFollower {
 public:
  // Keeps a reference to `score`, which must outlive the follower.
  explicit ScoreFollower(const ExpectedScore& score, FollowerOptions options = {});

  // Forgets everything: the position is before `startChord`, at `tempo`; startDueSec (performance
  // time) is when startChord is due, if known (a lead-in). Keeps the loop and the timeline.
  void reset(int startChord, double tempo, std::optional<double> startDueSec = std::nullopt);
  // The chords with onsets in [aSec, bSec) become a cycle and the only states; resets to before
  // the loop's first chord unless the follower is inside the loop already. False if no chord lies
  // there (the loop is then cleared).
  bool setLoop(double aSec, double bSec);
  void clearLoop();
  bool looping() const { return loopFirst_ >= 0; }
  int loopFirstChord() const { return loopFirst_; }
  int loopLastChord() const { return loopLast_; }
  void setFixedTimeline(std::optional<FixedTimeline> timeline) { fixed_ = timeline; }
  void setTimingWeight(double weight) { options_.timingWeight = weight; }
  void setAdaptTempo(bool adapt) { options_.adaptTempo = adapt; }

  // Reads one played note (note-on at performance time timeSec) and moves the position.
  FollowStep noteOn(double timeSec, int pitch);

  int chord() const { return bestChord_; }               // -1 before the first note
  int startChord() const { return startChord_; }
  double chordStartSec() const;                          // when the current chord's first note came
  // The score time and performance time the player's current group of notes began at: the
  // current chord, or the earliest of the near chords played together with it.
  double anchorScoreSec() const;
  double anchorSec() const;
  double tempo() const;                                  // the best path's tempo
  bool notePlayedInPath(int expectedNote) const;         // by the best path (its chord and the one before)
  // The chord after / before `chord` in playing order (a loop wraps); -1 at the ends.
  int nextChord(int chord) const;
  int prevChord(int chord) const;
  // The latest chord before `chord` whose unplayed notes no path at `chord` can still take: two
  // chords back, or further while the chords between lie within nearChordsSec (-1: none).
  int settledBefore(int chord) const;
  // Score seconds from chord i to a later chord j in playing order (across the loop's wrap).
  double scoreDelta(int i, int j) const;
  double loopASec() const { return loopASec_; }
  double loopBSec() const { return loopBSec_; }
  int windowSize() const { return static_cast<int>(window_.size()); }

 private:
  static constexpr double kNone = -std::numeric_limits<double>::infinity();
  static constexpr int kMaxOlder = 8;  // bounds the work per note in dense rolled chords
  struct Hyp {
    double logp = kNone;
    double chordStartSec = 0.0;  // the first note of this chord
    double dueSec = 0.0;         // when this chord was due
    double prevDueSec = 0.0;
    double prevStartSec = 0.0;
    double tempo = 1.0;
    // Where the player's group of notes began: a chord reached with near chords played together
    // (a rolled chord) is heard from the earliest of them.
    double anchorScoreSec = 0.0;
    double anchorSec = 0.0;
    std::uint64_t mask = 0;      // notes of this chord played (bit k: the chord's k-th note)
    int prevChord = -1;          // the chord before, whose unplayed notes may still come
    std::uint64_t prevMask = 0;
    // Unplayed notes (ExpectedScore::notes) of chords before prevChord, within nearChordsSec.
    std::array<int, kMaxOlder> older{};
    int olderCount = 0;
    FollowStep step;
  };
  struct Emission {
    double logp = 0.0;
    NoteMatch match = NoteMatch::Extra;
    int chord = -1;
    int k = -1;      // note within `chord`
    int older = -1;  // Hyp::older index of a late note of an earlier chord
  };

  Emission emit(const Hyp& h, int chord, int pitch) const;
  // The older notes of a path that advances from `from` (its chord `p`) to chord j, whose chord
  // before is newPrev: what stays playable within nearChordsSec of j.
  void carryOlder(Hyp& to, const Hyp& from, int p, int j, int newPrev) const;
  void applyEmission(Hyp& h, int chord, const Emission& e, double timeSec) const;
  double ioiCost(double playedSec, double expectedSec) const;
  double absoluteCost(double deviationSec) const;
  double fixedDueSec(int chord, double timeSec) const;
  int unplayed(int chord, std::uint64_t mask) const;
  void candidate(Hyp& best, const Hyp& c) const;
  void rebuildWindow();

  const ExpectedScore& score_;
  FollowerOptions options_;
  std::vector<Hyp> hyps_;            // one per chord; kNone outside the window
  std::vector<std::uint32_t> stamp_; // the window generation a chord was last in
  std::uint32_t generation_ = 0;
  std::vector<int> window_;          // chords whose hypotheses are live, ascending
  std::vector<Hyp> scratch_;
  Hyp start_;                        // before startChord_
  int startChord_ = 0;
  std::optional<double> startDueSec_;
  int bestChord_ = -1;
  int loopFirst_ = -1;
  int loopLast_ = -1;
  double loopASec_ = 0.0;
  double loopBSec_ = 0.0;
  std::optional<FixedTimeline> fixed_;
};

}  // namespace kenban::follow
