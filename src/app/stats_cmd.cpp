// `kenban stats` (see stats_cmd.h). Sections: reading the takes, options, listing.
#include "app/stats_cmd.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "app/common.h"
#include "midi_io/user_dirs.h"

namespace kenban::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- reading the takes --------------------------------------------------------------------------
struct TakeRow {
  fs::path file;
  std::string date;   // ISO local time
  std::string piece;  // absolute path, empty in free play
  std::string mode;
  int notes = 0;
  double accuracy = NAN;
  double meanAbsMs = NAN;
};

double numberOr(const json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// One statistics file; an error in words when it is not one that `kenban follow` wrote.
std::optional<TakeRow> readTake(const fs::path& file, std::string& error) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) {
    error = "cannot be read";
    return std::nullopt;
  }
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    error = std::string("not valid JSON (") + e.what() + ")";
    return std::nullopt;
  }
  if (!j.is_object() || !j.contains("kenban_take") || !j.contains("date") || !j["date"].is_string() ||
      !j.contains("overall") || !j["overall"].is_object() || !j.contains("mode") || !j["mode"].is_string()) {
    error = "not a take's statistics (no kenban_take, date, mode or overall)";
    return std::nullopt;
  }
  TakeRow r;
  r.file = file;
  r.date = j["date"].get<std::string>();
  r.piece = j.contains("piece") && j["piece"].is_string() ? j["piece"].get<std::string>() : "";
  r.mode = j["mode"].get<std::string>();
  r.notes = static_cast<int>(numberOr(j, "notes_played", 0.0));
  r.accuracy = numberOr(j["overall"], "accuracy", NAN);
  if (j["overall"].contains("timing") && j["overall"]["timing"].is_object()) {
    r.meanAbsMs = numberOr(j["overall"]["timing"], "mean_abs_ms", NAN);
  }
  return r;
}

std::string pct(double v) {
  char buf[32];
  if (!std::isfinite(v)) return "     -";
  std::snprintf(buf, sizeof buf, "%5.1f%%", 100.0 * v);
  return buf;
}

std::string shownDate(std::string d) {
  std::replace(d.begin(), d.end(), 'T', ' ');
  return d;
}

std::string canonical(const std::string& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).string() : c.string();
}

}  // namespace

// --- options ------------------------------------------------------------------------------------
CLI::App* addStatsCommand(CLI::App& app, StatsArgs& a) {
  CLI::App* sub = app.add_subcommand(
      "stats", "List the takes recorded (by the window or `kenban follow`) (date, piece, mode, notes, accuracy), or the "
               "progress on one piece over its takes");
  sub->add_option("--piece", a.piece, "Only the takes of this piece, with the accuracy per take in order");
  return sub;
}

// --- listing ------------------------------------------------------------------------------------
int runStats(const StatsArgs& a) {
  const fs::path takes = midi::userDirs().takes();
  std::ostream& os = std::cout;
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(takes, ec)) {
    for (auto it = fs::directory_iterator(takes, ec); !ec && it != fs::end(it); it.increment(ec)) {
      if (it->path().extension() == ".json" && it->is_regular_file()) files.push_back(it->path());
    }
  }
  std::sort(files.begin(), files.end());  // take-YYYYMMDD-HHMMSS: in time order
  std::vector<TakeRow> rows;
  for (const fs::path& f : files) {
    std::string error;
    if (std::optional<TakeRow> r = readTake(f, error)) {
      rows.push_back(std::move(*r));
    } else {
      std::cerr << "kenban stats: skipped " << f.string() << ": " << error << "\n";
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const TakeRow& x, const TakeRow& y) { return x.date < y.date; });
  if (!a.piece.empty()) {
    const std::string want = canonical(a.piece);
    std::vector<TakeRow> mine;
    for (const TakeRow& r : rows) {
      if (!r.piece.empty() && canonical(r.piece) == want) mine.push_back(r);
    }
    if (mine.empty()) {
      os << "kenban stats: no takes of " << want << " in " << takes.string() << "\n";
      return kExitOk;
    }
    os << "kenban stats: progress on " << want << " over " << mine.size() << " take" << (mine.size() > 1 ? "s" : "")
       << "\n";
    os << "  take  date                 mode         notes  accuracy  timing |error|\n";
    for (std::size_t i = 0; i < mine.size(); ++i) {
      char line[256];
      char timing[32] = "   -";
      if (std::isfinite(mine[i].meanAbsMs)) std::snprintf(timing, sizeof timing, "%4.0f ms", mine[i].meanAbsMs);
      std::snprintf(line, sizeof line, "  %4zu  %-19s  %-11s %6d    %s  %s\n", i + 1, shownDate(mine[i].date).c_str(),
                    mine[i].mode.c_str(), mine[i].notes, pct(mine[i].accuracy).c_str(), timing);
      os << line;
    }
    if (mine.size() > 1 && std::isfinite(mine.front().accuracy) && std::isfinite(mine.back().accuracy)) {
      char line[128];
      std::snprintf(line, sizeof line, "  accuracy %s -> %s over %zu takes (%+.1f points)\n",
                    pct(mine.front().accuracy).c_str(), pct(mine.back().accuracy).c_str(), mine.size(),
                    100.0 * (mine.back().accuracy - mine.front().accuracy));
      os << line;
    }
    return kExitOk;
  }
  if (rows.empty()) {
    os << "kenban stats: no takes yet in " << takes.string() << "\n";
    return kExitOk;
  }
  os << "kenban stats: " << rows.size() << " take" << (rows.size() > 1 ? "s" : "") << " in " << takes.string() << "\n";
  os << "  date                 mode         notes  accuracy  piece\n";
  for (const TakeRow& r : rows) {
    char line[512];
    std::snprintf(line, sizeof line, "  %-19s  %-11s %6d    %s  %s\n", shownDate(r.date).c_str(), r.mode.c_str(),
                  r.notes, pct(r.accuracy).c_str(), r.piece.empty() ? "(free play)" : r.piece.c_str());
    os << line;
  }
  return kExitOk;
}

}  // namespace kenban::app
