// Incremental fingering cost per played note (Google Benchmark): free play's push() (one Viterbi
// step and the convergence check, lag 16) and score mode's W = 32 window re-plan per note (plan,
// then commit the note played), on a random melodic walk and on corpus pieces.
// Items are notes (columns): the time per item is the live cost of one note. Compare with
// BM_Baseline_SortOnsets from the same run (bench_planner.cpp) on a noisy machine.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <random>

#include "fingering/incremental.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "test_support.h"

namespace kenban {
namespace {

constexpr int kWalkNotes = 20000;
constexpr int kWindow = 32;
constexpr int kLag = 16;

// A right-hand random walk of single notes, 0.1 s apart, as played chords.
std::vector<LineChord> walkChords() {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> step(-4, 4);
  std::vector<LineChord> out;
  int pitch = 60;
  for (int i = 0; i < kWalkNotes; ++i) {
    pitch = std::clamp(pitch + step(rng), 40, 90);
    out.push_back(playedLineChord({&pitch, 1}, {&i, 1}, 0.1 * i, Hand::Right, Keyboard(),
                                  out.empty() ? nullptr : &out.back()));
  }
  return out;
}

void runPush(benchmark::State& state, const std::vector<std::vector<LineChord>>& hands) {
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  std::int64_t columns = 0;
  for (const auto& h : hands) columns += static_cast<std::int64_t>(h.size());
  for (auto _ : state) {
    for (const auto& chords : hands) {
      IncrementalPlanner inc(hand, cfg, kLag);
      for (const LineChord& c : chords) benchmark::DoNotOptimize(inc.push(c).data());
      benchmark::DoNotOptimize(inc.finish().data());
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * columns);
  state.counters["columns"] = static_cast<double>(columns);
}

void runWindow(benchmark::State& state, const std::vector<std::vector<LineChord>>& hands) {
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  std::int64_t columns = 0;
  for (const auto& h : hands) columns += static_cast<std::int64_t>(h.size());
  for (auto _ : state) {
    for (const auto& chords : hands) {
      IncrementalPlanner inc(chords, hand, cfg);
      for (int pos = 0; pos < inc.columns(); ++pos) {
        benchmark::DoNotOptimize(inc.plan(pos, kWindow).data());
        inc.commit(pos + 1);
      }
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * columns);
  state.counters["columns"] = static_cast<double>(columns);
}

void BM_Incremental_Push_RandomWalk(benchmark::State& s) {
  static const std::vector<std::vector<LineChord>> hands{walkChords()};
  runPush(s, hands);
}
void BM_Incremental_Window32_RandomWalk(benchmark::State& s) {
  static const std::vector<std::vector<LineChord>> hands{walkChords()};
  runWindow(s, hands);
}
BENCHMARK(BM_Incremental_Push_RandomWalk)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Incremental_Window32_RandomWalk)->Unit(benchmark::kMillisecond);

// Corpus pieces (chords as they come, both hands), registered at start-up when the corpus is there.
int registerIncrementalCorpus() {
  auto dir = test::corpusDir();
  if (!dir) return 0;
  for (const char* name : {"bach_846", "claire_de_lune", "menuet"}) {
    const auto path = *dir / "scores" / "piano-midi.de" / (std::string(name) + ".mid");
    Result<midi::SmfFile> f = midi::readSmfFile(path);
    if (!f) continue;
    Piece piece = midi::smfToPiece(f.value());
    assignHands(piece);
    auto hands = std::make_shared<std::vector<std::vector<LineChord>>>();
    for (Hand h : {Hand::Right, Hand::Left}) {
      hands->push_back(playableLineChords(piece, h, Keyboard(), defaultHandModel(), PlanOptions{}));
    }
    benchmark::RegisterBenchmark((std::string("BM_Incremental_Push_") + name).c_str(),
                                 [hands](benchmark::State& s) { runPush(s, *hands); })
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("BM_Incremental_Window32_") + name).c_str(),
                                 [hands](benchmark::State& s) { runWindow(s, *hands); })
        ->Unit(benchmark::kMillisecond);
  }
  return 1;
}
const int kIncrementalRegistered = registerIncrementalCorpus();

}  // namespace
}  // namespace kenban
