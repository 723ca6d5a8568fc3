#include "app/take_stats_json.h"

#include <cmath>

namespace kenban::app {
namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json countsJson(const follow::AccuracyCounts& c) {
  return json{{"judged", c.judged()},     {"correct", c.correct},        {"early", c.early},
              {"late", c.late},           {"wrong_pitch", c.wrongPitch}, {"missed", c.missed},
              {"extra", c.extra},         {"accuracy", number(c.accuracy())},
              {"on_time_rate", number(c.onTimeRate())}};
}

json timingJson(const follow::TimingHistogram& h) {
  return json{{"n", h.n},
              {"mean_ms", number(h.meanMs)},
              {"median_ms", number(h.medianMs)},
              {"mean_abs_ms", number(h.meanAbsMs)},
              {"histogram", json{{"bin_ms", h.binMs}, {"min_ms", h.minMs}, {"max_ms", h.maxMs},
                                 {"counts", h.counts}, {"below", h.below}, {"above", h.above}}}};
}

json groupJson(const follow::GroupStats& g) {
  json j = countsJson(g.counts);
  j["timing"] = timingJson(g.timing);
  return j;
}

}  // namespace

json takeStatsJson(const follow::TakeStats& stats) {
  json bars = json::array();
  for (const follow::BarStats& b : stats.bars) {
    json j = groupJson(b.stats);
    j["bar"] = b.bar;
    j["start_s"] = b.startSec;
    j["mean_tempo"] = number(b.meanTempo);
    bars.push_back(std::move(j));
  }
  json notes = json::array();
  for (const follow::NoteStats& n : stats.notes) {
    notes.push_back(json{{"note", n.expectedNote},
                         {"pitch", n.pitch},
                         {"hand", handName(n.hand)},
                         {"bar", n.bar},
                         {"score_s", n.scoreSec},
                         {"last", follow::matchKindName(n.last)},
                         {"mean_error_ms", number(n.meanErrorMs)},
                         {"counts", countsJson(n.counts)}});
  }
  json tempo = json::array();
  for (const follow::TempoPoint& p : stats.tempoCurve) tempo.push_back(json::array({p.timeSec, p.scoreSec, p.tempo}));
  return json{{"overall", groupJson(stats.overall)},
              {"right", groupJson(stats.right)},
              {"left", groupJson(stats.left)},
              {"bars", std::move(bars)},
              {"notes", std::move(notes)},
              {"tempo_curve", std::move(tempo)}};
}

}  // namespace kenban::app
