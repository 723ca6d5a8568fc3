// Sections: the corridor (gates from the constraints), the taut string (funnel), slopes, the
// spline, per-chord constraints, lateral constraints, front-back constraints, strike points.
#include "motion/trajectory.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace kenban {

namespace {

// --- the corridor ------------------------------------------------------------------------------
// Between two consecutive start or end times the set of applying constraints does not change, so
// a straight segment between two points that meet the constraints at both times meets them in
// between (the band there contains both ends' intersections). The corridor therefore reduces to
// gates: at each such time, the intersection of the constraints that apply then.
struct HeapEntry {
  double key = 0.0;
  int id = 0;
};

// A binary heap of (key, id) whose top is the first by `First` among the active ids. Inactive
// entries leave lazily, and in bulk once they outnumber the active ones, so that the heap stays
// about as small as the active set.
template <class First>
class LazyHeap {
 public:
  explicit LazyHeap(const std::vector<char>& active) : active_(active) {}

  void push(double key, int id, int activeCount) {
    if (v_.size() > 2 * static_cast<std::size_t>(activeCount) + 32) {
      std::erase_if(v_, [&](const HeapEntry& x) { return !active_[x.id]; });
      std::make_heap(v_.begin(), v_.end(), First{});
    }
    v_.push_back({key, id});
    std::push_heap(v_.begin(), v_.end(), First{});
  }
  // The first active entry, or null when none is active.
  const HeapEntry* top() {
    while (!v_.empty() && !active_[v_.front().id]) {
      std::pop_heap(v_.begin(), v_.end(), First{});
      v_.pop_back();
    }
    return v_.empty() ? nullptr : &v_.front();
  }

 private:
  const std::vector<char>& active_;
  std::vector<HeapEntry> v_;
};

struct KeyBelow {  // a max-heap on the key
  bool operator()(const HeapEntry& a, const HeapEntry& b) const { return a.key < b.key; }
};
struct KeyAbove {  // a min-heap on the key
  bool operator()(const HeapEntry& a, const HeapEntry& b) const { return a.key > b.key; }
};

// Sweeps the constraints in time order, calling gate(t, lo, hi) at each start or end time, and
// appends the indices of the constraints that replaced others (sorted).
template <class OnGate>
void sweepGates(std::span<const IntervalConstraint> cs, std::vector<int>& conflicts,
                OnGate&& gate) {
  const int n = static_cast<int>(cs.size());
  std::vector<int> byStart;
  const auto earlier = [&](int a, int b) { return cs[a].t0 < cs[b].t0; };
  bool sorted = true;
  for (int i = 1; i < n && sorted; ++i) sorted = !(cs[i].t0 < cs[i - 1].t0);
  if (!sorted) {
    byStart.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) byStart[i] = i;
    std::stable_sort(byStart.begin(), byStart.end(), earlier);
  }
  const auto starting = [&](int k) { return sorted ? k : byStart[k]; };

  // The active set's intersection is [max lo, min hi]; the end heap says when the next active
  // constraint ends.
  std::vector<char> active(static_cast<std::size_t>(n), 0);
  LazyHeap<KeyBelow> maxLo(active);
  LazyHeap<KeyAbove> minHi(active), ends(active);
  int activeCount = 0;
  const auto drop = [&](int id) {
    active[id] = 0;
    --activeCount;
  };

  int s = 0;
  for (;;) {
    const HeapEntry* nextEnd = ends.top();
    if (s == n && !nextEnd) break;
    double t = nextEnd ? nextEnd->key : cs[starting(s)].t0;
    if (s < n) t = std::min(t, cs[starting(s)].t0);
    for (; s < n && cs[starting(s)].t0 == t; ++s) {
      const int c = starting(s);
      // Intervals on a line meet together when they meet pairwise, so dropping exactly the active
      // constraints disjoint from c keeps the active set's intersection non-empty.
      bool conflict = false;
      for (const HeapEntry* e = maxLo.top(); e && e->key > cs[c].hi; e = maxLo.top()) {
        drop(e->id);
        conflict = true;
      }
      for (const HeapEntry* e = minHi.top(); e && e->key < cs[c].lo; e = minHi.top()) {
        drop(e->id);
        conflict = true;
      }
      if (conflict) conflicts.push_back(c);
      active[c] = 1;
      ++activeCount;
      maxLo.push(cs[c].lo, c, activeCount);
      minHi.push(cs[c].hi, c, activeCount);
      ends.push(cs[c].t1, c, activeCount);
    }
    if (activeCount > 0) {
      assert(maxLo.top()->key <= minHi.top()->key && "the active constraints meet");
      gate(t, maxLo.top()->key, minHi.top()->key);
    }
    for (const HeapEntry* e = ends.top(); e && e->key == t; e = ends.top()) drop(e->id);
  }
  std::sort(conflicts.begin(), conflicts.end());
}

// --- the taut string ---------------------------------------------------------------------------
// The funnel algorithm on the gates: an apex (the last point of the path known to be final), an
// upper chain (convex: the shortest path from the apex to the newest upper gate end, bending
// under upper ends) and a lower chain (concave, bending over lower ends). A new gate end that
// falls beyond the opposite chain pulls the apex along that chain, and the apex's new vertex is
// final. The free start is an apex far to the left at any height (rays from it are horizontal);
// the free end leaves horizontally. The string's values are written at each gate as its
// vertices become final, so no path is kept.
struct Pt {
  double t = 0.0;
  double x = 0.0;
  int gate = -1;  // index of the gate it is an end of; -1: the apex at minus infinity
};

// > 0 when b lies counter-clockwise of a seen from o (above the ray o->a, for rising t).
double cross(const Pt& o, const Pt& a, const Pt& b) {
  if (o.gate < 0) return b.x - a.x;
  return (a.t - o.t) * (b.x - o.x) - (a.x - o.x) * (b.t - o.t);
}

class Funnel {
 public:
  // Gate i is at t[i] with ends lo[i] <= hi[i]; the values go into x[i] (x may be lo itself).
  Funnel(const std::vector<double>& t, const std::vector<double>& lo, const std::vector<double>& hi,
         std::vector<double>& x)
      : t_(t), lo_(lo), hi_(hi), x_(x) {
    up_.push_back({});
    dn_.push_back({});
  }

  void addGate(int i) {
    common_[0] = i == 0 ? lo_[0] : std::max(common_[0], lo_[i]);
    common_[1] = i == 0 ? hi_[0] : std::min(common_[1], hi_[i]);
    const Pt u{t_[i], hi_[i], i}, l{t_[i], lo_[i], i};
    addUpper(u);
    addLower(l);
  }

  // Ends the path at the last gate, leaving horizontally, and writes the remaining values.
  void finish() {
    const int last = static_cast<int>(t_.size()) - 1;
    if (last < 0) return;
    if (last_.gate < 0) {
      // Nothing ever bent the string: one constant fits every gate.
      const double v =
          std::clamp(0.5 * (common_[0] + common_[1]), common_[0], std::max(common_[0], common_[1]));
      fill(0, last, [&](int) { return v; });
      return;
    }
    // Slopes fall along the lower chain and rise along the upper one: follow whichever leaves
    // the apex away from the horizontal, as long as it does.
    if (dn_.size() - dnHead_ >= 2 && dn_[dnHead_ + 1].x > dn_[dnHead_].x) {
      for (std::size_t i = dnHead_ + 1; i < dn_.size() && dn_[i].x > dn_[i - 1].x; ++i) {
        emit(dn_[i]);
      }
    } else if (up_.size() - upHead_ >= 2 && up_[upHead_ + 1].x < up_[upHead_].x) {
      for (std::size_t i = upHead_ + 1; i < up_.size() && up_[i].x < up_[i - 1].x; ++i) {
        emit(up_[i]);
      }
    }
    const double v = last_.x;
    fill(last_.gate + 1, last, [&](int) { return v; });
  }

 private:
  void addUpper(const Pt& u) {
    bool wrapped = false;
    while (dn_.size() - dnHead_ >= 2 && cross(dn_[dnHead_], dn_[dnHead_ + 1], u) < 0) {
      ++dnHead_;
      emit(dn_[dnHead_]);
      wrapped = true;
    }
    if (wrapped) {
      up_.assign({dn_[dnHead_], u});
      upHead_ = 0;
      return;
    }
    while (up_.size() - upHead_ >= 2 && cross(up_[up_.size() - 2], up_.back(), u) <= 0) {
      up_.pop_back();
    }
    up_.push_back(u);
  }

  void addLower(const Pt& l) {
    bool wrapped = false;
    while (up_.size() - upHead_ >= 2 && cross(up_[upHead_], up_[upHead_ + 1], l) > 0) {
      ++upHead_;
      emit(up_[upHead_]);
      wrapped = true;
    }
    if (wrapped) {
      dn_.assign({up_[upHead_], l});
      dnHead_ = 0;
      return;
    }
    while (dn_.size() - dnHead_ >= 2 && cross(dn_[dn_.size() - 2], dn_.back(), l) >= 0) {
      dn_.pop_back();
    }
    dn_.push_back(l);
  }

  // A final vertex of the string: the gates since the previous one get their values.
  void emit(const Pt& p) {
    if (last_.gate < 0) {
      fill(0, p.gate, [&](int) { return p.x; });  // flat from the first gate
    } else {
      const Pt a = last_;
      fill(a.gate + 1, p.gate, [&](int i) {
        return i == p.gate ? p.x : a.x + (p.x - a.x) * ((t_[i] - a.t) / (p.t - a.t));
      });
    }
    last_ = p;
  }

  // Rounding in the interpolation must not step outside a gate.
  template <class Value>
  void fill(int from, int to, Value&& value) {
    for (int i = from; i <= to; ++i) x_[i] = std::clamp(value(i), lo_[i], hi_[i]);
  }

  const std::vector<double>& t_;
  const std::vector<double>& lo_;
  const std::vector<double>& hi_;
  std::vector<double>& x_;
  std::vector<Pt> up_, dn_;
  std::size_t upHead_ = 0, dnHead_ = 0;
  Pt last_;                    // the latest final vertex
  double common_[2] = {0, 0};  // the intersection of all gates so far
};

// --- slopes ------------------------------------------------------------------------------------
// Fritsch-Carlson monotone slopes, with the weighted harmonic mean of the neighbouring secants
// (Fritsch-Butland, as in PCHIP): zero at a local extremum or a flat side, never more than three
// times either secant, so every cubic piece is monotone. The ends get 0 to meet the constant
// extrapolation with a continuous slope.
void monotoneSlopes(const std::vector<double>& t, const std::vector<double>& x,
                    std::vector<double>& m) {
  const std::size_t n = t.size();
  m.assign(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double d0 = (x[i] - x[i - 1]) / h0, d1 = (x[i + 1] - x[i]) / h1;
    if (d0 == 0.0 || d1 == 0.0 || (d0 > 0.0) != (d1 > 0.0)) continue;
    const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    m[i] = (w0 + w1) / (w0 / d0 + w1 / d1);
  }
}

// Keeps each knot's value until the move to the next must begin (see SettleOptions).
void settleSteps(const SettleOptions& settle, std::vector<double>& t, std::vector<double>& x) {
  std::vector<double> nt, nx;
  nt.reserve(t.size());
  nx.reserve(x.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0) {
      const double dx = std::abs(x[i] - x[i - 1]);
      double move = settle.moveSec;
      if (settle.speedPerSec > 0.0) move = std::max(move, dx / settle.speedPerSec);
      // (Compared as computed: t[i] - move may round onto t[i - 1], and two knots at one time
      // would give the slopes a zero step.)
      const double start = t[i] - move;
      if (dx > 0.0 && start > t[i - 1]) {
        nt.push_back(start);
        nx.push_back(x[i - 1]);
      }
    }
    nt.push_back(t[i]);
    nx.push_back(x[i]);
  }
  t.swap(nt);
  x.swap(nx);
}

}  // namespace

// --- the spline --------------------------------------------------------------------------------
ContainedSpline::ContainedSpline(std::span<const IntervalConstraint> constraints,
                                 const SettleOptions& settle) {
  for ([[maybe_unused]] const IntervalConstraint& c : constraints) {
    assert(c.t0 <= c.t1 && c.lo <= c.hi && "IntervalConstraint needs t0 <= t1 and lo <= hi");
  }
  // The gates' lower ends go into x_ and their upper ends into m_ until the string overwrites
  // them with its values (each gate's after its own ends are read) and the slopes replace them.
  std::vector<double>& lo = x_;
  std::vector<double>& hi = m_;
  const std::size_t most = 2 * constraints.size();  // a start and an end each
  t_.reserve(most);
  lo.reserve(most);
  hi.reserve(most);
  sweepGates(constraints, conflicts_, [&](double t, double l, double h) {
    t_.push_back(t);
    lo.push_back(l);
    hi.push_back(h);
  });
  Funnel funnel(t_, lo, hi, x_);
  for (int i = 0; i < static_cast<int>(t_.size()); ++i) funnel.addGate(i);
  funnel.finish();
  if (settle.moveSec > 0.0) settleSteps(settle, t_, x_);
  monotoneSlopes(t_, x_, m_);
}

double ContainedSpline::value(double t) const {
  if (t_.empty()) return 0.0;
  if (t <= t_.front()) return x_.front();
  if (t >= t_.back()) return x_.back();
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i];
  const double s = (t - t_[i]) / h;
  const double s2 = s * s, s3 = s2 * s;
  return (2.0 * s3 - 3.0 * s2 + 1.0) * x_[i] + (s3 - 2.0 * s2 + s) * h * m_[i] +
         (-2.0 * s3 + 3.0 * s2) * x_[i + 1] + (s3 - s2) * h * m_[i + 1];
}

double ContainedSpline::slope(double t) const {
  if (t_.size() < 2 || t <= t_.front() || t >= t_.back()) return 0.0;
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i];
  const double s = (t - t_[i]) / h;
  const double s2 = s * s;
  return (6.0 * s2 - 6.0 * s) * (x_[i] - x_[i + 1]) / h + (3.0 * s2 - 4.0 * s + 1.0) * m_[i] +
         (3.0 * s2 - 2.0 * s) * m_[i + 1];
}

namespace {

// --- per-chord constraints ---------------------------------------------------------------------
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};

// The fingered notes of each chord of `side`: (note index, finger 1..5), lowest pitch first.
// Chords are grouped as groupChords (music/piece.h) does, without a vector per chord.
template <class Visit>
void forEachFingeredChord(const Piece& piece, std::span<const int> fingers, Hand side,
                          Visit&& visit) {
  assert(fingers.size() == piece.notes.size() && "one finger per note of the piece");
  const auto& ns = piece.notes;
  std::vector<int> idx;
  idx.reserve(ns.size());
  for (int i = 0; i < static_cast<int>(ns.size()); ++i) {
    if (ns[i].hand == side) idx.push_back(i);
  }
  const auto before = [&](int a, int b) {
    if (ns[a].onsetSec != ns[b].onsetSec) return ns[a].onsetSec < ns[b].onsetSec;
    return ns[a].pitch < ns[b].pitch;
  };
  if (!std::is_sorted(idx.begin(), idx.end(), before)) {
    std::stable_sort(idx.begin(), idx.end(), before);
  }
  std::vector<std::pair<int, int>> chord;
  for (std::size_t i = 0; i < idx.size();) {
    const double first = ns[idx[i]].onsetSec;
    chord.clear();
    for (; i < idx.size() && ns[idx[i]].onsetSec - first < kChordWindowSec; ++i) {
      const int f = fingers[static_cast<std::size_t>(idx[i])];
      assert(f >= 0 && f <= kFingers && "fingers are 1..5, or 0 for none");
      if (f >= 1 && f <= kFingers) chord.emplace_back(idx[i], f);
    }
    std::stable_sort(chord.begin(), chord.end(), [&](const auto& a, const auto& b) {
      return ns[a.first].pitch < ns[b.first].pitch;
    });
    if (!chord.empty()) visit(chord);
  }
}

// The intersection of the notes' ranges (lo > hi when they have nothing in common).
Range commonRange(const std::vector<std::pair<int, Range>>& ranges) {
  Range common = ranges.front().second;
  for (const auto& [note, r] : ranges) {
    common.lo = std::max(common.lo, r.lo);
    common.hi = std::min(common.hi, r.hi);
  }
  return common;
}

// Appends the chord's constraint (the intersection of the notes' ranges over [t0, t1]) or, when
// the ranges have nothing in common, each note's own.
void appendChordConstraint(std::vector<IntervalConstraint>& out, double t0, double t1,
                           const std::vector<std::pair<int, Range>>& ranges) {
  if (ranges.empty()) return;
  const Range common = commonRange(ranges);
  if (common.lo <= common.hi) {
    out.push_back({t0, t1, common.lo, common.hi, ranges.front().first});
    return;
  }
  for (const auto& [note, r] : ranges) out.push_back({t0, t1, r.lo, r.hi, note});
}

// The time span of a chord: from its first onset to its earliest release.
std::pair<double, double> chordSpan(const Piece& piece,
                                    const std::vector<std::pair<int, int>>& notes) {
  double t0 = piece.notes[static_cast<std::size_t>(notes.front().first)].onsetSec;
  double t1 = piece.notes[static_cast<std::size_t>(notes.front().first)].offsetSec;
  for (const auto& [n, f] : notes) {
    t0 = std::min(t0, piece.notes[static_cast<std::size_t>(n)].onsetSec);
    t1 = std::min(t1, piece.notes[static_cast<std::size_t>(n)].offsetSec);
  }
  return {t0, std::max(t0, t1)};
}

// Chords come in onset order and each constraint starts at its chord's first onset.
[[maybe_unused]] bool inStartOrder(const std::vector<IntervalConstraint>& cs) {
  return std::is_sorted(
      cs.begin(), cs.end(),
      [](const IntervalConstraint& a, const IntervalConstraint& b) { return a.t0 < b.t0; });
}

// Where finger f's pad strikes key k: its ideal depth moved onto the key, +-slack, on the key.
Range strikePadRange(const KeyGeometry& k, const DepthModel& model, int f) {
  const double p = std::clamp(model.idealDepthMm[static_cast<std::size_t>(f - 1)], k.depthFrontMm,
                              k.depthBackMm);
  // A white key whose ideal lies on its wide front part is struck there: its narrow part between
  // the black keys leaves two neighbouring fingers no room side by side.
  const double back = !k.black && p <= k.wideDepthBackMm ? k.wideDepthBackMm - kStrikeEdgeMm : k.depthBackMm;
  return {std::max(k.depthFrontMm, p - model.slackMm), std::max(p, std::min(back, p + model.slackMm))};
}

}  // namespace

// --- lateral constraints -----------------------------------------------------------------------
std::vector<IntervalConstraint> lateralConstraints(const Piece& piece, std::span<const int> fingers,
                                                   Hand side, const Keyboard& keyboard,
                                                   const HandModel& hand,
                                                   std::span<const double> strikeXMm) {
  assert((strikeXMm.empty() || strikeXMm.size() == piece.notes.size()) &&
         "strikeXMm: one per note of the piece, or none");
  std::vector<IntervalConstraint> out;
  out.reserve(piece.notes.size());
  std::vector<std::pair<int, Range>> ranges;
  forEachFingeredChord(piece, fingers, side, [&](const std::vector<std::pair<int, int>>& notes) {
    ranges.clear();
    for (const auto& [n, f] : notes) {
      const std::size_t i = static_cast<std::size_t>(n);
      const std::size_t fi = static_cast<std::size_t>(f - 1);
      const double x = strikeXMm.empty() ? keyboard.lateralMm(piece.notes[i].pitch) : strikeXMm[i];
      const Range r = side == Hand::Left ? Range{x + hand.refOffsetMm[fi] - hand.reachInwardMm[fi],
                                                 x + hand.refOffsetMm[fi] + hand.reachOutwardMm[fi]}
                                         : Range{x - hand.refOffsetMm[fi] - hand.reachOutwardMm[fi],
                                                 x - hand.refOffsetMm[fi] + hand.reachInwardMm[fi]};
      ranges.emplace_back(n, r);
    }
    const auto [t0, t1] = chordSpan(piece, notes);
    appendChordConstraint(out, t0, t1, ranges);
  });
  assert(inStartOrder(out));
  return out;
}

// --- front-back constraints --------------------------------------------------------------------
std::vector<IntervalConstraint> depthConstraints(const Piece& piece, std::span<const int> fingers,
                                                 Hand side, const Keyboard& keyboard,
                                                 const DepthModel& model,
                                                 std::span<const double> padForwardMm) {
  assert(padForwardMm.size() == static_cast<std::size_t>(kFingers) && "one pad offset per finger");
  std::vector<IntervalConstraint> out;
  out.reserve(2 * piece.notes.size());
  // Per note: the strike and hold ranges near the ideal (level 0) and anywhere on the key (1).
  std::array<std::vector<std::pair<int, Range>>, 2> strike, hold;
  std::vector<std::pair<int, int>> onKeys;
  std::vector<std::pair<double, Range>> held;  // earlier chords' hold ranges: (end, range)
  const double s = model.slackMm;
  forEachFingeredChord(piece, fingers, side, [&](const std::vector<std::pair<int, int>>& notes) {
    for (int level = 0; level < 2; ++level) strike[level].clear(), hold[level].clear();
    onKeys.clear();
    for (const auto& [n, f] : notes) {
      const int pitch = piece.notes[static_cast<std::size_t>(n)].pitch;
      if (!keyboard.contains(pitch)) continue;
      const KeyGeometry& k = keyboard.key(pitch);
      const double pf = padForwardMm[static_cast<std::size_t>(f - 1)];
      const Range near = strikePadRange(k, model, f);
      const Range pads[2] = {near, {k.depthFrontMm, k.depthBackMm}};
      for (int level = 0; level < 2; ++level) {
        strike[level].emplace_back(n, Range{pads[level].lo - pf, pads[level].hi - pf});
        hold[level].emplace_back(n, Range{pads[level].lo - pf - s, pads[level].hi - pf + s});
      }
      onKeys.emplace_back(n, f);
    }
    if (onKeys.empty()) return;
    const auto [t0, t1] = chordSpan(piece, onKeys);
    // A chord whose fingers cannot all strike near their ideals strikes anywhere on its keys;
    // so does one that could strike near them only by letting go of keys still held (the held
    // chords' hold ranges, where those have a common part, which the keys' whole ranges meet).
    const Range nearCommon = commonRange(strike[0]);
    bool anywhere = nearCommon.lo > nearCommon.hi;
    std::erase_if(held, [&](const std::pair<double, Range>& h) { return h.first <= t0; });
    if (!anywhere && !held.empty()) {
      Range keep{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
      for (const auto& [end, r] : held) keep = {std::max(keep.lo, r.lo), std::min(keep.hi, r.hi)};
      const auto meets = [&](const Range& r) { return std::max(r.lo, keep.lo) <= std::min(r.hi, keep.hi); };
      anywhere = keep.lo <= keep.hi && !meets(nearCommon) && meets(commonRange(strike[1]));
    }
    const int level = anywhere ? 1 : 0;
    // Notes held on after the chord's earliest release keep their own hold ranges until their
    // releases; each comes first, so that the chord's ranges (and every later constraint) win
    // where they conflict. A chord split per note gets none.
    if (model.longerHoldSec >= 0.0 && hold[level].size() > 1 &&
        commonRange(hold[level]).lo <= commonRange(hold[level]).hi) {
      for (const auto& [n, r] : hold[level]) {
        const double off = piece.notes[static_cast<std::size_t>(n)].offsetSec;
        if (off > t1 + model.longerHoldSec) {
          out.push_back({t0, off, r.lo, r.hi, n});
          held.emplace_back(off, r);
        }
      }
    }
    appendChordConstraint(out, t0, t0, strike[level]);
    appendChordConstraint(out, t0, t1, hold[level]);
    const Range h = commonRange(hold[level]);
    if (h.lo <= h.hi) held.emplace_back(t1, h);
  });
  assert(inStartOrder(out));
  return out;
}

// --- strike points -----------------------------------------------------------------------------
std::vector<StrikePoint> strikePoints(const Piece& piece, std::span<const int> fingers, Hand side,
                                      const Keyboard& keyboard, const ContainedSpline& wristY,
                                      std::span<const double> padForwardMm,
                                      std::span<const double> fingerGapMm) {
  assert(fingers.size() == piece.notes.size() && "one finger per note of the piece");
  assert(padForwardMm.size() == static_cast<std::size_t>(kFingers) && "one pad offset per finger");
  std::vector<StrikePoint> out(piece.notes.size());
  for (std::size_t i = 0; i < piece.notes.size(); ++i) {
    const Note& note = piece.notes[i];
    const int f = fingers[i];
    if (note.hand != side || f < 1 || f > kFingers || !keyboard.contains(note.pitch)) continue;
    const KeyGeometry& k = keyboard.key(note.pitch);
    double y = std::clamp(wristY.value(note.onsetSec) + padForwardMm[static_cast<std::size_t>(f - 1)],
                          k.depthFrontMm + kStrikeEdgeMm, k.depthBackMm - kStrikeEdgeMm);
    if (!k.black && std::abs(y - k.wideDepthBackMm) < kStrikeEdgeMm) {
      y = k.wideDepthBackMm - kStrikeEdgeMm;
    }
    const bool narrow = !k.black && y > k.wideDepthBackMm;
    out[i] = {narrow ? 0.5 * (k.narrowLeftMm + k.narrowRightMm) : k.lateralMm, y};
  }
  if (fingerGapMm.size() != static_cast<std::size_t>(kFingers)) return out;
  // Neighbouring fingers held together: apart on their keys. Higher fingers lie toward higher
  // notes in the right hand, lower in the left.
  const double dir = side == Hand::Right ? 1.0 : -1.0;
  std::vector<int> mine;
  for (std::size_t i = 0; i < piece.notes.size(); ++i) {
    if (piece.notes[i].hand == side && fingers[i] >= 1 && fingers[i] <= kFingers && keyboard.contains(piece.notes[i].pitch)) {
      mine.push_back(static_cast<int>(i));
    }
  }
  std::sort(mine.begin(), mine.end(), [&](int a, int b) { return piece.notes[a].onsetSec < piece.notes[b].onsetSec; });
  auto range = [&](int i) {
    const KeyGeometry& k = keyboard.key(piece.notes[i].pitch);
    const LateralRange r = strikableWidthAt(k, out[i].yMm, keyboard.config().whiteKeyPitchMm);
    const bool narrowWhite = !k.black && out[i].yMm > k.wideDepthBackMm;
    const double e = narrowWhite ? 0.5 * kStrikeEdgeMm : kStrikeEdgeMm;  // (a white key's narrow part has its side clearance already)
    return LateralRange{r.loMm + e, r.hiMm - e};
  };
  for (std::size_t a = 0; a < mine.size(); ++a) {
    const int i = mine[a];
    const Note& ni = piece.notes[i];
    for (std::size_t b = a + 1; b < mine.size() && piece.notes[mine[b]].onsetSec < ni.offsetSec; ++b) {
      const int j = mine[b];
      if (std::abs(fingers[i] - fingers[j]) != 1 || std::min(fingers[i], fingers[j]) < 2) continue;
      if (piece.notes[j].pitch == ni.pitch) continue;
      const int lo = fingers[i] < fingers[j] ? i : j, hi = lo == i ? j : i;
      const double gap = fingerGapMm[static_cast<std::size_t>(fingers[lo] - 1)];
      const double sep = (out[hi].xMm - out[lo].xMm) * dir;
      const double need = gap - sep;
      if (need <= 0.0 || sep <= 0.0) continue;  // apart, or crossed
      const LateralRange rl = range(lo), rh = range(hi);
      // Each moves half, and takes over what the other's key leaves it.
      auto room = [&](int n, const LateralRange& r, double d) {
        return std::max(0.0, d > 0.0 ? r.hiMm - out[n].xMm : out[n].xMm - r.loMm);
      };
      double mLo = std::min(0.5 * need, room(lo, rl, -dir));
      double mHi = std::min(need - mLo, room(hi, rh, dir));
      mLo = std::min(need - mHi, room(lo, rl, -dir));
      out[lo].xMm -= dir * mLo;
      out[hi].xMm += dir * mHi;
    }
  }
  return out;
}

}  // namespace kenban
