#include "follow/take_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace kenban::follow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TimingHistogram emptyHistogram(const TakeStatsOptions& o) {
  TimingHistogram h;
  h.binMs = o.binMs > 0.0 ? o.binMs : 20.0;
  h.minMs = o.minMs;
  h.maxMs = std::max(o.maxMs, o.minMs + h.binMs);
  h.counts.assign(static_cast<std::size_t>(std::ceil((h.maxMs - h.minMs) / h.binMs)), 0);
  return h;
}

struct GroupAccumulator {
  GroupStats stats;
  std::vector<double> errors;
  void add(const MatchResult& r) {
    stats.counts.add(r.kind);
    if (pitchCorrect(r.kind) && r.timed) {
      stats.timing.add(r.errorMs);
      errors.push_back(r.errorMs);
    }
  }
  GroupStats done() {
    stats.timing.finish(errors);
    return stats;
  }
};

}  // namespace

// --- counts and histograms ----------------------------------------------------------------------
void AccuracyCounts::add(MatchKind kind) {
  switch (kind) {
    case MatchKind::Correct: ++correct; break;
    case MatchKind::Early: ++early; break;
    case MatchKind::Late: ++late; break;
    case MatchKind::WrongPitch: ++wrongPitch; break;
    case MatchKind::Missed: ++missed; break;
    case MatchKind::Extra: ++extra; break;
  }
}

void AccuracyCounts::remove(MatchKind kind) {
  switch (kind) {
    case MatchKind::Correct: --correct; break;
    case MatchKind::Early: --early; break;
    case MatchKind::Late: --late; break;
    case MatchKind::WrongPitch: --wrongPitch; break;
    case MatchKind::Missed: --missed; break;
    case MatchKind::Extra: --extra; break;
  }
}

double AccuracyCounts::accuracy() const {
  return judged() > 0 ? static_cast<double>(pitchCorrect()) / judged() : kNaN;
}

double AccuracyCounts::onTimeRate() const {
  return judged() > 0 ? static_cast<double>(correct) / judged() : kNaN;
}

void TimingHistogram::add(double errorMs) {
  ++n;
  if (errorMs < minMs) {
    ++below;
  } else if (errorMs >= maxMs) {
    ++above;
  } else {
    const auto bin = static_cast<std::size_t>((errorMs - minMs) / binMs);
    if (bin < counts.size()) ++counts[bin];
    else ++above;
  }
}

void TimingHistogram::finish(std::vector<double>& errorsMs) {
  if (errorsMs.empty()) {
    meanMs = medianMs = meanAbsMs = kNaN;
    return;
  }
  double sum = 0.0;
  double sumAbs = 0.0;
  for (double e : errorsMs) {
    sum += e;
    sumAbs += std::abs(e);
  }
  meanMs = sum / errorsMs.size();
  meanAbsMs = sumAbs / errorsMs.size();
  const std::size_t mid = errorsMs.size() / 2;
  std::nth_element(errorsMs.begin(), errorsMs.begin() + mid, errorsMs.end());
  medianMs = errorsMs[mid];
}

// --- computing ----------------------------------------------------------------------------------
TakeStats computeTakeStats(const ExpectedScore& score, std::span<const MatchResult> results,
                           std::span<const TempoPoint> tempoCurve, const TakeStatsOptions& options) {
  TakeStats out;
  const TimingHistogram empty = emptyHistogram(options);
  GroupAccumulator overall, right, left;
  overall.stats.timing = right.stats.timing = left.stats.timing = empty;
  std::map<int, GroupAccumulator> bars;
  std::map<int, NoteStats> notes;
  std::map<int, std::pair<double, int>> noteErrors;  // sum, count

  for (const MatchResult& r : results) {
    overall.add(r);
    if (r.hand == Hand::Right) right.add(r);
    if (r.hand == Hand::Left) left.add(r);
    auto [it, fresh] = bars.try_emplace(r.bar);
    if (fresh) it->second.stats.timing = empty;
    it->second.add(r);
    if (r.expectedNote < 0 || r.expectedNote >= static_cast<int>(score.notes.size())) continue;
    NoteStats& ns = notes[r.expectedNote];
    const ExpectedNote& en = score.notes[r.expectedNote];
    ns.expectedNote = r.expectedNote;
    ns.pitch = en.pitch;
    ns.hand = en.hand;
    ns.bar = en.bar;
    ns.scoreSec = en.onsetSec;
    ns.counts.add(r.kind);
    ns.last = r.kind;
    ns.judged = true;
    if (pitchCorrect(r.kind) && r.timed) {
      auto& [sum, count] = noteErrors[r.expectedNote];
      sum += r.errorMs;
      ++count;
    }
  }
  out.overall = overall.done();
  out.right = right.done();
  out.left = left.done();
  for (auto& [i, ns] : notes) {
    auto e = noteErrors.find(i);
    ns.meanErrorMs = e == noteErrors.end() ? kNaN : e->second.first / e->second.second;
    out.notes.push_back(ns);
  }
  std::map<int, std::pair<double, int>> tempoByBar;  // sum, count
  for (const TempoPoint& p : tempoCurve) {
    auto& [sum, count] = tempoByBar[score.barAt(p.scoreSec)];
    sum += p.tempo;
    ++count;
  }
  for (auto& [bar, acc] : bars) {
    BarStats b;
    b.bar = bar;
    b.startSec = bar >= 0 && bar < static_cast<int>(score.barStartsSec.size()) ? score.barStartsSec[bar] : 0.0;
    b.stats = acc.done();
    const auto t = tempoByBar.find(bar);
    b.meanTempo = t == tempoByBar.end() ? kNaN : t->second.first / t->second.second;
    out.bars.push_back(std::move(b));
  }
  out.tempoCurve.assign(tempoCurve.begin(), tempoCurve.end());
  return out;
}

TakeStats computeTakeStats(const Follower& follower, const TakeStatsOptions& options) {
  return computeTakeStats(follower.score(), follower.results(), follower.tempoCurve(), options);
}

}  // namespace kenban::follow
