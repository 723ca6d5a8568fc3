// A take's statistics as JSON, for the session's take history and `kenban` reports.
#pragma once

#include <nlohmann/json.hpp>

#include "follow/take_stats.h"

namespace kenban::app {

// {"overall", "right", "left": {counts, accuracy, timing}, "bars": [...], "notes": [...],
//  "tempo_curve": [[time_s, score_s, tempo], ...]}. NaN figures are written as null.
nlohmann::json takeStatsJson(const follow::TakeStats& stats);

}  // namespace kenban::app
