// Fingering plus motion at 120 fps for a ten-minute two-hand piece, on one core: the corpus's
// piano-midi.de pieces played one after another until ten minutes are filled (both hands, hands
// from their tracks). Reports the whole time per piece and notes per second.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>

#include "fingering/planner.h"
#include "midi_io/smf.h"
#include "motion/motion.h"
#include "music/hand_split.h"
#include "test_support.h"

namespace kenban {
namespace {

std::shared_ptr<Piece> tenMinutes() {
  auto dir = test::corpusDir();
  if (!dir) return nullptr;
  auto out = std::make_shared<Piece>();
  double t0 = 0.0;
  const char* names[] = {"bach_846", "bach_847", "bach_850", "claire_de_lune", "menuet", "prelude",
                         "childrens_corner_1"};
  while (t0 < 600.0) {
    for (const char* name : names) {
      Result<midi::SmfFile> f =
          midi::readSmfFile(*dir / "scores" / "piano-midi.de" / (std::string(name) + ".mid"));
      if (!f) return nullptr;
      Piece p = midi::smfToPiece(f.value());
      assignHands(p);
      double end = 0.0;
      for (Note n : p.notes) {
        n.onsetSec += t0;
        n.offsetSec += t0;
        end = std::max(end, n.offsetSec);
        if (n.onsetSec < 600.0) out->notes.push_back(n);
      }
      t0 = end + 1.0;
      if (t0 >= 600.0) break;
    }
  }
  return out;
}

void BM_FingeringAndMotion_TenMinutes(benchmark::State& state) {
  static const std::shared_ptr<Piece> piece = tenMinutes();
  if (!piece) {
    state.SkipWithError(test::corpusMissingMessage().c_str());
    return;
  }
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanOptions opt;
  MotionConfig mc;
  mc.fps = 120.0;
  for (auto _ : state) {
    PlanResult r = planFingering(*piece, kb, hand, opt);
    Motion m = planMotion(*piece, r.finger, kb, hand, mc);
    benchmark::DoNotOptimize(m.right.frames.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(piece->notes.size()));
  state.counters["notes"] = static_cast<double>(piece->notes.size());
}
BENCHMARK(BM_FingeringAndMotion_TenMinutes)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The wrist trajectories alone: depth and lateral constraints, strike points and splines for
// both hands of 10,000 notes over ten minutes (scales and broken chords, legato with small
// overlaps), and 150,000 spline values (ten minutes at 120 fps, both hands' worth for one).
void BM_TrajectorySplines_TenMinutes(benchmark::State& state) {
  Piece p;
  std::vector<int> fingers;
  std::mt19937 rng(17);
  const int pattern[8] = {1, 2, 3, 1, 2, 3, 4, 5};
  const int steps[8] = {0, 2, 4, 5, 7, 9, 11, 12};
  for (Hand side : {Hand::Right, Hand::Left}) {
    for (int i = 0; i < 5000; ++i) {
      Note n;
      n.hand = side;
      n.onsetSec = i * 0.12;
      n.offsetSec = n.onsetSec + 0.13;
      const int base = (side == Hand::Right ? 60 : 36) + 12 * static_cast<int>(rng() % 2);
      n.pitch = base + steps[i % 8];
      p.notes.push_back(n);
      fingers.push_back(side == Hand::Right ? pattern[i % 8] : pattern[7 - i % 8]);
    }
  }
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const std::array<double, kFingers> padForwardMm = {95.0, 165.0, 175.0, 165.0, 140.0};
  for (auto _ : state) {
    double sum = 0.0;
    for (Hand side : {Hand::Right, Hand::Left}) {
      const ContainedSpline y(depthConstraints(p, fingers, side, kb, DepthModel{}, padForwardMm));
      const auto sp = strikePoints(p, fingers, side, kb, y, padForwardMm);
      std::vector<double> strikeX(p.notes.size());
      for (std::size_t i = 0; i < sp.size(); ++i) strikeX[i] = sp[i].xMm;
      const ContainedSpline h(lateralConstraints(p, fingers, side, kb, hand, strikeX));
      if (side == Hand::Right) {
        for (int i = 0; i < 150000; ++i) sum += h.value(i * (600.0 / 150000));
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 10000);
}
BENCHMARK(BM_TrajectorySplines_TenMinutes)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kenban
