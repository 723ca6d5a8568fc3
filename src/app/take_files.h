// A take's files: the MIDI file from its journal and, beside it, its statistics as JSON. Shared by
// `kenban follow` and the window, so that a take is the same whichever one recorded it.
#pragma once
#include <cstddef>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "config/result.h"
#include "follow/follower.h"
#include "midi_io/take_journal.h"
#include "session/session.h"

namespace kenban::app {

struct TakeInfo {
  std::filesystem::path piece;  // empty in free play
  follow::HandsToPlay hands = follow::HandsToPlay::Both;
  double setTempoPercent = 100.0;
  double durationSec = 0.0;
  double wallSec = 0.0;
  std::size_t events = 0;
  std::string ended;             // why the take ended, in words
  nlohmann::json inputCounts;    // what the input dropped or lost, counted
};

struct TakeFiles {
  std::filesystem::path midi, stats;
  nlohmann::json statsJson;
};

// The median of a take's tempo curve in percent of the score's tempo (NaN when it has none).
double medianTempoPercent(const std::vector<follow::TempoPoint>& curve);
// A local date and time, ISO 8601 without the zone ("2026-12-15T06:30:00").
std::string localDate(std::time_t t);
// Finishes the journal (the MIDI file) and writes the statistics beside it. An error when the
// MIDI file could not be written: the journal then stays, to be recovered at the next start.
Result<TakeFiles> saveTake(midi::TakeJournal& journal, const session::Session& session, const TakeInfo& info);

}  // namespace kenban::app
