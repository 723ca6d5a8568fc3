// Hand trajectories through feasible ranges: the contained spline against independent references
// (brute-force gates, the exact least total variation, a grid shortest path), lateral and
// front-back constraints on planned fingerings, strike points on the corpus, and timing.
// Sections: helpers; the contained spline; lateral constraints; front-back constraints and
// strike points; the corpus; timing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "fingering/planner.h"
#include "midi_io/smf.h"
#include "motion/trajectory.h"
#include "music/hand_split.h"
#include "test_support.h"

namespace kenban {
namespace {

// --- helpers -----------------------------------------------------------------------------------
constexpr double kTol = 1e-9;
const std::array<double, kFingers> kPadForwardMm = {95.0, 165.0, 175.0, 165.0, 140.0};

IntervalConstraint held(double t0, double t1, double lo, double hi) { return {t0, t1, lo, hi, -1}; }
IntervalConstraint at(double t, double lo, double hi) { return {t, t, lo, hi, -1}; }

// The intersection of the constraints applying at each start or end time, found by brute force.
struct RefGate {
  double t, lo, hi;
};
std::vector<RefGate> referenceGates(const std::vector<IntervalConstraint>& cs) {
  std::set<double> times;
  for (const auto& c : cs) times.insert({c.t0, c.t1});
  std::vector<RefGate> out;
  for (double t : times) {
    RefGate g{t, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    for (const auto& c : cs) {
      if (c.t0 <= t && t <= c.t1) g.lo = std::max(g.lo, c.lo), g.hi = std::min(g.hi, c.hi);
    }
    out.push_back(g);
  }
  return out;
}

// The least total variation of any path through the gates in order: stay put while the next gate
// allows it, else move just onto its nearer end (exact for intervals visited in order).
double leastVariation(const std::vector<RefGate>& gates) {
  double lo = gates.front().lo, hi = gates.front().hi, tv = 0.0;
  for (const RefGate& g : gates) {
    if (g.hi < lo) {
      tv += lo - g.hi;
      lo = hi = g.hi;
    } else if (g.lo > hi) {
      tv += g.lo - hi;
      lo = hi = g.lo;
    } else {
      lo = std::max(lo, g.lo);
      hi = std::min(hi, g.hi);
    }
  }
  return tv;
}

// The shortest path through the gates over a grid of k values per gate (both ends included):
// never shorter than the true shortest path, and close to it for a fine grid.
// Lengths weigh time as kTimeScaleMm mm per second (the string itself does not depend on it).
constexpr double kTimeScaleMm = 100.0;

double gridShortestPath(const std::vector<RefGate>& gates, int k) {
  auto grid = [&](const RefGate& g) {
    std::vector<double> v(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) v[i] = g.lo + (g.hi - g.lo) * i / (k - 1);
    return v;
  };
  std::vector<double> xs = grid(gates.front()), cost(xs.size(), 0.0);
  for (std::size_t g = 1; g < gates.size(); ++g) {
    const std::vector<double> ys = grid(gates[g]);
    const double dt = kTimeScaleMm * (gates[g].t - gates[g - 1].t);
    std::vector<double> next(ys.size(), std::numeric_limits<double>::infinity());
    for (std::size_t j = 0; j < ys.size(); ++j) {
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const double dx = ys[j] - xs[i];
        next[j] = std::min(next[j], cost[i] + std::sqrt(dt * dt + dx * dx));
      }
    }
    xs = ys;
    cost = next;
  }
  return *std::min_element(cost.begin(), cost.end());
}

double polylineLength(const std::vector<double>& t, const std::vector<double>& x) {
  double len = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    len += std::hypot(kTimeScaleMm * (t[i] - t[i - 1]), x[i] - x[i - 1]);
  }
  return len;
}

// Random feasible constraints around a random piecewise-linear path (whose extremes over any span
// are exact), some tight (margin 0), some instants, some held.
struct Walk {
  std::vector<double> t, x;
  double at(double s) const {
    if (s <= t.front()) return x.front();
    if (s >= t.back()) return x.back();
    const std::size_t i =
        static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin()) - 1;
    return x[i] + (x[i + 1] - x[i]) * (s - t[i]) / (t[i + 1] - t[i]);
  }
  std::pair<double, double> range(double a, double b) const {
    double lo = std::min(at(a), at(b)), hi = std::max(at(a), at(b));
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] > a && t[i] < b) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
    }
    return {lo, hi};
  }
};

// Settling as the motion uses it (MotionConfig::settleSec, settleMmPerSec).
constexpr SettleOptions kSettled{0.10, 1500.0};

std::vector<IntervalConstraint> randomFeasible(std::mt19937& rng, int n, double spanSec) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Walk w;
  for (double t = 0.0; t <= spanSec + 1.0; t += 0.05 + 0.3 * u01(rng)) {
    w.t.push_back(t);
    w.x.push_back(w.x.empty() ? 0.0 : w.x.back() + (u01(rng) - 0.5) * 40.0);
  }
  std::vector<IntervalConstraint> cs;
  for (int i = 0; i < n; ++i) {
    const double t0 = u01(rng) * spanSec;
    const double t1 = u01(rng) < 0.4 ? t0 : t0 + u01(rng) * 1.0;
    auto [lo, hi] = w.range(t0, t1);
    const double below = u01(rng) < 0.3 ? 0.0 : u01(rng) * 15.0;
    const double above = u01(rng) < 0.3 ? 0.0 : u01(rng) * 15.0;
    cs.push_back({t0, t1, lo - below, hi + above, i});
  }
  return cs;
}

// A monophonic line of one hand, one note every `dtSec`, each held `holdSec`.
Piece line(const std::vector<int>& pitches, Hand hand, double dtSec = 0.25, double holdSec = 0.2) {
  Piece p;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    Note n;
    n.onsetSec = static_cast<double>(i) * dtSec;
    n.offsetSec = n.onsetSec + holdSec;
    n.pitch = pitches[i];
    n.hand = hand;
    p.notes.push_back(n);
  }
  return p;
}

std::vector<int> cMajor(int from, int octaves, bool down = false) {
  const int steps[7] = {0, 2, 4, 5, 7, 9, 11};
  std::vector<int> out;
  for (int o = 0; o < octaves; ++o) {
    for (int s : steps) out.push_back(from + 12 * o + s);
  }
  out.push_back(from + 12 * octaves);
  if (down) std::reverse(out.begin(), out.end());
  return out;
}

// --- the contained spline ----------------------------------------------------------------------
TEST(ContainedSpline, NoConstraintsIsZeroAndOneIsItsMiddle) {
  const ContainedSpline none;
  EXPECT_EQ(none.value(3.0), 0.0);
  EXPECT_EQ(none.slope(3.0), 0.0);
  const std::vector<IntervalConstraint> one = {held(1.0, 2.0, 10.0, 30.0)};
  const ContainedSpline s(one);
  for (double t : {0.0, 1.0, 1.5, 2.0, 9.0}) EXPECT_DOUBLE_EQ(s.value(t), 20.0);
  EXPECT_EQ(s.knotTimes(), (std::vector<double>{1.0, 2.0}));
}

TEST(ContainedSpline, TheStringIsTautBetweenGivenInstants) {
  // Two instants far apart in x: the string runs from the nearer end of one toward the other,
  // bending under the far corner of a held band in between (the near corner it clears).
  const std::vector<IntervalConstraint> cs = {at(0.0, 0.0, 10.0), at(2.0, 50.0, 60.0),
                                              held(0.9, 1.1, -5.0, 15.0)};
  const ContainedSpline s(cs);
  EXPECT_EQ(s.knotTimes(), (std::vector<double>{0.0, 0.9, 1.1, 2.0}));
  EXPECT_NEAR(s.knotValues()[0], 10.0, kTol);
  EXPECT_NEAR(s.knotValues()[1], 10.0 + 5.0 * 0.9 / 1.1, kTol);
  EXPECT_NEAR(s.knotValues()[2], 15.0, kTol);
  EXPECT_NEAR(s.knotValues()[3], 50.0, kTol);
  EXPECT_DOUBLE_EQ(s.value(-1.0), 10.0);
  EXPECT_DOUBLE_EQ(s.value(5.0), 50.0);
  EXPECT_GT(s.slope(1.0), 0.0);
  EXPECT_TRUE(s.conflicts().empty());
  // Up onto a held floor under a ceiling at the same height and down again: a plateau.
  const std::vector<IntervalConstraint> cap = {at(0.0, 0.0, 0.0), held(0.5, 1.5, -5.0, 15.0),
                                               at(2.0, 0.0, 0.0), held(0.9, 1.1, 15.0, 20.0)};
  const ContainedSpline p(cap);
  EXPECT_EQ(p.knotTimes(), (std::vector<double>{0.0, 0.5, 0.9, 1.1, 1.5, 2.0}));
  EXPECT_NEAR(p.knotValues()[1], 15.0 * 0.5 / 0.9, kTol);
  EXPECT_NEAR(p.knotValues()[4], 15.0 * 0.5 / 0.9, kTol);
  EXPECT_DOUBLE_EQ(p.value(1.05), 15.0);
  EXPECT_EQ(p.slope(1.05), 0.0);
}

TEST(ContainedSpline, RandomFeasibleCorridorsAreContainedEverywhere) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 600; ++trial) {
    const auto cs = randomFeasible(rng, 1 + trial % 60, 10.0);
    const ContainedSpline s(cs, trial % 2 ? kSettled : SettleOptions{});
    ASSERT_TRUE(s.conflicts().empty()) << "trial " << trial;
    for (const auto& c : cs) {
      const int samples = c.t1 > c.t0 ? 200 : 1;
      for (int k = 0; k <= samples; ++k) {
        const double t = c.t0 + (c.t1 - c.t0) * k / samples;
        const double v = s.value(t);
        ASSERT_GE(v, c.lo - kTol) << "trial " << trial << " t " << t;
        ASSERT_LE(v, c.hi + kTol) << "trial " << trial << " t " << t;
      }
    }
  }
}

TEST(ContainedSpline, KnotsAreTheGatesAndNoPieceOvershoots) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const auto cs = randomFeasible(rng, 2 + trial % 40, 8.0);
    const ContainedSpline s(cs);
    const auto gates = referenceGates(cs);
    const auto& kt = s.knotTimes();
    const auto& kx = s.knotValues();
    ASSERT_EQ(kt.size(), gates.size());
    for (std::size_t i = 0; i < kt.size(); ++i) {
      ASSERT_EQ(kt[i], gates[i].t);
      ASSERT_GE(kx[i], gates[i].lo - kTol);
      ASSERT_LE(kx[i], gates[i].hi + kTol);
    }
    for (std::size_t i = 0; i + 1 < kt.size(); ++i) {
      const double lo = std::min(kx[i], kx[i + 1]), hi = std::max(kx[i], kx[i + 1]);
      for (int k = 1; k < 100; ++k) {
        const double v = s.value(kt[i] + (kt[i + 1] - kt[i]) * k / 100.0);
        ASSERT_GE(v, lo - kTol) << "trial " << trial << " piece " << i;
        ASSERT_LE(v, hi + kTol) << "trial " << trial << " piece " << i;
      }
    }
  }
}

TEST(ContainedSpline, ValueAndSlopeAreContinuousAtKnots) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const auto cs = randomFeasible(rng, 30, 8.0);
    const ContainedSpline s(cs, trial % 2 ? kSettled : SettleOptions{});
    const auto& kt = s.knotTimes();
    const auto& kx = s.knotValues();
    for (std::size_t i = 0; i < kt.size(); ++i) {
      double gap = std::numeric_limits<double>::infinity();
      if (i > 0) gap = std::min(gap, kt[i] - kt[i - 1]);
      if (i + 1 < kt.size()) gap = std::min(gap, kt[i + 1] - kt[i]);
      if (!std::isfinite(gap) || gap < 1e-3) continue;
      const double h = gap * 1e-6;
      const double m = s.slope(kt[i]);
      const double left = (s.value(kt[i]) - s.value(kt[i] - h)) / h;
      const double right = (s.value(kt[i] + h) - s.value(kt[i])) / h;
      // One-sided differences err by about h |x''| / 2, and |x''| of a piece is a few times
      // |dx| / gap^2: far below this tolerance, while a broken slope is of the order of `scale`.
      double dx = 0.0;
      if (i > 0) dx += std::abs(kx[i] - kx[i - 1]);
      if (i + 1 < kt.size()) dx += std::abs(kx[i + 1] - kx[i]);
      const double scale = 1.0 + std::abs(m) + dx / gap;
      EXPECT_NEAR(left, m, 1e-3 * scale) << "trial " << trial << " knot " << i;
      EXPECT_NEAR(right, m, 1e-3 * scale) << "trial " << trial << " knot " << i;
      EXPECT_NEAR(s.slope(kt[i] - h), s.slope(kt[i] + h), 1e-3 * scale);
      EXPECT_NEAR(s.value(kt[i] - h), s.value(kt[i] + h), 2.0 * h * (std::abs(m) + scale) + kTol);
    }
    if (!kt.empty()) {
      EXPECT_EQ(s.slope(kt.front()), 0.0);  // meets the constant extrapolation
      EXPECT_EQ(s.slope(kt.back()), 0.0);
    }
  }
}

TEST(ContainedSpline, TravelIsTheLeastAnyContainedPathCanHave) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 600; ++trial) {
    const auto cs = randomFeasible(rng, 1 + trial % 50, 10.0);
    const ContainedSpline s(cs, trial % 2 ? kSettled : SettleOptions{});
    // Total variation of the curve, sampled densely (monotone pieces: the knots' variation).
    double tv = 0.0, prev = s.value(-1.0);
    const double end = s.knotTimes().empty() ? 0.0 : s.knotTimes().back();
    const auto& kt = s.knotTimes();
    for (std::size_t i = 0; i + 1 < kt.size(); ++i) {
      for (int k = 1; k <= 20; ++k) {
        const double v = s.value(kt[i] + (kt[i + 1] - kt[i]) * k / 20.0);
        tv += std::abs(v - prev);
        prev = v;
      }
    }
    tv += std::abs(s.value(end + 1.0) - prev);
    EXPECT_NEAR(tv, leastVariation(referenceGates(cs)), 1e-7) << "trial " << trial;
  }
}

TEST(ContainedSpline, TheStringIsAsShortAsTheGridShortestPath) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 40; ++trial) {
    const auto cs = randomFeasible(rng, 2 + trial % 5, 3.0);
    const ContainedSpline s(cs);
    const auto gates = referenceGates(cs);
    const double string = polylineLength(s.knotTimes(), s.knotValues());
    const double grid = gridShortestPath(gates, 1000);
    EXPECT_LE(string, grid + 1e-9) << "trial " << trial;
    EXPECT_GE(string, grid - 1e-3 * (1.0 + grid)) << "trial " << trial;
  }
}

TEST(ContainedSpline, SettledTheCurveStaysUntilItMustMove) {
  // A held band, then a far instant: the string crosses the band in a straight line from the
  // start; settled, it keeps its first value until the move's time before the band's end.
  const std::vector<IntervalConstraint> cs = {at(0.0, 0.0, 10.0), held(0.0, 5.0, 0.0, 40.0),
                                              at(5.2, 100.0, 110.0)};
  const ContainedSpline taut(cs);
  const ContainedSpline settled(cs, {0.1, 200.0});
  EXPECT_GT(taut.value(2.5), taut.value(0.0) + 2.0);  // drifting
  EXPECT_EQ(taut.knotTimes(), (std::vector<double>{0.0, 5.0, 5.2}));
  // Knots: the string's, and where each step's move begins: 30 mm at 200 mm/s (0.15 s, more
  // than the 0.1 s minimum), then 60 mm taking longer than the 0.2 s there are: no new knot.
  ASSERT_EQ(settled.knotTimes().size(), 4u);
  EXPECT_NEAR(settled.knotTimes()[1], 4.85, 1e-12);
  for (double t = -1.0; t <= 4.85; t += 0.01) {
    EXPECT_DOUBLE_EQ(settled.value(t), taut.value(0.0)) << t;
    EXPECT_EQ(settled.slope(t), 0.0) << t;
  }
  EXPECT_DOUBLE_EQ(settled.value(5.0), taut.value(5.0));
  EXPECT_DOUBLE_EQ(settled.value(5.2), taut.value(5.2));
  for (double t = 4.85; t <= 5.2; t += 0.001) EXPECT_GE(settled.slope(t), 0.0) << t;
  // The same travel: settling changes when the curve moves, not how far.
  EXPECT_NEAR(std::abs(settled.value(5.0) - settled.value(0.0)) + std::abs(settled.value(5.2) - settled.value(5.0)),
              std::abs(taut.value(5.0) - taut.value(0.0)) + std::abs(taut.value(5.2) - taut.value(5.0)), kTol);
}

TEST(ContainedSpline, SettlingNeverPutsTwoKnotsAtOneTime) {
  // Two knots a little more than the move time apart, where the move's start, computed as the
  // later time less the move time, rounds onto the earlier knot: a knot there would give the
  // slopes a zero step (0 / 0), and the curve would be NaN from there on.
  // (b - a is exact here, b - move is rounded; which moves round so depends on their last bits.)
  const double t0 = 45.0;
  double move = 0.0, t1 = 0.0;
  for (int k = 0; k < 1000 && t1 == 0.0; ++k) {
    const double m = 0.1 + 1e-7 * k;
    double b = t0 + m;
    while (!(b - t0 > m)) b = std::nextafter(b, 100.0);
    if (b - m == t0) {
      move = m;
      t1 = b;
    }
  }
  ASSERT_GT(t1, 0.0) << "no such pair of times found";
  const std::vector<IntervalConstraint> cs = {at(t0 - 1.0, 0.0, 0.0), held(t0 - 1.0, t0, 0.0, 0.0),
                                              at(t1, 20.0, 20.0), at(t1 + 1.0, 20.0, 20.0)};
  const ContainedSpline s(cs, {move, 0.0});
  const auto& kt = s.knotTimes();
  for (std::size_t i = 1; i < kt.size(); ++i) EXPECT_LT(kt[i - 1], kt[i]) << i;
  for (double t = t0 - 2.0; t <= t1 + 2.0; t += 0.001) {
    ASSERT_TRUE(std::isfinite(s.value(t))) << t;
    ASSERT_TRUE(std::isfinite(s.slope(t))) << t;
  }
  EXPECT_DOUBLE_EQ(s.value(t0), 0.0);
  EXPECT_DOUBLE_EQ(s.value(t1), 20.0);
}

TEST(ContainedSpline, ACorridorThatAllowsStandingStillGivesAConstant) {
  // Overlapping notes of a five-finger position: all ranges share [40, 45].
  std::vector<IntervalConstraint> cs;
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  for (int i = 0; i < 200; ++i) {
    const double t0 = 0.1 * i;
    cs.push_back({t0, t0 + (i % 3 == 0 ? 0.0 : 0.15), 40.0 - u(rng), 45.0 + u(rng), i});
  }
  cs.push_back(held(3.0, 6.0, 40.0, 45.0));
  const ContainedSpline s(cs);
  for (double v : s.knotValues()) EXPECT_DOUBLE_EQ(v, 42.5);
  for (double t = -1.0; t < 22.0; t += 0.013) {
    EXPECT_DOUBLE_EQ(s.value(t), 42.5);
    EXPECT_EQ(s.slope(t), 0.0);
  }
}

TEST(ContainedSpline, WhereTheStringIsFlatTheCurveIsFlat) {
  // Up to a plateau, along it, and down again: the plateau stays exactly flat.
  const std::vector<IntervalConstraint> cs = {at(0.0, 0.0, 0.0), held(1.0, 3.0, 20.0, 25.0),
                                              at(2.0, 20.0, 30.0), at(4.0, 0.0, 0.0)};
  const ContainedSpline s(cs);
  for (double t = 1.0; t <= 3.0; t += 0.01) {
    EXPECT_DOUBLE_EQ(s.value(t), 20.0);
    EXPECT_EQ(s.slope(t), 0.0);
  }
  EXPECT_GT(s.slope(0.5), 0.0);
  EXPECT_LT(s.slope(3.5), 0.0);
}

TEST(ContainedSpline, ConflictsAreReportedAndTheLaterConstraintWins) {
  // A held note [0, 2] at x in [0, 10]; a later one from t = 1 wants [20, 30]: it wins from 1.
  const std::vector<IntervalConstraint> cs = {held(1.0, 3.0, 20.0, 30.0),
                                              held(0.0, 2.0, 0.0, 10.0)};
  const ContainedSpline s(cs);
  EXPECT_EQ(s.conflicts(), (std::vector<int>{0}));
  EXPECT_LE(s.value(0.0), 10.0);
  for (double t = 1.0; t <= 3.0; t += 0.01) {
    EXPECT_GE(s.value(t), 20.0 - kTol);
    EXPECT_LE(s.value(t), 30.0 + kTol);
  }
  // The same with the later one below the earlier and shorter: the earlier one stops applying
  // where it is replaced, also after the later one ends.
  const std::vector<IntervalConstraint> down = {held(0.0, 5.0, 20.0, 30.0),
                                                held(1.0, 2.0, 0.0, 10.0)};
  const ContainedSpline d(down);
  EXPECT_EQ(d.conflicts(), (std::vector<int>{1}));
  EXPECT_EQ(d.knotTimes(), (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_GE(d.value(0.0), 20.0);
  for (double t = 1.0; t <= 5.0; t += 0.01) {
    EXPECT_GE(d.value(t), 0.0 - kTol);
    EXPECT_LE(d.value(t), 10.0 + kTol);
  }
}

TEST(ContainedSpline, TouchingSpansOverlapAtTheirCommonInstant) {
  const std::vector<IntervalConstraint> cs = {held(0.0, 1.0, 0.0, 10.0),
                                              held(1.0, 2.0, 20.0, 30.0)};
  EXPECT_EQ(ContainedSpline(cs).conflicts(), (std::vector<int>{1}));
  const std::vector<IntervalConstraint> apart = {held(0.0, 1.0, 0.0, 10.0),
                                                 held(1.01, 2.0, 20.0, 30.0)};
  EXPECT_TRUE(ContainedSpline(apart).conflicts().empty());
}

TEST(ContainedSpline, AConflictDropsOnlyTheConstraintsDisjointFromTheNewOne) {
  // A = [0, 2] and B = [1, 3] held together; C = [2.5, 4] meets B but not A: A stops, B stays.
  const std::vector<IntervalConstraint> cs = {held(0.0, 5.0, 0.0, 2.0), held(0.0, 5.0, 1.0, 3.0),
                                              held(1.0, 5.0, 2.5, 4.0)};
  const ContainedSpline s(cs);
  EXPECT_EQ(s.conflicts(), (std::vector<int>{2}));
  for (double t = 1.0; t <= 5.0; t += 0.01) {
    EXPECT_GE(s.value(t), 2.5 - kTol);
    EXPECT_LE(s.value(t), 3.0 + kTol);
  }
  // Before C starts the curve meets A and B together (it must leave A on its way to C).
  EXPECT_GE(s.value(0.0), 1.0 - kTol);
  EXPECT_LE(s.value(0.0), 2.0 + kTol);
}

TEST(ContainedSpline, InstantsAtOneTimeIntersect) {
  const std::vector<IntervalConstraint> cs = {at(1.0, 0.0, 10.0), at(1.0, 5.0, 20.0),
                                              at(3.0, 40.0, 50.0)};
  const ContainedSpline s(cs);
  EXPECT_TRUE(s.conflicts().empty());
  EXPECT_DOUBLE_EQ(s.value(1.0), 10.0);
  EXPECT_DOUBLE_EQ(s.value(3.0), 40.0);
  const std::vector<IntervalConstraint> clash = {at(1.0, 0.0, 10.0), at(1.0, 15.0, 20.0)};
  const ContainedSpline c(clash);
  EXPECT_EQ(c.conflicts(), (std::vector<int>{1}));
  EXPECT_GE(c.value(1.0), 15.0);
}

// --- lateral constraints -----------------------------------------------------------------------
TEST(LateralConstraints, AScaleWithItsPlannedFingeringContainsTheReferencePosture) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  for (Hand side : {Hand::Right, Hand::Left}) {
    for (bool down : {false, true}) {
      const Piece p = line(cMajor(side == Hand::Right ? 60 : 48, 2, down), side);
      const PlanResult plan = planFingering(p, kb, hand);
      const auto cs = lateralConstraints(p, plan.finger, side, kb, hand, {});
      ASSERT_EQ(cs.size(), p.notes.size());
      const double sgn = side == Hand::Right ? 1.0 : -1.0;
      for (std::size_t i = 0; i < cs.size(); ++i) {
        const Note& n = p.notes[static_cast<std::size_t>(cs[i].note)];
        const int f = plan.finger[static_cast<std::size_t>(cs[i].note)] - 1;
        ASSERT_GE(f, 0);
        const double x = kb.lateralMm(n.pitch);
        const double ref = x - sgn * hand.refOffsetMm[f];  // the middle tip with f on the key
        EXPECT_LT(cs[i].lo, ref);
        EXPECT_GT(cs[i].hi, ref);
        EXPECT_NEAR(cs[i].hi - cs[i].lo, hand.reachInwardMm[f] + hand.reachOutwardMm[f], kTol);
        // Toward the thumb the hand may be reachInward further from the key: +x for the right
        // hand (its thumb side is -x, so the hand stands to the right), -x for the left.
        EXPECT_NEAR(side == Hand::Right ? cs[i].hi - ref : ref - cs[i].lo, hand.reachInwardMm[f],
                    kTol);
        EXPECT_EQ(cs[i].t0, n.onsetSec);
        EXPECT_EQ(cs[i].t1, n.offsetSec);
      }
      // The spline through them keeps each planned finger in reach at its onset.
      const ContainedSpline h(cs);
      EXPECT_TRUE(h.conflicts().empty());
      for (const auto& c : cs) {
        EXPECT_GE(h.value(c.t0), c.lo - kTol);
        EXPECT_LE(h.value(c.t0), c.hi + kTol);
      }
    }
  }
}

TEST(LateralConstraints, TheLeftHandIsTheMirrorImage) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  Piece p = line({55, 57, 60, 62, 66, 70}, Hand::Right);
  for (std::size_t i = 0; i < 6; ++i) {
    Note n = p.notes[i];
    n.hand = Hand::Left;
    p.notes.push_back(n);
  }
  const std::vector<int> fingers = {1, 2, 3, 4, 5, 3, 1, 2, 3, 4, 5, 3};
  const auto r = lateralConstraints(p, fingers, Hand::Right, kb, hand, {});
  const auto l = lateralConstraints(p, fingers, Hand::Left, kb, hand, {});
  ASSERT_EQ(r.size(), 6u);
  ASSERT_EQ(l.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const double x = kb.lateralMm(p.notes[i].pitch);
    EXPECT_NEAR(l[i].lo, 2 * x - r[i].hi, kTol);
    EXPECT_NEAR(l[i].hi, 2 * x - r[i].lo, kTol);
    EXPECT_EQ(l[i].note, static_cast<int>(i + 6));
    // The left thumb's reference tip h - ref_1 lies on the key at the reference position.
    const int f = fingers[i] - 1;
    const double hRef = x + hand.refOffsetMm[f];  // the left tip h - ref_f lies on the key
    EXPECT_NEAR(l[i].lo, hRef - hand.reachInwardMm[f], kTol);
    EXPECT_NEAR(l[i].hi, hRef + hand.reachOutwardMm[f], kTol);
  }
}

TEST(LateralConstraints, AChordIsTheIntersectionHeldToItsEarliestRelease) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  Piece p;
  const int pitches[3] = {60, 64, 67};
  const double onsets[3] = {1.0, 1.01, 1.025};  // within the chord window
  const double offsets[3] = {2.0, 1.6, 1.8};
  for (int i = 0; i < 3; ++i) {
    Note n;
    n.pitch = pitches[i];
    n.onsetSec = onsets[i];
    n.offsetSec = offsets[i];
    n.hand = Hand::Right;
    p.notes.push_back(n);
  }
  const std::vector<int> fingers = {1, 3, 5};
  const auto cs = lateralConstraints(p, fingers, Hand::Right, kb, hand, {});
  ASSERT_EQ(cs.size(), 1u);
  double lo = -1e9, hi = 1e9;
  for (int i = 0; i < 3; ++i) {
    const int f = fingers[i] - 1;
    const double x = kb.lateralMm(pitches[i]);
    lo = std::max(lo, x - hand.refOffsetMm[f] - hand.reachOutwardMm[f]);
    hi = std::min(hi, x - hand.refOffsetMm[f] + hand.reachInwardMm[f]);
  }
  ASSERT_LT(lo, hi);
  EXPECT_DOUBLE_EQ(cs[0].lo, lo);
  EXPECT_DOUBLE_EQ(cs[0].hi, hi);
  EXPECT_EQ(cs[0].t0, 1.0);
  EXPECT_EQ(cs[0].t1, 1.6);
  EXPECT_EQ(cs[0].note, 0);
  // Given strike x per note moves the ranges with them.
  std::vector<double> strikeX = {kb.lateralMm(60) + 2.0, kb.lateralMm(64) + 2.0,
                                 kb.lateralMm(67) + 2.0};
  const auto moved = lateralConstraints(p, fingers, Hand::Right, kb, hand, strikeX);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_NEAR(moved[0].lo, lo + 2.0, kTol);
  EXPECT_NEAR(moved[0].hi, hi + 2.0, kTol);
}

TEST(LateralConstraints, UnfingeredNotesAskNothingAndAnImpossibleChordIsReported) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  Piece p = line({60, 62, 64}, Hand::Right);
  Note wide;
  wide.pitch = 96;  // with the 60 below: far beyond the hand
  wide.onsetSec = 0.0;
  wide.offsetSec = 0.2;
  wide.hand = Hand::Right;
  p.notes.push_back(wide);
  const std::vector<int> fingers = {1, 0, 3, 5};
  const auto cs = lateralConstraints(p, fingers, Hand::Right, kb, hand, {});
  ASSERT_EQ(cs.size(), 3u);  // the split chord's two notes and the third note
  EXPECT_EQ(cs[0].note, 0);
  EXPECT_EQ(cs[1].note, 3);
  EXPECT_EQ(cs[2].note, 2);
  EXPECT_EQ(ContainedSpline(cs).conflicts(), (std::vector<int>{1}));
}

// --- front-back constraints and strike points ------------------------------------------------
TEST(DepthConstraints, StrikeAndHoldRangesFollowTheIdealDepthOnTheKey) {
  const Keyboard kb;
  const DepthModel model;
  // C4 (white) with the index, C#4 (black) with the thumb, as separate notes.
  Piece p = line({60, 61}, Hand::Right, 1.0, 0.5);
  const std::vector<int> fingers = {2, 1};
  const auto cs = depthConstraints(p, fingers, Hand::Right, kb, model, kPadForwardMm);
  ASSERT_EQ(cs.size(), 4u);
  const double s = model.slackMm;
  // White key, index: ideal 45 lies on the key's wide front part; the pad within 45 +- 20, and
  // on that part (kStrikeEdgeMm in front of its end), not between the black keys.
  const double wideEnd = kb.key(60).wideDepthBackMm - kStrikeEdgeMm;
  EXPECT_EQ(cs[0].t0, 0.0);
  EXPECT_EQ(cs[0].t1, 0.0);
  EXPECT_DOUBLE_EQ(cs[0].lo, 45.0 - s - 165.0);
  EXPECT_DOUBLE_EQ(cs[0].hi, std::min(45.0 + s, wideEnd) - 165.0);
  EXPECT_LT(cs[0].hi, 45.0 + s - 165.0);
  EXPECT_EQ(cs[1].t1, 0.5);
  EXPECT_DOUBLE_EQ(cs[1].lo, cs[0].lo - s);
  EXPECT_DOUBLE_EQ(cs[1].hi, cs[0].hi + s);
  // Black key, thumb: its ideal (25) is in front of the black key: struck at its front, +slack.
  const KeyGeometry& cis = kb.key(61);
  EXPECT_DOUBLE_EQ(cs[2].lo, cis.depthFrontMm - 95.0);
  EXPECT_DOUBLE_EQ(cs[2].hi, cis.depthFrontMm + s - 95.0);
  const ContainedSpline y(cs);
  EXPECT_TRUE(y.conflicts().empty());
  const auto sp = strikePoints(p, fingers, Hand::Right, kb, y, kPadForwardMm);
  EXPECT_GE(sp[0].yMm, 45.0 - s - kTol);
  EXPECT_LE(sp[0].yMm, 45.0 + s + kTol);
  EXPECT_GE(sp[1].yMm, cis.depthFrontMm);
  EXPECT_LE(sp[1].yMm, cis.depthFrontMm + s + kTol);
  EXPECT_DOUBLE_EQ(sp[1].xMm, cis.lateralMm);
}

// Neighbouring fingers held together on close keys strike apart on their keys, as far apart as
// the gap asked (or as their keys allow), each on its strikable part; the thumb, and fingers that
// are not neighbours or not held together, strike the keys' centres.
TEST(StrikePoints, NeighboursHeldTogetherStrikeApartOnTheirKeys) {
  const Keyboard kb;
  const std::array<double, kFingers> gap = {0.0, 20.0, 20.0, 15.0, 0.0};
  for (Hand side : {Hand::Right, Hand::Left}) {
    const double dir = side == Hand::Right ? 1.0 : -1.0;
    // C#5 + D5 with 2 + 3 (right) or 3 + 2 (left), held; then E5 with 4 (2) after they end.
    Piece p;
    test::addNote(p, 73, 0.0, 1.0, side);
    test::addNote(p, 74, 0.0, 1.0, side);
    test::addNote(p, 76, 1.0, 1.5, side);
    const std::vector<int> fingers = side == Hand::Right ? std::vector<int>{2, 3, 4} : std::vector<int>{3, 2, 4};
    std::vector<IntervalConstraint> c = {{0.0, 1.5, -110.0, -110.0, -1}};
    const ContainedSpline y(c);
    const auto plain = strikePoints(p, fingers, side, kb, y, kPadForwardMm);
    const auto apart = strikePoints(p, fingers, side, kb, y, kPadForwardMm, gap);
    const int lo = side == Hand::Right ? 0 : 1, hi = 1 - lo;  // the lower finger's note
    const double before = (plain[hi].xMm - plain[lo].xMm) * dir;
    const double after = (apart[hi].xMm - apart[lo].xMm) * dir;
    EXPECT_LT(before, 16.0) << handName(side);
    EXPECT_GT(after, before + 3.0) << handName(side);
    EXPECT_LE(after, 20.0 + 1e-9) << handName(side);
    for (int i : {0, 1}) {
      const KeyGeometry& k = kb.key(p.notes[i].pitch);
      const LateralRange r = strikableWidthAt(k, apart[i].yMm, kb.config().whiteKeyPitchMm);
      EXPECT_GE(apart[i].xMm, r.loMm + 1.0) << handName(side) << " note " << i;
      EXPECT_LE(apart[i].xMm, r.hiMm - 1.0) << handName(side) << " note " << i;
      EXPECT_DOUBLE_EQ(apart[i].yMm, plain[i].yMm);
    }
    // Not held with a neighbour: where it was.
    EXPECT_DOUBLE_EQ(apart[2].xMm, plain[2].xMm);
  }
}

TEST(DepthConstraints, AChordThatCannotStrikeNearItsIdealsStrikesAnywhereOnItsKeys) {
  const Keyboard kb;
  const DepthModel model;
  const double s = model.slackMm;
  auto chord = [](std::vector<int> pitches) {
    Piece p;
    for (int pitch : pitches) {
      Note n;
      n.pitch = pitch;
      n.offsetSec = 0.5;
      n.hand = Hand::Right;
      p.notes.push_back(n);
    }
    return p;
  };
  // Index and ring on white keys: both near their ideals (45 each).
  const Piece near = chord({64, 67});
  const auto a =
      depthConstraints(near, std::vector<int>{2, 4}, Hand::Right, kb, model, kPadForwardMm);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0].lo, 45.0 - s - 165.0);
  EXPECT_DOUBLE_EQ(a[0].hi, std::min(45.0 + s, kb.key(64).wideDepthBackMm - kStrikeEdgeMm) - 165.0);
  // Thumb on C#4, middle on E4: near their ideals the wrist would be at [-40, -20] and
  // [-145, -105]; anywhere on the keys it is [-40, 50] and [-175, -30].
  const Piece far = chord({61, 64});
  const auto b =
      depthConstraints(far, std::vector<int>{1, 3}, Hand::Right, kb, model, kPadForwardMm);
  ASSERT_EQ(b.size(), 2u);
  const KeyGeometry& cis = kb.key(61);
  const KeyGeometry& e = kb.key(64);
  EXPECT_DOUBLE_EQ(b[0].lo, cis.depthFrontMm - 95.0);
  EXPECT_DOUBLE_EQ(b[0].hi, e.depthBackMm - 175.0);
  EXPECT_EQ(b[0].t1, 0.0);
  EXPECT_DOUBLE_EQ(b[1].lo, b[0].lo - s);
  EXPECT_DOUBLE_EQ(b[1].hi, b[0].hi + s);
  EXPECT_EQ(b[1].t1, 0.5);
  // A hand whose little-finger pad lies far ahead of the thumb's cannot play that chord at all:
  // each note keeps its own ranges and the spline reports the conflict.
  const std::array<double, kFingers> odd = {0.0, 165.0, 175.0, 165.0, 300.0};
  const auto c = depthConstraints(far, std::vector<int>{1, 5}, Hand::Right, kb, model, odd);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].note, 0);
  EXPECT_EQ(c[1].note, 1);
  EXPECT_FALSE(ContainedSpline(c).conflicts().empty());
}

TEST(DepthConstraints, ANoteStruckUnderHeldBlackKeysStrikesAnywhereOnItsKey) {
  // Ring and little finger hold D#4 and F#4 (black: the wrist forward); the index then plays B3
  // (white). Near its ideal the index would pull the wrist back off the held keys; anywhere on
  // its key it meets their hold range.
  const Keyboard kb;
  const DepthModel model;
  auto mk = [](int pitch, double on, double off) {
    Note n;
    n.pitch = pitch;
    n.onsetSec = on;
    n.offsetSec = off;
    n.hand = Hand::Right;
    return n;
  };
  Piece p;
  p.notes = {mk(63, 0.0, 3.0), mk(66, 0.0, 3.0), mk(59, 1.0, 1.5)};
  const auto cs = depthConstraints(p, std::vector<int>{4, 5, 2}, Hand::Right, kb, model, kPadForwardMm);
  ASSERT_EQ(cs.size(), 4u);
  const KeyGeometry& b = kb.key(59);
  EXPECT_EQ(cs[2].t0, 1.0);
  EXPECT_DOUBLE_EQ(cs[2].lo, b.depthFrontMm - 165.0);
  EXPECT_DOUBLE_EQ(cs[2].hi, b.depthBackMm - 165.0);
  EXPECT_LE(std::max(cs[2].lo, cs[1].lo), std::min(cs[2].hi, cs[1].hi));  // meets the hold
  // Alone (nothing held), it strikes near its ideal, which misses the hold range.
  Piece alone;
  alone.notes = {mk(59, 1.0, 1.5)};
  const auto a = depthConstraints(alone, std::vector<int>{2}, Hand::Right, kb, model, kPadForwardMm);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a[0].lo, 45.0 - model.slackMm - 165.0);
  EXPECT_GT(std::max(a[0].lo, cs[1].lo), std::min(a[0].hi, cs[1].hi));
}

TEST(StrikePoints, BeyondTheWideFrontPartAWhiteKeyIsStruckOnItsNarrowPart) {
  const Keyboard kb;
  // C4, D4, F4, G4, B4: the narrow part against the left edge, between two black keys, ...
  for (int pitch : {60, 62, 65, 67, 71}) {
    Piece p = line({pitch}, Hand::Right, 1.0, 0.5);
    const std::vector<int> fingers = {3};
    const KeyGeometry& k = kb.key(pitch);
    // Wrist curves that put the middle pad at 30 mm, then at 90 mm, then beyond the key's back.
    // Also a pad just behind the step from the wide part to the narrow part (it moves in front
    // of the step) and one at the front edge (it moves inside the key).
    for (double padY : {30.0, 90.0, 400.0, k.wideDepthBackMm + 1.0, 0.5}) {
      const std::vector<IntervalConstraint> c = {at(0.0, padY - 175.0, padY - 175.0)};
      const auto sp = strikePoints(p, fingers, Hand::Right, kb, ContainedSpline(c), kPadForwardMm);
      double want = std::clamp(padY, k.depthFrontMm + kStrikeEdgeMm, k.depthBackMm - kStrikeEdgeMm);
      if (std::abs(want - k.wideDepthBackMm) < kStrikeEdgeMm) want = k.wideDepthBackMm - kStrikeEdgeMm;
      EXPECT_DOUBLE_EQ(sp[0].yMm, want) << pitch << " at " << padY;
      EXPECT_DOUBLE_EQ(sp[0].xMm, want <= k.wideDepthBackMm
                                      ? k.lateralMm
                                      : 0.5 * (k.narrowLeftMm + k.narrowRightMm))
          << pitch << " at " << padY;
    }
  }
  Piece p = line({62, 62}, Hand::Right, 1.0, 0.5);
  // Notes of the other hand and unfingered notes keep (0, 0).
  const std::vector<int> some = {3, 0};
  const std::vector<IntervalConstraint> c = {at(0.0, -140.0, -140.0)};
  const auto sp = strikePoints(p, some, Hand::Left, kb, ContainedSpline(c), kPadForwardMm);
  EXPECT_EQ(sp[0].xMm, 0.0);
  EXPECT_EQ(sp[0].yMm, 0.0);
  const auto sp2 = strikePoints(p, some, Hand::Right, kb, ContainedSpline(c), kPadForwardMm);
  EXPECT_EQ(sp2[1].yMm, 0.0);
}

// --- the corpus --------------------------------------------------------------------------------
struct CorpusPiece {
  std::string name;
  Piece piece;
  std::vector<int> fingers;
};

std::vector<CorpusPiece> corpusPieces(const std::filesystem::path& corpus) {
  std::vector<CorpusPiece> out;
  for (const char* name : {"bach_846", "bach_847", "bach_850", "menuet", "prelude",
                           "childrens_corner_1", "claire_de_lune"}) {
    const auto path = corpus / "scores" / "piano-midi.de" / (std::string(name) + ".mid");
    Result<midi::SmfFile> f = midi::readSmfFile(path);
    if (!f) continue;
    CorpusPiece cp{name, midi::smfToPiece(f.value()), {}};
    assignHands(cp.piece);
    cp.fingers = planFingering(cp.piece, Keyboard(), defaultHandModel()).finger;
    out.push_back(std::move(cp));
  }
  return out;
}

// Each constraint holds at its own start unless a constraint starting at the same instant, later
// in order, overrides it (the spline's rule for conflicts).
void expectEachHoldsAtItsStart(const std::vector<IntervalConstraint>& cs, const ContainedSpline& s,
                               const std::string& what) {
  std::vector<int> order(cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cs[a].t0 < cs[b].t0; });
  int failures = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& c = cs[static_cast<std::size_t>(order[k])];
    if (k + 1 < order.size() && cs[static_cast<std::size_t>(order[k + 1])].t0 == c.t0) continue;
    const double v = s.value(c.t0);
    if (v < c.lo - kTol || v > c.hi + kTol) ++failures;
  }
  EXPECT_EQ(failures, 0) << what;
}

TEST(Corpus, StrikePointsLieOnTheStrikableParts) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto pieces = corpusPieces(corpus);
  ASSERT_GE(pieces.size(), 3u);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  for (const CorpusPiece& cp : pieces) {
    int notes = 0, narrow = 0;
    for (Hand side : {Hand::Right, Hand::Left}) {
      const auto dc = depthConstraints(cp.piece, cp.fingers, side, kb, DepthModel{}, kPadForwardMm);
      const ContainedSpline y(dc);
      expectEachHoldsAtItsStart(dc, y, cp.name + " depth");
      const auto sp = strikePoints(cp.piece, cp.fingers, side, kb, y, kPadForwardMm);
      std::vector<double> strikeX(cp.piece.notes.size(), 0.0);
      for (std::size_t i = 0; i < cp.piece.notes.size(); ++i) {
        const Note& n = cp.piece.notes[i];
        if (n.hand != side || cp.fingers[i] == 0 || !kb.contains(n.pitch)) continue;
        ++notes;
        const KeyGeometry& k = kb.key(n.pitch);
        strikeX[i] = sp[i].xMm;
        ASSERT_GE(sp[i].yMm, k.depthFrontMm) << cp.name << " note " << i;
        ASSERT_LE(sp[i].yMm, k.depthBackMm) << cp.name << " note " << i;
        if (k.black) {
          ASSERT_GE(sp[i].yMm, kb.config().blackFrontMm) << cp.name << " note " << i;
          ASSERT_EQ(sp[i].xMm, k.lateralMm);
        } else if (sp[i].yMm <= k.wideDepthBackMm) {
          ASSERT_LE(std::abs(sp[i].xMm - k.lateralMm), k.widthMm / 2) << cp.name << " note " << i;
        } else {
          ++narrow;
          ASSERT_GE(sp[i].xMm, k.narrowLeftMm) << cp.name << " note " << i;
          ASSERT_LE(sp[i].xMm, k.narrowRightMm) << cp.name << " note " << i;
        }
      }
      const auto lc = lateralConstraints(cp.piece, cp.fingers, side, kb, hand, strikeX);
      const ContainedSpline h(lc);
      expectEachHoldsAtItsStart(lc, h, cp.name + " lateral");
      std::cout << cp.name << " " << handName(side) << ": " << dc.size() << " depth constraints, "
                << y.conflicts().size() << " conflicts; " << lc.size() << " lateral, "
                << h.conflicts().size() << " conflicts\n";
    }
    EXPECT_GT(notes, 100) << cp.name;
    std::cout << cp.name << ": " << notes << " notes, " << narrow << " on a narrow part\n";
  }
}

}  // namespace
}  // namespace kenban
