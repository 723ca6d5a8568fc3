// Statistics of one take: accuracy and timing per note, per hand, per bar and overall, and the tempo
// curve. Plain data; src/app/take_stats_json.h writes it as JSON.
// Sections: counts and histograms, per note / hand / bar, computing.
#pragma once
#include <span>
#include <vector>

#include "follow/expected_score.h"
#include "follow/follower.h"

namespace kenban::follow {

// --- counts and histograms ----------------------------------------------------------------------
struct AccuracyCounts {
  int correct = 0;     // right pitch and on time
  int early = 0;       // right pitch, early beyond the tolerance
  int late = 0;
  int wrongPitch = 0;
  int missed = 0;
  int extra = 0;       // played notes that match no expected note (not in `judged`)

  void add(MatchKind kind);
  void remove(MatchKind kind);  // undoes add(kind): a judgement that was revised
  int pitchCorrect() const { return correct + early + late; }
  int judged() const { return pitchCorrect() + wrongPitch + missed; }  // expected notes judged
  // Pitch-correct share of the judged notes (NaN when none); onTime: Correct only.
  double accuracy() const;
  double onTimeRate() const;
};

// Timing errors (played minus due) of pitch-correct, timed notes.
struct TimingHistogram {
  double binMs = 20.0;
  double minMs = -200.0;        // bins cover [minMs, maxMs); below and above are counted apart
  double maxMs = 200.0;
  std::vector<int> counts;      // (maxMs - minMs) / binMs bins
  int below = 0;
  int above = 0;
  int n = 0;
  double meanMs = 0.0;          // NaN when n == 0
  double medianMs = 0.0;
  double meanAbsMs = 0.0;

  void add(double errorMs);
  void finish(std::vector<double>& errorsMs);  // sets the mean, median and mean absolute error
};

// --- per note / hand / bar ----------------------------------------------------------------------
struct NoteStats {
  int expectedNote = -1;  // ExpectedScore::notes index
  int pitch = 0;
  Hand hand = Hand::Unknown;
  int bar = 0;
  double scoreSec = 0.0;
  AccuracyCounts counts;  // over the passes of the take (a loop plays a note more than once)
  double meanErrorMs = 0.0;  // NaN when never timed
  MatchKind last = MatchKind::Missed;  // the latest judgement
  bool judged = false;
};

struct GroupStats {
  AccuracyCounts counts;
  TimingHistogram timing;
};

struct BarStats {
  int bar = 0;
  double startSec = 0.0;    // score time
  GroupStats stats;
  double meanTempo = 0.0;   // mean of the tempo curve's points in the bar; NaN when none
};

struct TakeStatsOptions {
  double binMs = 20.0;
  double minMs = -200.0;
  double maxMs = 200.0;
};

struct TakeStats {
  GroupStats overall;
  GroupStats right;
  GroupStats left;
  std::vector<NoteStats> notes;  // the judged expected notes, in score order
  std::vector<BarStats> bars;    // the bars with a judged or extra note
  std::vector<TempoPoint> tempoCurve;
};

// --- computing ----------------------------------------------------------------------------------
TakeStats computeTakeStats(const ExpectedScore& score, std::span<const MatchResult> results,
                           std::span<const TempoPoint> tempoCurve, const TakeStatsOptions& options = {});
// The same, from a follower's take.
TakeStats computeTakeStats(const Follower& follower, const TakeStatsOptions& options = {});

}  // namespace kenban::follow
