// `kenban stats`: the takes recorded by `kenban follow` (their statistics files in the data
// folder's takes/), and the progress on one piece over its takes.
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace kenban::app {

struct StatsArgs {
  std::string piece;  // only the takes of this piece, with the progress over them
};

// Registers the `stats` subcommand on `app`, filling `a`; returns it.
CLI::App* addStatsCommand(CLI::App& app, StatsArgs& a);
// Lists the takes; a statistics file that cannot be read is named in a warning and skipped.
// Returns 0.
int runStats(const StatsArgs& a);

}  // namespace kenban::app
