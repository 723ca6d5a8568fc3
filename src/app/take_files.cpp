// A take's files (see take_files.h).
#include "app/take_files.h"

#include <algorithm>
#include <cmath>

#include "app/common.h"
#include "app/take_stats_json.h"

namespace kenban::app {

namespace {
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

std::string localDate(std::time_t t) {
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

double medianTempoPercent(const std::vector<follow::TempoPoint>& curve) {
  std::vector<double> v;
  for (const follow::TempoPoint& p : curve) {
    if (p.tempo > 0.0) v.push_back(100.0 / p.tempo);
  }
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Result<TakeFiles> saveTake(midi::TakeJournal& journal, const session::Session& session, const TakeInfo& info) {
  Result<std::filesystem::path> midiPath = journal.finish();
  if (!midiPath) return midiPath.error();
  TakeFiles out;
  out.midi = midiPath.value();
  const follow::TakeStats stats = session.stats();
  nlohmann::json j = takeStatsJson(stats);
  j["kenban_take"] = 1;
  j["date"] = localDate(std::time(nullptr) - static_cast<std::time_t>(info.wallSec));
  j["piece"] = info.piece.empty() ? nlohmann::json(nullptr) : nlohmann::json(info.piece.string());
  j["mode"] = follow::followModeName(session.settings().follow.mode);
  j["hands"] = follow::handsToPlayName(info.hands);
  j["set_tempo_percent"] = info.setTempoPercent;
  j["tempo_percent"] = number(medianTempoPercent(stats.tempoCurve));
  j["take"] = out.midi.filename().string();
  j["events"] = info.events;
  j["notes_played"] = session.playedNotes();
  j["duration_s"] = info.durationSec;
  j["reanchors"] = session.reanchorCount();
  j["ended"] = info.ended;
  j["input_counts"] = info.inputCounts;
  out.stats = out.midi;
  out.stats.replace_extension(".json");
  writeFileAtomic(out.stats, j.dump(1) + "\n");
  out.statsJson = std::move(j);
  return out;
}

}  // namespace kenban::app
