// Sections: following posture; wrist trajectories; finger strokes (keyframes); frames.
//
// Choices beyond the seed (which leaves them open):
// - Wrist height follows the notes: at each onset as high as the striking fingers reach from
//   (less reachMarginMm), and high enough that the following pads clear the keys, within
//   heightGiveMm. Pitch stays 0; yaw turns only for wide chords; the hand rolls toward the thumb
//   by thumbRollDeg while the thumb plays, ramped in and out over the stroke times.
// - A stroke has the seed's four keyframes (start moving, pressed at the onset, pressed at the
//   offset, back in the following posture) and two more inside it: over the key at strikeLiftMm
//   shortly before the onset and shortly after the offset, so that the pad goes down onto its own
//   key and comes up from it vertically instead of sweeping across neighbours (between a release
//   and the same finger striking the same key again, only as high as the time between allows,
//   repeatHopMmPerSec: a quick repeat is a small hop); held keys get hold
//   keyframes as the wrist moves. Where the eased path down to the key or up from it would pass
//   below a neighbour's top (or reach its own key's edge below the black tops), one more half
//   way puts the pad just above the black tops over its own point.
// - Interpolation: each finger's joints are its following posture plus an offset; the offset is 0
//   at the stroke's first and last keyframes and is interpolated by cubic Hermite segments with
//   zero slope at every keyframe, so every joint is C1 in time.
// - A finger whose pad the moving hand carries off its own key (while held, let go, or on its
//   way) lifts clear of the keys as a following finger does, smoothly by how far off it is.
// - Keys are struck at their centres (trajectory.h, strikePoints), except that neighbouring
//   fingers (not the thumb) holding close keys together strike apart on them, as far apart as
//   their knuckles where the keys allow, so that the fingers stay parallel instead of touching.
// - Where the thumb and a finger cross (a finger over the held thumb, the thumb under a held
//   finger), the one holding lets go crossingLiftSec before the other comes down; a thumb crossed
//   over goes back under the finger low along the white keys' front.
// - A held key is let go where the hand takes it from the finger, where the finger would touch
//   a neighbour pressing the next key (both down, the neighbour coming down, or this finger on
//   its way up; the thumb and every finger count as neighbours), and, for the thumb, where the
//   hand sets off across the keys faster than thumbLetGoMps.
// - Last, clearFreeFingers moves each finger that is not holding a key down by the least amount
//   that clears it of other keys and fingers (a thumb under a finger with room above it, as the
//   check allows, is left there; a finger that can make way only by meeting a free neighbour
//   pushes it, and the neighbour makes way next); those corrections are eased in time (C1).
//   Contacts left after that get one more small move of the free fingers (at most polishMaxDeg a
//   joint), eased over polishSec.
#include "motion/motion.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <optional>
#include <cstdlib>
#include <cstdio>

#include "motion/check.h"
#include "music/pitch.h"

namespace kenban {

// --- following posture --------------------------------------------------------------------------
std::array<double, kJoints> followingPosture(const HandModel& hand, int f, double m) {
  std::array<double, kJoints> out{};
  for (int j = 0; j < kJoints; ++j) {
    const double b = hand.followB[f][j];
    out[j] = b * (m * hand.drawnInDeg[f][j] + (1.0 - m) * hand.spreadOutDeg[f][j]) +
             (1.0 - b) * hand.refPostureDeg[f][j];
  }
  return out;
}

namespace {

double normalisedSpread(const HandModel& hand, int f, double spreadDeg) {
  const JointRange& r = hand.jointLimits[f][0];
  return r.maxDeg > r.minDeg ? std::clamp((spreadDeg - r.minDeg) / (r.maxDeg - r.minDeg), 0.0, 1.0) : 0.5;
}

// Keeps v inside [lo, hi] with a C1 bend over kBend degrees at each end (a plain clamp would put
// a kink in the motion wherever a joint reaches its limit).
inline double softClamp(double v, double lo, double hi) {
  constexpr double kBend = 2.0;
  if (v > hi - kBend) return v >= hi + kBend ? hi : v - (v - (hi - kBend)) * (v - (hi - kBend)) / (4 * kBend);
  if (v < lo + kBend) return v <= lo - kBend ? lo : v + (lo + kBend - v) * (lo + kBend - v) / (4 * kBend);
  return v;
}

// Cubic Hermite with zero end slopes: 3u^2 - 2u^3.
inline double ease(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

struct Keyframe {
  double t = 0.0;
  std::array<double, kJoints> offset{};  // joints minus the following posture at t
};

struct Stroke {
  std::vector<Keyframe> keys;  // first and last have offset 0
  std::vector<std::pair<double, double>> down;  // [touch, release] of each of its keys
  std::vector<std::pair<double, double>> glides;  // [release, end] of a thumb going back under
};

// A hand's wrist path and the smooth signals the postures depend on.
struct WristPath {
  ContainedSpline x, y;     // wrist x and y
  ContainedSpline z;        // wrist height
  ContainedSpline yaw;      // degrees: 0 but where a wide chord turns the hand
  ContainedSpline meanSpread;
  std::vector<std::pair<double, double>> thumbSpans;  // [start, end] of thumb strokes
  double rampSec = 0.1;
  double thumbRollDeg = 0.0;

  double longestSpan = 0.0;  // of thumbSpans: how far back a span that still covers t can start

  double roll(double t) const {
    double r = 0.0;
    // Spans are sorted by start; only those starting within the longest span before t can cover it.
    auto it = std::lower_bound(thumbSpans.begin(), thumbSpans.end(), t - rampSec - longestSpan - rampSec,
                               [](const std::pair<double, double>& s, double x) { return s.first < x; });
    for (; it != thumbSpans.end(); ++it) {
      const auto& [a, b] = *it;
      if (a - rampSec > t) break;
      if (b + rampSec < t) continue;
      const double w = t < a ? ease((t - (a - rampSec)) / rampSec)
                             : (t > b ? 1.0 - ease((t - b) / rampSec) : 1.0);
      r = std::max(r, w);
    }
    return thumbRollDeg * r;
  }
};

HandPose poseAt(const WristPath& w, double t, const HandModel& hand) {
  HandPose p;
  p.rootMm = glm::dvec3(w.x.value(t), w.y.value(t), w.z.value(t));
  p.rollDeg = -w.roll(t);  // negative roll lowers the thumb side (hand/kinematics.h)
  p.yawDeg = w.yaw.value(t);
  const double m = std::clamp(w.meanSpread.value(t), 0.0, 1.0);
  for (int f = 0; f < kFingers; ++f) p.jointDeg[f] = followingPosture(hand, f, m);
  return p;
}

// A held range ends a little before its note's release, so that the hand is free to set off
// toward the next note (which often starts at that very instant) while the key is still down;
// the finger keeps the key by its own posture meanwhile.
// With `comfortMmPerSec` > 0 (the lateral path) the hand leaves sooner where the next range is
// far: early enough to get there at that speed, as a pianist lets go of a note before a leap
// rather than flying across the keys with the key still down (at most half the hold).
std::vector<IntervalConstraint> earlyRelease(std::vector<IntervalConstraint> cs, const MotionConfig& cfg,
                                             double comfortMmPerSec = 0.0) {
  std::vector<double> leave(cs.size(), cfg.handLeavesSec);
  std::vector<std::size_t> order(cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cs[a].t0 < cs[b].t0; });
  std::vector<double> starts(cs.size());
  for (std::size_t k = 0; k < order.size(); ++k) starts[k] = cs[order[k]].t0;
  // A hold that a later range, starting while it lasts, has nothing in common with ends there
  // (the path would drop it there: ContainedSpline), so that the hand leaves it in good time.
  for (std::size_t i = 0; i < cs.size(); ++i) {
    IntervalConstraint& c = cs[i];
    if (c.t1 <= c.t0) continue;
    for (auto k = std::upper_bound(starts.begin(), starts.end(), c.t0); k != starts.end() && *k < c.t1; ++k) {
      const IntervalConstraint& n = cs[order[static_cast<std::size_t>(k - starts.begin())]];
      if (n.lo > c.hi || n.hi < c.lo) {
        c.t1 = n.t0;
        break;
      }
    }
  }
  if (comfortMmPerSec > 0.0) {
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const IntervalConstraint& c = cs[i];
      if (c.t1 <= c.t0) continue;
      // The first range that starts as this hold ends (or later).
      const auto it = std::lower_bound(starts.begin(), starts.end(), c.t1 - 1e-6);
      if (it == starts.end()) continue;
      const IntervalConstraint& n = cs[order[static_cast<std::size_t>(it - starts.begin())]];
      const double d = std::max({0.0, n.lo - c.hi, c.lo - n.hi});
      leave[i] = std::max(leave[i], d / comfortMmPerSec - std::max(0.0, n.t0 - c.t1));
    }
  }
  for (std::size_t i = 0; i < cs.size(); ++i) {
    IntervalConstraint& c = cs[i];
    if (c.t1 > c.t0) c.t1 -= std::min(leave[i], 0.5 * (c.t1 - c.t0));
  }
  return cs;
}

// The first wrist x where `reaches` holds, outward from x0 in 5 mm steps either way (up to
// 60 mm), or none.
template <class Reaches>
std::optional<double> firstReaching(double x0, Reaches&& reaches) {
  for (int k = 0; k <= 12; ++k) {
    for (double sgnK : {1.0, -1.0}) {
      if (k == 0 && sgnK < 0) continue;
      if (reaches(x0 + sgnK * 5.0 * k)) return x0 + sgnK * 5.0 * k;
    }
  }
  return std::nullopt;
}

// The range about xf (where `reaches` holds) over which it holds, each edge bisected to within
// 100 / 64 mm and taken insideMm inside (at most a quarter of the width, at least 1 mm; xf
// alone where that leaves nothing): at an edge a finger is at its spread's limit, and the
// slightest turn of the hand while it holds its key would take the key from it.
template <class Reaches>
std::pair<double, double> reachingRange(double xf, double insideMm, Reaches&& reaches) {
  double loBad = xf - 100.0, loGood = xf, hiGood = xf, hiBad = xf + 100.0;
  for (int it = 0; it < 6; ++it) {
    const double m1 = 0.5 * (loBad + loGood);
    (reaches(m1) ? loGood : loBad) = m1;
    const double m2 = 0.5 * (hiGood + hiBad);
    (reaches(m2) ? hiGood : hiBad) = m2;
  }
  const double in = std::max(1.0, std::min(insideMm, 0.25 * (hiGood - loGood)));
  const double lo = loGood + in, hi = hiGood - in;
  return lo > hi ? std::pair{xf, xf} : std::pair{lo, hi};
}

std::string describe(const Piece& piece, int n) {
  const Note& x = piece.notes[n];
  char buf[64];
  std::snprintf(buf, sizeof buf, " at %.3f s", x.onsetSec);
  return "note " + std::to_string(n) + " (" + spellPitch(x.pitch) + buf + ")";
}

// The smallest distance between the capsules of two fingers (negative where they overlap).
// Segment pairs whose bounding spheres are more than `beyondMm` apart are not measured (the
// result is then only known to exceed beyondMm).
// A sphere around a whole finger (its capsules inside): the cheap first test of a pair.
struct FingerSphere {
  glm::dvec3 centre;
  double radius;
};
FingerSphere fingerSphere(const FingerGeometry& g) {
  const glm::dvec3 c = 0.5 * (g.jointMm[0] + g.jointMm[3]);
  double r2 = 0.0;
  for (const glm::dvec3& j : g.jointMm) r2 = std::max(r2, glm::dot(j - c, j - c));
  return {c, std::sqrt(r2) + std::max({g.radiusMm[0], g.radiusMm[1], g.radiusMm[2]})};
}
// Whether two fingers' spheres are more than `beyondMm` apart (their capsules then are too).
bool apart(const FingerSphere& a, const FingerSphere& b, double beyondMm) {
  const double reach = a.radius + b.radius + beyondMm;
  return glm::dot(a.centre - b.centre, a.centre - b.centre) > reach * reach;
}

// A finger's bounding spheres: the whole finger's, and each capsule's (its centre, and half its
// length plus its radius), for culling the pairs of a capsule test.
struct FingerBounds {
  FingerSphere whole;
  std::array<glm::dvec3, 3> centre;
  std::array<double, 3> reach;
};
FingerBounds boundsOf(const FingerGeometry& g) {
  FingerBounds b;
  b.whole = fingerSphere(g);
  for (int s = 0; s < 3; ++s) {
    b.centre[s] = 0.5 * (g.jointMm[s] + g.jointMm[s + 1]);
    b.reach[s] = 0.5 * glm::length(g.jointMm[s + 1] - g.jointMm[s]) + g.radiusMm[s];
  }
  return b;
}
using HandBounds = std::array<FingerBounds, kFingers>;
HandBounds boundsOf(const HandGeometry& g) {
  HandBounds b;
  for (int f = 0; f < kFingers; ++f) b[f] = boundsOf(g.fingers[f]);
  return b;
}

// Whether capsules sa of a and sb of b are surely more than beyondMm apart.
bool capsulesApart(const FingerBounds& a, int sa, const FingerBounds& b, int sb, double beyondMm) {
  const double reach = a.reach[sa] + b.reach[sb] + beyondMm;
  const glm::dvec3 dc = a.centre[sa] - b.centre[sb];
  return glm::dot(dc, dc) > reach * reach;
}

// The least capsule-to-capsule distance between two fingers; infinity where it is surely more
// than beyondMm (infinite: every pair is measured). It stops at the first pair closer than
// stopBelowMm, and returns that pair's distance.
double capsuleGap(const FingerGeometry& a, const FingerBounds& ba, const FingerGeometry& b,
                  const FingerBounds& bb, double beyondMm,
                  double stopBelowMm = -std::numeric_limits<double>::infinity()) {
  double gap = std::numeric_limits<double>::infinity();
  // Whole fingers first: most pairs of a hand are far apart.
  if (apart(ba.whole, bb.whole, beyondMm)) return gap;
  for (int sa = 0; sa < 3; ++sa) {
    for (int sb = 0; sb < 3; ++sb) {
      if (capsulesApart(ba, sa, bb, sb, beyondMm)) continue;
      const double d = segmentDistance(a.jointMm[sa], a.jointMm[sa + 1], b.jointMm[sb], b.jointMm[sb + 1]);
      gap = std::min(gap, d - a.radiusMm[sa] - b.radiusMm[sb]);
      if (gap < stopBelowMm) return gap;
    }
  }
  return gap;
}

double capsuleGap(const FingerGeometry& a, const FingerGeometry& b,
                  double beyondMm = std::numeric_limits<double>::infinity()) {
  return capsuleGap(a, boundsOf(a), b, boundsOf(b), beyondMm);
}

// Whether two fingers come closer than gapMm, without measuring every pair.
bool closerThan(const FingerGeometry& a, const FingerBounds& ba, const FingerGeometry& b,
                const FingerBounds& bb, double gapMm) {
  return capsuleGap(a, ba, b, bb, gapMm, gapMm) < gapMm;
}

// Whether the thumb comes closer than gapMm to finger b only from below it: every such pair of
// capsules passes the check's thumb-under rule (thumbPassesUnder) with marginMm to spare, and
// there is one such pair at least.
bool thumbOnlyUnder(const FingerGeometry& thumb, const FingerGeometry& b, double gapMm, double marginMm) {
  bool any = false;
  for (int sa = 0; sa < 3; ++sa) {
    for (int sb = 0; sb < 3; ++sb) {
      const SegmentClosest c = segmentClosest(thumb.jointMm[sa], thumb.jointMm[sa + 1], b.jointMm[sb], b.jointMm[sb + 1]);
      if (c.distance >= thumb.radiusMm[sa] + b.radiusMm[sb] + gapMm) continue;
      if (!thumbPassesUnder(c, thumb.radiusMm[sa], b.radiusMm[sb], marginMm)) return false;
      any = true;
    }
  }
  return any;
}

// Whether finger f, posed as in p, leaves its neighbours room: each neighbour, turned half way
// from its reference spread to its limit away from it, clears it (capsule to capsule). A finger cannot turn
// sideways further than the fingers beside it make way.
bool clearOfNeighbours(const HandModel& hand, Hand side, const HandPose& p, int f) {
  for (int n : {f - 1, f + 1}) {
    if (n < 0 || n >= kFingers) continue;
    double best = -std::numeric_limits<double>::infinity();
    for (double lim : {hand.jointLimits[n][0].minDeg, hand.jointLimits[n][0].maxDeg}) {
      HandPose q = p;
      q.jointDeg[n][0] = 0.5 * (lim + hand.refPostureDeg[n][0]);
      const HandGeometry g = forwardKinematics(hand, side, q);
      best = std::max(best, capsuleGap(g.fingers[f], g.fingers[n]));
    }
    if (best < 0.0) return false;
  }
  return true;
}

// Whether finger f, posed as in q, leaves its neighbours room: each, as it is or lifted at its
// knuckle as far as it goes, clears it (capsule to capsule). A held key is not kept by a posture
// that no neighbour can get out of the way of (a thumb curled up under the index's knuckle).
bool leavesRoom(const HandModel& hand, Hand side, const HandPose& q, int f) {
  constexpr double kGapMm = 0.3;
  const HandGeometry g = forwardKinematics(hand, side, q);
  // A thumb held under the hand beyond the middle finger's knuckle (the hand moving on toward the
  // thumb's side while it keeps its key) is turned as far under as it goes: coming back from there
  // it must pass through the index finger. A pianist lets it go first.
  if (f == 0) {
    const double toLittle = side == Hand::Right ? 1.0 : -1.0;
    if ((g.fingers[0].padMm.x - g.fingers[2].jointMm[0].x) * toLittle > 0.0) return false;
  }
  HandPose lifted = q;
  bool anyLifted = false;
  for (int n : {f - 1, f + 1}) {
    if (n < 0 || n >= kFingers || capsuleGap(g.fingers[f], g.fingers[n], kGapMm) >= kGapMm) continue;
    lifted.jointDeg[n][1] = hand.jointLimits[n][1].minDeg;
    anyLifted = true;
  }
  if (!anyLifted) return true;
  const HandGeometry h = forwardKinematics(hand, side, lifted);
  for (int n : {f - 1, f + 1}) {
    if (n < 0 || n >= kFingers || lifted.jointDeg[n][1] == q.jointDeg[n][1]) continue;
    if (capsuleGap(h.fingers[f], h.fingers[n], kGapMm) < kGapMm) return false;
  }
  return true;
}

// Whether finger f reaches `target` from pose p in a posture that leaves its neighbours room.
bool holdsRoomily(const HandModel& hand, Hand side, const HandPose& p, int f, const glm::dvec3& target) {
  const StrikeIk ik = solveStrikeIfReached(hand, side, p, f, target);
  if (!ik.reached) return false;
  HandPose q = p;
  q.jointDeg[f] = ik.jointDeg;
  return leavesRoom(hand, side, q, f);
}

// Where a key can be pressed from pose p: the reachable point of the key's surface (a little
// inside its edges, pressed pressFraction or at least `shallowest` of the travel) nearest to
// `cur`, among the nearest `tries` candidates, or none. Used for a strike point out of reach
// (another point of the same key) and for a held key as the hand moves on (the pad slides).
std::optional<glm::dvec3> holdPoint(const HandModel& hand, Hand side, const HandPose& p, int f,
                                    const KeyGeometry& key, const glm::dvec3& cur,
                                    const KeyboardConfig& kc, const MotionConfig& cfg,
                                    double shallowest, int tries, bool roomy = false) {
  struct Cand {
    double cost;
    glm::dvec3 at;
  };
  std::vector<Cand> cands;
  constexpr double kEdgeMm = 3.0;
  for (double press : {cfg.pressFraction, shallowest}) {
    for (int iy = -5; iy <= 3; ++iy) {
      const double y = std::clamp(cur.y + 8.0 * iy, key.depthFrontMm + kEdgeMm, key.depthBackMm - kEdgeMm);
      const LateralRange w = strikableWidthAt(key, y, kc.whiteKeyPitchMm);
      const double xl = w.loMm + kEdgeMm, xr = w.hiMm - kEdgeMm;
      if (xl > xr) continue;
      for (int ix = -3; ix <= 3; ++ix) {
        const glm::dvec3 at(std::clamp(cur.x + 2.5 * ix, xl, xr), y, key.topZMm - press * key.travelMm);
        cands.push_back({glm::length(at - cur), at});
      }
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.cost < b.cost; });
  // The nearest few only: the pad slides a little on its key, it does not wander over it.
  int tried = 0;
  for (const Cand& c : cands) {
    if (c.cost < 1e-9) continue;  // the current target, known not to reach
    if (++tried > tries) break;
    if (roomy ? holdsRoomily(hand, side, p, f, c.at) : reachesStrike(hand, side, p, f, c.at)) return c.at;
  }
  return std::nullopt;
}

// A correction of joint j of finger f from `from` to `to`, as a share of the room the joint has
// in that direction (-1..1; negative toward its minimum). Eased in time as shares, corrections
// never carry a joint past its limit, so none is clamped there with a jolt.
float roomShare(const HandModel& hand, int f, int j, double from, double to) {
  const JointRange& r = hand.jointLimits[f][j];
  const double d = to - from;
  if (d == 0.0) return 0.0f;
  const double room = d > 0.0 ? r.maxDeg - from : from - r.minDeg;
  return room > 1e-9 ? static_cast<float>(std::clamp(d / room, -1.0, 1.0)) : 0.0f;
}

// A frame's corrections of the free fingers: each joint's roomShare.
using Corr = std::array<std::array<float, kJoints>, kFingers>;

// The corrections that take pose `from` to pose `to`; false where there are none.
bool correctionOf(const HandModel& hand, const HandPose& from, const HandPose& to, Corr& c) {
  bool any = false;
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) {
      c[f][j] = roomShare(hand, f, j, from.jointDeg[f][j], to.jointDeg[f][j]);
      any = any || c[f][j] != 0.0f;
    }
  }
  return any;
}

// Corrections eased in time, frame by frame: each joint's correction widened to its largest
// over +-rad frames (keeping its sign), then averaged over the same span. The result is at least
// what every frame asked for, begins before a contact and ends after it, and is C1 in time.
std::vector<Corr> easeInTime(const std::vector<Corr>& corr, long rad) {
  const long n = static_cast<long>(corr.size());
  std::vector<Corr> eased(corr.size(), Corr{});
  std::vector<float> wide(corr.size());
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) {
      bool any = false;
      for (long i = 0; i < n && !any; ++i) any = corr[i][f][j] != 0.0f;
      if (!any) continue;
      for (long i = 0; i < n; ++i) {
        float best = 0.0f;
        for (long k = std::max(0L, i - rad); k <= std::min(n - 1, i + rad); ++k) {
          if (std::abs(corr[k][f][j]) > std::abs(best)) best = corr[k][f][j];
        }
        wide[i] = best;
      }
      double sum = 0.0;
      for (long k = -rad; k <= rad; ++k) sum += wide[std::clamp(k, 0L, n - 1)];
      for (long i = 0; i < n; ++i) {
        eased[i][f][j] = static_cast<float>(sum / static_cast<double>(2 * rad + 1));
        sum += wide[std::min(i + rad + 1, n - 1)] - wide[std::max(i - rad, 0L)];
      }
    }
  }
  return eased;
}

struct OwnKey {
  double t0, t1;
  int pitch;
};

// How far the point (x, y) lies outside key k's top surface, sideways or beyond its back end
// (negative inside: how far inside the nearest of those edges; the keys have no front edge).
double outsideKeyMm(const Keyboard& kb, const KeyGeometry& k, const glm::dvec3& at) {
  const KeyboardConfig& c = kb.config();
  auto rect = [&](double x0, double x1, double y0, double y1) {
    const double dx = std::max({x0 - at.x, 0.0, at.x - x1});
    const double dy = std::max({y0 - at.y, 0.0, at.y - y1});
    if (dx > 0.0 || dy > 0.0) return std::hypot(dx, dy);
    return -std::min({at.x - x0, x1 - at.x, at.y - y0, y1 - at.y});
  };
  constexpr double kFront = -std::numeric_limits<double>::infinity();
  if (k.black) {
    return rect(k.lateralMm - k.widthMm / 2, k.lateralMm + k.widthMm / 2, kFront, c.blackFrontMm + c.blackKeyLengthMm);
  }
  const double half = c.whiteKeyPitchMm / 2;
  return std::min(rect(k.lateralMm - half, k.lateralMm + half, kFront, k.wideDepthBackMm),
                  rect(k.narrowLeftMm, k.narrowRightMm, kFront, c.whiteKeyLengthMm));
}

// The last word on the fingers that are not holding a key down (the smooth corrections of the
// frame loop leave a few contacts where several act at once): each such finger whose pad is
// below the top of a key it is not playing, or whose capsules touch another finger's, moves by
// the least amount that clears it along the first of a few natural movements that does: lifting
// at the knuckle, turning aside from the finger it touches, both. The least amount is found by
// bisection, so it grows and shrinks continuously as the contact comes and goes.
template <class Own>
void clearFreeFingers(const HandModel& hand, Hand side, const Keyboard& kb, HandPose& p,
                      const std::array<bool, kFingers>& pinned, const std::array<float, kFingers>& freedom,
                      const Own& own, const HandGeometry* known = nullptr,
                      std::array<bool, kFingers>* lowOut = nullptr) {
  constexpr double kGapMm = 0.3, kAboveMm = 0.3, kUnderMarginMm = 0.5;
  constexpr int kThumbLiftSteps = 16;
  const double highest = kb.config().blackHeightMm + kAboveMm;
  // Whether finger f's pad is below the top of a key it is not playing.
  auto lowOnOther = [&](const HandGeometry& g, int f) {
    const glm::dvec3& pad = g.fingers[f].padMm;
    if (pad.z >= highest) return false;
    const int k = keyUnder(kb, pad.x, pad.y);
    return k >= 0 && pad.z < kb.key(k).topZMm + kAboveMm && !own(f, k);
  };
  // The first trouble of finger f in geometry g: -1 none, 5 its pad is low over a key, else the
  // finger it touches.
  // With `spare`, touching that finger is no trouble (see the second try below).
  auto trouble = [&](const HandGeometry& g, int f, int spare = -1) {
    if (lowOnOther(g, f)) return kFingers;
    const HandBounds b = boundsOf(g);
    for (int o = 0; o < kFingers; ++o) {
      if (o == f || o == spare || !closerThan(g.fingers[f], b[f], g.fingers[o], b[o], kGapMm)) continue;
      // A thumb passing under a finger with room between them is no trouble of either.
      if ((f == 0 || o == 0) && thumbOnlyUnder(g.fingers[f == 0 ? f : o], g.fingers[f == 0 ? o : f], kGapMm, kUnderMarginMm)) continue;
      return o;
    }
    return -1;
  };
  // A finger whose key is down but whose pad is on another key (the hand moving under it between
  // keyframes) is not holding its key: it lifts off the other one like a free finger.
  HandGeometry g = known ? *known : forwardKinematics(hand, side, p);
  std::array<bool, kFingers> holding = pinned, low{};
  for (int f = 0; f < kFingers; ++f) {
    low[f] = lowOnOther(g, f);
    holding[f] = holding[f] && !low[f];
  }
  if (lowOut) *lowOut = low;
  // Most frames have no trouble at all: each pair is measured once to tell.
  auto allClear = [&]() {
    for (int f = 0; f < kFingers; ++f) {
      if (!holding[f] && lowOnOther(g, f)) return false;
    }
    const HandBounds bd = boundsOf(g);
    for (int a = 0; a < kFingers; ++a) {
      for (int b = a + 1; b < kFingers; ++b) {
        if (holding[a] && holding[b]) continue;
        if (!closerThan(g.fingers[a], bd[a], g.fingers[b], bd[b], kGapMm)) continue;
        if (a == 0 && thumbOnlyUnder(g.fingers[0], g.fingers[b], kGapMm, kUnderMarginMm)) continue;
        return false;
      }
    }
    return true;
  };
  // Spread is positive away from the middle finger (the middle: toward the thumb).
  auto towardThumb = [](int f) { return f <= 2 ? 1.0 : -1.0; };
  // The freest fingers make way first (a finger about to press its key keeps its course while
  // a following neighbour can move); the thumb passes under, so others make way for it.
  std::array<int, kFingers> order{1, 2, 3, 4, 0};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return freedom[a] > freedom[b]; });
  bool yield = true;
  if (allClear()) return;
  for (int round = 0; round < 8; ++round) {
    bool moved = false, left = false;
    for (int f : order) {
      if (holding[f]) continue;
      const int o = trouble(g, f);
      if (o < 0) continue;
      left = true;
      if (yield && o < kFingers && !holding[o] && freedom[o] > freedom[f] + 1e-6f) continue;
      // Movements (joint changes at full length), in the order tried.
      std::array<std::array<double, kJoints>, 5> moves{};
      int count = 0;
      const double away = o == kFingers ? 0.0 : (o < f ? -towardThumb(f) : towardThumb(f));
      auto add = [&](double spread, double knuckle, double middle) {
        moves[count++] = {spread, knuckle, middle, 0.0};
      };
      if (o == kFingers) {
        add(0.0, -45.0, 0.0);
        add(0.0, -45.0, -40.0);
        // A thumb lifted straight up may rise into the index finger over it: it turns away from
        // the hand as it lifts, or only turns.
        if (f == 0) {
          add(30.0, -45.0, 0.0);
          add(30.0, 0.0, 0.0);
        }
      } else if (f == 0) {
        // The thumb passes under: it turns aside below the finger over it, and lifts only
        // where that does not clear it (lifting takes it up into the finger).
        add(away * 30.0, 0.0, 0.0);
        add(0.0, -45.0, 0.0);
        add(away * 30.0, -45.0, 0.0);
      } else if (o == 0) {
        add(0.0, -45.0, 0.0);
        add(away * 30.0, 0.0, 0.0);
        add(away * 30.0, -45.0, 0.0);
      } else {
        add(away * 30.0, 0.0, 0.0);
        add(0.0, -45.0, 0.0);
        add(away * 30.0, -45.0, 0.0);
      }
      const std::array<double, kJoints> base = p.jointDeg[f];
      auto apply = [&](HandPose& q, const std::array<double, kJoints>& mv, double u) {
        for (int j = 0; j < kJoints; ++j) {
          const JointRange& r = hand.jointLimits[f][j];
          q.jointDeg[f][j] = std::clamp(base[j] + u * mv[j], r.minDeg, r.maxDeg);
        }
      };
      // Only finger f moves: the others' geometry stays that of p.
      HandGeometry gq = g;
      int spare = -1;
      auto troubleAt = [&](const HandPose& q) {
        updateFinger(hand, side, q, f, gq);
        return trouble(gq, f, spare) >= 0;
      };
      // The least amount along each movement, found by bisection where the full movement clears.
      // A thumb low over a key is looked at along the way too: lifted in full it meets the finger
      // over it, but a little is all it needs to clear the key, below that finger (taken over it
      // instead, by a larger movement, it would leap up high above the keys).
      const int steps = f == 0 && o == kFingers ? kThumbLiftSteps : 1;
      // Turned away in full, a finger may meet its other neighbour: where no movement clears
      // both, a free neighbour on the far side is pushed (it makes way in the next round). Not for
      // the index making way for the thumb: that contact is the thumb passing under, which the
      // moves above are made for (pushing the middle finger there makes more contacts).
      const int far = o == kFingers || o == 0 ? -1 : f + (o < f ? 1 : -1);
      const bool push = far >= 1 && far < kFingers && !holding[far];
      for (int m = 0; m < count * (push ? 2 : 1); ++m) {
        spare = m >= count ? far : -1;
        const std::array<double, kJoints>& mv = moves[m % count];
        if (m >= count && mv[0] == 0.0) continue;
        HandPose q = p;
        double lo = 0.0, hi = 1.0;
        bool clears = false;
        for (int k = 1; k <= steps && !clears; ++k) {
          const double u = static_cast<double>(k) / steps;
          apply(q, mv, u);
          clears = !troubleAt(q);
          (clears ? hi : lo) = u;
        }
        if (!clears) continue;
        for (int it = 0; it < 10; ++it) {
          const double mid = 0.5 * (lo + hi);
          apply(q, mv, mid);
          (troubleAt(q) ? lo : hi) = mid;
        }
        apply(p, mv, hi);
        updateFinger(hand, side, p, f, g);
        moved = true;
        break;
      }
    }
    if (!left) break;
    if (!moved) {
      if (!yield) break;
      yield = false;  // the freer finger could not make way: this one moves after all
    }
  }
}

// --- the hand -----------------------------------------------------------------------------------
void planHand(const Piece& piece, std::span<const int> fingers, Hand side, const Keyboard& kb,
              const HandModel& hand, const MotionConfig& cfg, Motion& out) {
  HandMotion& hm = side == Hand::Right ? out.right : out.left;
  hm.side = side;
  std::vector<int> notes;
  for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
    const Note& n = piece.notes[i];
    if (n.hand != side || fingers[i] < 1 || fingers[i] > 5) continue;
    if (!kb.contains(n.pitch)) {
      out.notesOfConcern.push_back(describe(piece, i) + ": outside the keyboard; not played");
      continue;
    }
    notes.push_back(i);
  }
  hm.used = !notes.empty();
  std::vector<int> fing(piece.notes.size(), 0);
  for (int i : notes) fing[i] = fingers[i];
  std::vector<int> byOnset(notes.begin(), notes.end());  // the hand's notes by onset
  std::stable_sort(byOnset.begin(), byOnset.end(), [&](int a, int b) { return piece.notes[a].onsetSec < piece.notes[b].onsetSec; });

  // Reference pads from the kinematics; the lateral model uses the same offsets.
  const std::array<glm::dvec3, kFingers> refPad = referencePadOffsets(hand, side);
  HandModel lat = hand;
  const double sgn = side == Hand::Left ? -1.0 : 1.0;
  for (int f = 0; f < kFingers; ++f) {
    lat.refOffsetMm[f] = sgn * (refPad[f].x - refPad[2].x);
  }
  // Sideways reach as the kinematics has it: from the reference posture, how far each pad can
  // move toward the thumb and toward the little finger while pressing a little below its rest
  // height (bisection on the inverse kinematics); lateralReachShare of it makes the ranges.
  {
    HandPose p;
    for (int f = 0; f < kFingers; ++f) p.jointDeg[f] = hand.refPostureDeg[f];
    const double towardThumb = side == Hand::Left ? 1.0 : -1.0;
    for (int f = 0; f < kFingers; ++f) {
      for (int dir = 0; dir < 2; ++dir) {
        const double sgnDir = dir == 0 ? towardThumb : -towardThumb;
        double lo = 0.0, hi = 120.0;
        auto reaches = [&](double d) {
          const StrikeIk ik = solveStrike(hand, side, p, f, refPad[f] + glm::dvec3(sgnDir * d, 0.0, -cfg.reachProbeDownMm));
          if (!ik.reached) return false;
          HandPose q = p;
          q.jointDeg[f] = ik.jointDeg;
          return clearOfNeighbours(hand, side, q, f);
        };
        if (!reaches(0.0)) hi = 0.0;
        for (int it = 0; it < 10 && hi > 0.0; ++it) {
          const double mid = 0.5 * (lo + hi);
          (reaches(mid) ? lo : hi) = mid;
        }
        (dir == 0 ? lat.reachInwardMm[f] : lat.reachOutwardMm[f]) = cfg.lateralReachShare * lo;
      }
    }
  }
  std::array<double, kFingers> padForward{};
  for (int f = 0; f < kFingers; ++f) padForward[f] = refPad[f].y;

  WristPath w;
  const SettleOptions settle{cfg.settleSec, cfg.settleMmPerSec};
  w.rampSec = cfg.leadSec;
  w.thumbRollDeg = cfg.thumbRollDeg;

  // The lowest pad, relative to the wrist, of the reference and any following posture (any mean
  // spread), rolled or not: what the height must lift clear of the keys.
  double lowestFollow = std::numeric_limits<double>::infinity();
  for (double roll : {0.0, -cfg.thumbRollDeg}) {
    HandPose p;
    p.rollDeg = roll;
    p.jointDeg = hand.refPostureDeg;
    for (int k = -1; k <= 4; ++k) {  // -1: the reference posture
      if (k >= 0) {
        for (int f = 0; f < kFingers; ++f) p.jointDeg[f] = followingPosture(hand, f, k / 4.0);
      }
      const HandGeometry g = forwardKinematics(hand, side, p);
      for (int f = 0; f < kFingers; ++f) lowestFollow = std::min(lowestFollow, g.fingers[f].padMm.z);
    }
  }

  const std::vector<Chord> chords = groupChords(piece, side);  // this hand's, by onset

  // Mean normalised spread of the striking fingers at each onset, from their reference spread
  // (the striking fingers' posture is only known after the wrist path; their reference is what
  // the following fingers balance against).
  {
    std::vector<IntervalConstraint> ms;
    for (const Chord& c : chords) {
      double sum = 0.0;
      int count = 0;
      for (int i : c.notes) {
        if (fing[i] == 0) continue;
        sum += normalisedSpread(hand, fing[i] - 1, hand.refPostureDeg[fing[i] - 1][0]);
        ++count;
      }
      if (count == 0) continue;
      ms.push_back({c.onsetSec, c.onsetSec, sum / count, sum / count, -1});
    }
    if (ms.empty()) ms.push_back({0.0, 0.0, 0.5, 0.5, -1});
    w.meanSpread = ContainedSpline(ms);
  }
  for (int i : notes) {
    if (fing[i] == 1) w.thumbSpans.push_back({piece.notes[i].onsetSec, piece.notes[i].offsetSec});
  }
  std::sort(w.thumbSpans.begin(), w.thumbSpans.end());
  for (const auto& [a, b] : w.thumbSpans) w.longestSpan = std::max(w.longestSpan, b - a);

  // Where keepHeld (below) reached held keys and new notes together: the wrist no higher than
  // it was found there, until the first of them ends (hi; one per keepHeld range, in time order).
  std::vector<IntervalConstraint> heldLow;
  // Front-back, strike points, then lateral, then height.
  DepthModel depth = cfg.depth;
  depth.longerHoldSec = cfg.keepLonger ? cfg.keepLongerMinSec : -1.0;
  std::vector<IntervalConstraint> depthRanges = depthConstraints(piece, fing, side, kb, depth, padForward);
  w.y = ContainedSpline(earlyRelease(depthRanges, cfg), settle);
  // Neighbouring pads held together keep at least as far apart as their knuckles (not the thumb).
  std::array<double, kFingers> fingerGap{};
  for (int f = 1; f + 1 < kFingers; ++f) fingerGap[f] = std::abs(hand.knuckleLateralMm[f] - hand.knuckleLateralMm[f + 1]);
  std::vector<StrikePoint> sp = strikePoints(piece, fing, side, kb, w.y, padForward, fingerGap);
  // While a chord is held its pads stay where they struck, so the wrist keeps near where it
  // stood then (within holdSlackMm of each pad's reach), not anywhere the keys' depth allows: a
  // finger stretched to a black key's front loses it if the wrist drifts back a few millimetres.
  if (cfg.holdSlackMm > 0.0) {
    std::vector<IntervalConstraint> tight;
    tight.reserve(depthRanges.size());
    std::size_t ci = 0;
    for (IntervalConstraint c : depthRanges) {
      if (c.t1 > c.t0) {
        while (ci + 1 < chords.size() && chords[ci].onsetSec < c.t0 - 1e-9) ++ci;
        double lo = c.lo, hi = c.hi;
        if (ci < chords.size() && std::abs(chords[ci].onsetSec - c.t0) < 1e-9) {
          // A chord's hold ends at its earliest release; a longer note's own hold goes on.
          double earliest = std::numeric_limits<double>::infinity();
          for (int i : chords[ci].notes) {
            if (fing[i] != 0) earliest = std::min(earliest, piece.notes[i].offsetSec);
          }
          const bool longer = c.note >= 0 && c.t1 > earliest + 1e-9;
          for (int i : chords[ci].notes) {
            if (fing[i] == 0 || (longer && i != c.note)) continue;
            const double at = sp[i].yMm - padForward[fing[i] - 1];
            lo = std::max(lo, at - cfg.holdSlackMm);
            hi = std::min(hi, at + cfg.holdSlackMm);
          }
        }
        if (lo <= hi) c.lo = lo, c.hi = hi;
      }
      tight.push_back(c);
    }
    depthRanges = std::move(tight);
    // A chord struck while keys of earlier chords are held on (keepHeldMinSec past its onset, by
    // fingers it does not use, within a comfortable span of its keys), whose ranges miss where
    // the wrist now holds those keys, strikes where its keys meet that instead, anywhere on
    // them: else the path would move to its fingers' ideals and take the held keys from their
    // fingers (a thumb on a white key's front under a little finger held at a black key's front).
    // (depthConstraints makes the same choice against the holds' wide ranges; only here, with the
    // strike points known, are the holds as tight as the wrist keeps them.)
    std::vector<int> chordAt(depthRanges.size(), -1);  // the chord each constraint starts at
    for (std::size_t k = 0, ci = 0; k < depthRanges.size(); ++k) {
      while (ci + 1 < chords.size() && chords[ci].onsetSec < depthRanges[k].t0 - 1e-9) ++ci;
      if (ci < chords.size() && std::abs(chords[ci].onsetSec - depthRanges[k].t0) < 1e-9) chordAt[k] = static_cast<int>(ci);
    }
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<std::size_t> holds;  // earlier chords' holds not yet over, in start order
    std::vector<int> sounding;  // struck before, not yet released
    std::size_t nextNote = 0;
    for (std::size_t k = 0; k < depthRanges.size(); ++k) {
      IntervalConstraint& c = depthRanges[k];
      if (chordAt[k] < 0) continue;
      const Chord& chord = chords[static_cast<std::size_t>(chordAt[k])];
      const double until = c.t0 + cfg.keepHeldMinSec;
      std::erase_if(holds, [&](std::size_t h) { return depthRanges[h].t1 <= until + 1e-9; });
      for (; nextNote < byOnset.size() && piece.notes[byOnset[nextNote]].onsetSec < c.t0 - 1e-9; ++nextNote) {
        sounding.push_back(byOnset[nextNote]);
      }
      std::erase_if(sounding, [&](int n) { return piece.notes[n].offsetSec <= until; });
      unsigned used = 0;
      for (int i : chord.notes) used |= 1u << fing[i];
      // Where the wrist holds the earlier keys still down then (their holds' common part).
      double keepLo = -kInf, keepHi = kInf;
      bool held = false;
      for (std::size_t h : holds) {
        const IntervalConstraint& e = depthRanges[h];
        if (e.t0 >= c.t0 - 1e-9) continue;
        bool freed = false;  // a finger of the hold strikes in this chord: its key is let go
        for (int n : chords[static_cast<std::size_t>(chordAt[h])].notes) {
          freed |= fing[n] != 0 && piece.notes[n].offsetSec >= e.t1 - 1e-6 && (used & (1u << fing[n]));
        }
        if (freed) continue;
        keepLo = std::max(keepLo, e.lo), keepHi = std::min(keepHi, e.hi), held = true;
      }
      if (c.t1 > c.t0) holds.push_back(k);
      if (!held || keepLo > keepHi || (c.lo <= keepHi && c.hi >= keepLo)) continue;
      bool comfortable = true;  // the chord's keys within a comfortable span of each held key
      for (int n : sounding) {
        if (used & (1u << fing[n])) continue;
        for (int i : chord.notes) {
          if (fing[i] == 0) continue;
          const int fa = std::min(fing[i], fing[n]) - 1, fb = std::max(fing[i], fing[n]) - 1;
          comfortable &= std::abs(kb.key(piece.notes[i].pitch).lateralMm - kb.key(piece.notes[n].pitch).lateralMm) <=
                         hand.spanComfortMm[fa][fb];
        }
      }
      if (!comfortable) continue;
      double lo = keepLo, hi = keepHi;
      for (int i : chord.notes) {
        if (fing[i] == 0) continue;
        const KeyGeometry& key = kb.key(piece.notes[i].pitch);
        const double pf = padForward[fing[i] - 1];
        lo = std::max(lo, key.depthFrontMm + kStrikeEdgeMm - pf);
        hi = std::min(hi, key.depthBackMm - kStrikeEdgeMm - pf);
      }
      if (lo <= hi) c.lo = lo, c.hi = hi;
    }
    w.y = ContainedSpline(earlyRelease(depthRanges, cfg), settle);
    sp = strikePoints(piece, fing, side, kb, w.y, padForward, fingerGap);
  }
  std::vector<double> strikeX(piece.notes.size(), 0.0);
  for (int i : notes) strikeX[i] = sp[i].xMm;
  std::vector<IntervalConstraint> lc = lateralConstraints(piece, fing, side, kb, lat, strikeX);
  {
    // Chords: the wrist range where the inverse kinematics reaches every key of the chord at
    // once (found by a search outward from the reference position, then bisection of both
    // edges), in place of the per-finger reach model, which cannot tell how far spreading one
    // finger limits the others.
    // A rolled chord is reached as one chord from its first onset, where the hand reaches all of
    // its keys together (music/piece.h: groupRolls); chord by chord the hand would move on with
    // each new key and let the first go.
    std::vector<std::vector<Chord>> rollParts = groupRolls(piece, chords, 127, fing);
    std::vector<Chord> rolls;
    rolls.reserve(rollParts.size());
    for (const std::vector<Chord>& g : rollParts) rolls.push_back(joinChords(piece, g));
    std::vector<int> chordOf(piece.notes.size(), -1);
    std::vector<char> replaced(rolls.size(), 0);
    // Per note: the roll it belongs to where the hand does not reach that roll whole (an index
    // of its first chord in `rolls`), else -1. The hand moves on through such a roll: it keeps no
    // earlier key of it held as it strikes the next (see keepHeld below).
    std::vector<int> splitRoll(piece.notes.size(), -1);
    std::vector<IntervalConstraint> xs, yawAt, forwardAt;
    // The pressed pad targets of notes ns (the first `struck` pressed pressFraction deep, the
    // rest held keys, a little deeper than holdPressFraction), the wrist height that probes
    // them, the mean wrist x of their reference postures, and their earliest release.
    struct Probe {
      std::vector<glm::dvec3> targets;
      double zProbe = std::numeric_limits<double>::infinity(), x0 = 0.0;
      double offMin = std::numeric_limits<double>::infinity();
    };
    auto probeOf = [&](const std::vector<int>& ns, std::size_t struck) {
      Probe pr;
      for (std::size_t k = 0; k < ns.size(); ++k) {
        const int i = ns[k];
        const KeyGeometry& key = kb.key(piece.notes[i].pitch);
        const double press = k < struck ? cfg.pressFraction : cfg.holdPressFraction + 0.05;
        pr.targets.emplace_back(sp[i].xMm, sp[i].yMm, key.topZMm - press * key.travelMm);
        pr.zProbe = std::min(pr.zProbe, pr.targets.back().z - refPad[fing[i] - 1].z + cfg.reachProbeDownMm);
        pr.x0 += (pr.targets.back().x - refPad[fing[i] - 1].x) / static_cast<double>(ns.size());
        pr.offMin = std::min(pr.offMin, piece.notes[i].offsetSec);
      }
      return pr;
    };
    // A strike point's depth (y) with the hand further in by `forward` mm: the thumb at its key's
    // front (a stretched thumb swings back toward the player), the other fingers deeper on their
    // keys with the wrist, short of the key's back.
    auto keyFrontMm = [&](int i) {
      const KeyGeometry& key = kb.key(piece.notes[i].pitch);
      return key.depthFrontMm + (key.black ? 4.0 : 8.0);
    };
    auto furtherInY = [&](int i, double y, double forward) {
      return fing[i] == 1 ? std::min(y, keyFrontMm(i)) : std::min(y + forward, kb.key(piece.notes[i].pitch).depthBackMm - 3.0);
    };
    for (std::size_t ci = 0; ci < rolls.size(); ++ci) {
      std::vector<int> cn;
      for (int i : rolls[ci].notes) {
        if (fing[i] != 0) cn.push_back(i);
      }
      for (int i : cn) chordOf[i] = static_cast<int>(ci);
      if (cn.size() < 2) continue;
      const double on = rolls[ci].onsetSec;
      const std::vector<int> whole = cn;
      auto [targets, zProbe, x0, offMin] = probeOf(cn, cn.size());
      HandPose p = poseAt(w, on, hand);
      double yaw = 0.0, forward = 0.0;
      double drop = 0.0;  // the wrist lower than the probe height: a wide stretch flattens the hand
      auto reaches = [&](double x) {
        p.rootMm = glm::dvec3(x, w.y.value(on) + forward, zProbe - drop);
        p.yawDeg = yaw;
        for (std::size_t k = 0; k < cn.size(); ++k) {
          if (!reachesStrike(hand, side, p, fing[cn[k]] - 1, targets[k])) return false;
        }
        return true;
      };
      // A wide chord: the thumb strikes nearer the front of its key (a stretched thumb swings
      // back toward the player), then the other fingers too, a little and then more.
      std::vector<glm::dvec3> ideal = targets;
      auto shiftTargets = [&](int variant) {
        for (std::size_t k = 0; k < cn.size(); ++k) {
          const int i = cn[k];
          double y = ideal[k].y;
          if (fing[i] != 1 && variant >= 2) y = std::max(std::min(y, keyFrontMm(i)), y - 15.0 * (variant - 1));
          else if (fing[i] == 1 || forward > 0.0) y = furtherInY(i, y, forward);
          targets[k].y = y;
        }
      };
      double xf = 0.0;
      bool found = false;
      // Wider still (an octave on black keys, or with the ring finger): the hand turns a
      // little about the vertical, so that the stretched thumb and the far finger lie along
      // the keyboard; the turn is held over the chord and eased out around it.
      // Last, the whole hand further in over the keys (an octave on black keys: the thumb at
      // its black key's front, the wrist forward, the other fingers deeper on their keys).
      constexpr double kYaws[] = {0.0, 8.0, -8.0, 16.0, -16.0};
      constexpr int kTurned = 4 * 5, kForward = 2 * 5;
      auto search = [&]() {
        for (int attempt = 0; attempt < 4 * (kTurned + kForward) && !found; ++attempt) {
          drop = 10.0 * (attempt / (kTurned + kForward));
          const int a = attempt % (kTurned + kForward);
          const bool fwd = a >= kTurned;
          const int variant = fwd ? 1 : a % 4;
          yaw = kYaws[fwd ? (a - kTurned) % 5 : a / 4];
          forward = fwd ? 20.0 * (1 + (a - kTurned) / 5) : 0.0;
          if (fwd) targets = ideal;
          if (variant == 0) targets = ideal;
          if (variant > 0) {
            const std::vector<glm::dvec3> before = targets;
            shiftTargets(variant);
            if (targets == before) continue;  // nothing to move (no thumb, keys' fronts reached)
          }
          if (const auto x = firstReaching(x0, reaches)) xf = *x, found = true;
        }
      };
      search();
      // A roll the hand does not reach as one chord: its chords one by one.
      if (!found && rollParts[ci].size() > 1) {
        const std::vector<Chord> g = std::move(rollParts[ci]);
        const auto at = static_cast<std::ptrdiff_t>(ci);
        std::vector<std::vector<Chord>> alone;
        for (const Chord& c : g) alone.push_back({c});
        rolls.erase(rolls.begin() + at);
        rolls.insert(rolls.begin() + at, g.begin(), g.end());
        rollParts.erase(rollParts.begin() + at);
        rollParts.insert(rollParts.begin() + at, alone.begin(), alone.end());
        replaced.insert(replaced.begin() + at, g.size() - 1, 0);
        for (const Chord& c : g) {
          for (int i : c.notes) splitRoll[i] = static_cast<int>(at);
        }
        --ci;  // this index again, now its first chord (unsigned: the loop's ++ci undoes a wrap at 0)
        continue;
      }
      // A chord wider than the hand: it plays as many of the notes as it reaches together, the
      // fewest left out, keeping the outer voice (the bass in the left hand, the top in the
      // right), rather than stretching toward all of them and reaching none but one.
      if (!found && whole.size() > 1 && whole.size() <= static_cast<std::size_t>(kFingers)) {
        const int n = static_cast<int>(whole.size());
        auto rank = [&](int k) { return side == Hand::Left ? n - 1 - k : k; };  // left out first: low rank
        std::vector<std::pair<std::pair<int, int>, unsigned>> masks;  // ((notes left out, rank sum), mask)
        for (unsigned m = 1; m + 1 < (1u << n); ++m) {
          int sum = 0;
          for (int k = 0; k < n; ++k) sum += (m >> k & 1u) ? rank(k) : 0;
          masks.push_back({{std::popcount(m), sum}, m});
        }
        std::sort(masks.begin(), masks.end());
        for (const auto& [key, m] : masks) {
          cn.clear();
          for (int k = 0; k < n; ++k) {
            if (!(m >> k & 1u)) cn.push_back(whole[static_cast<std::size_t>(k)]);
          }
          Probe pr = probeOf(cn, cn.size());
          targets = pr.targets;
          zProbe = pr.zProbe;
          x0 = pr.x0;
          offMin = pr.offMin;
          ideal = targets;
          search();
          if (!found) continue;
          for (int k = 0; k < n; ++k) {
            if (m >> k & 1u) {
              out.notesOfConcern.push_back(describe(piece, whole[static_cast<std::size_t>(k)]) +
                                           ": the chord is wider than the hand; it plays the other notes");
            }
          }
          break;
        }
        if (!found) cn = whole;
      }
      if (found) {
        for (std::size_t k = 0; k < cn.size(); ++k) sp[cn[k]].yMm = targets[k].y;
        if (yaw != 0.0) yawAt.push_back({on, std::max(on, offMin), yaw, yaw, cn.front()});
        if (forward != 0.0) {
          const double y = w.y.value(on) + forward;
          for (int i : cn) forwardAt.push_back({on, std::max(on, offMin), y - 0.5, y + 0.5, i});
        }
      }
      if (!found) continue;  // beyond the hand: the reach model's ranges stand, and say so
      const auto [lo, hi] = reachingRange(xf, cfg.reachInsideMm, reaches);
      replaced[ci] = 1;
      // Notes of the chord held on after its earliest release keep their own reach (where the
      // inverse kinematics reaches that key alone, as found) until their releases. Each comes
      // before the chord's range, which, starting with it, wins where they conflict; so does
      // every later constraint: a held note never keeps the hand from reaching the next notes.
      if (cfg.keepLonger) {
        for (std::size_t k = 0; k < cn.size(); ++k) {
          const double off = piece.notes[cn[k]].offsetSec;
          if (off <= offMin + cfg.keepLongerMinSec) continue;
          auto alone = [&](double x) {
            p.rootMm = glm::dvec3(x, w.y.value(on) + forward, zProbe - drop);
            p.yawDeg = yaw;
            return reachesStrike(hand, side, p, fing[cn[k]] - 1, targets[k]);
          };
          const auto [lo1, hi1] = reachingRange(xf, cfg.reachInsideMm, alone);
          xs.push_back({on, off, lo1, hi1, cn[k]});
        }
      }
      xs.push_back({on, std::max(on, offMin), lo, hi, cn.front()});
    }
    // Notes struck while others of the hand are held (other fingers, other keys, at least
    // keepHeldMinSec longer), where the ranges so far have no common part: where the inverse
    // kinematics reaches the new notes and the held keys together (level, turned 8 degrees
    // either way, then 10 and 20 mm lower, then turned 16 degrees), the wrist keeps within that
    // range until the first of them ends, turned as found, and no higher than found. The
    // per-finger reach model alone would let the held keys go. The held keys are reached at their
    // strike points, a little deeper than they may be held (holdPressFraction).
    // Where the hand reaches them together only further in over the keys (as a wide chord may,
    // above), a first pass over the ranges before the depth path is made again (probe) puts the
    // path further in there, and the new notes' strike points deeper on their keys.
    std::vector<double> forwardY(piece.notes.size(), std::numeric_limits<double>::quiet_NaN());
    auto keepHeldPass = [&](bool probe, const std::vector<IntervalConstraint>& ranges) {
      // Each chord's lateral range so far (the intersection of its constraints): where a held
      // note's range and the new chord's have a common part, the path keeps both already.
      constexpr double kInf = std::numeric_limits<double>::infinity();
      std::vector<std::pair<double, double>> noteRange(piece.notes.size(), {-kInf, kInf});
      for (const IntervalConstraint& c : ranges) {
        if (c.note < 0) continue;
        auto& r = noteRange[static_cast<std::size_t>(c.note)];
        r = {std::max(r.first, c.lo), std::min(r.second, c.hi)};
      }
      std::vector<std::pair<double, double>> chordRange(rolls.size(), {-kInf, kInf});
      for (std::size_t ci = 0; ci < rolls.size(); ++ci) {
        for (int i : rolls[ci].notes) {
          auto& r = chordRange[ci];
          r = {std::max(r.first, noteRange[i].first), std::min(r.second, noteRange[i].second)};
        }
      }
      std::vector<int> live;  // notes struck before the current chord, not yet released
      std::size_t next = 0;
      for (std::size_t ci = 0; ci < rolls.size(); ++ci) {
        const double on = rolls[ci].onsetSec;
        for (; next < byOnset.size() && piece.notes[byOnset[next]].onsetSec < on - kChordWindowSec; ++next) {
          live.push_back(byOnset[next]);
        }
        std::erase_if(live, [&](int i) { return piece.notes[i].offsetSec < on + cfg.keepHeldMinSec; });
        if (live.empty()) continue;
        std::vector<int> all;
        unsigned usedFingers = 0;
        for (int i : rolls[ci].notes) {
          if (fing[i] != 0) all.push_back(i), usedFingers |= 1u << fing[i];
        }
        if (all.empty()) continue;
        const std::size_t own = all.size();
        std::pair<double, double> common = chordRange[ci];
        // (Not the earlier keys of a roll too wide to hold whole: held while the next is struck,
        // the hand stood over them and then leapt to the last key in a frame or two; it moves on
        // through the roll instead, as a pianist's does.)
        const int rollHere = splitRoll[all.front()];
        for (int i : live) {
          if (rollHere >= 0 && splitRoll[i] == rollHere) continue;
          if (usedFingers & (1u << fing[i])) continue;
          bool samePitch = false;
          for (int j : all) samePitch |= piece.notes[j].pitch == piece.notes[i].pitch;
          if (samePitch) continue;
          usedFingers |= 1u << fing[i];
          all.push_back(i);
          if (chordOf[i] >= 0) {
            const auto& r = chordRange[static_cast<std::size_t>(chordOf[i])];
            common = {std::max(common.first, r.first), std::min(common.second, r.second)};
          }
        }
        if (all.size() == own || common.first <= common.second) continue;
        if (probe && replaced[ci]) continue;
        Probe pr;
        HandPose p = poseAt(w, on, hand);
        double drop = 0.0, forward = 0.0;
        auto reaches = [&](double x) {
          p.rootMm = glm::dvec3(x, w.y.value(on) + forward, pr.zProbe - drop);
          for (std::size_t k = 0; k < all.size(); ++k) {
            if (!reachesStrike(hand, side, p, fing[all[k]] - 1, pr.targets[k])) return false;
          }
          return true;
        };
        double xf = 0.0;
        bool found = false;
        // Level first, then turned a little about the vertical, then lower (a stretch flattens
        // the hand); then turned further, as a wide chord is (16 degrees, lowered up to 30 mm).
        // Where the hand reaches the new notes with no such pose while holding every key, it
        // lets go of the key released first, and looks again for the rest (a melody note held on
        // over the inner voices is kept where the inner voice's held key cannot be).
        constexpr double kHeldYaws[] = {0.0, 8.0, -8.0};
        constexpr double kHeldWideYawDeg = 16.0;
        while (true) {
          pr = probeOf(all, own);
          for (int attempt = 0; attempt < 9 && !found; ++attempt) {
            drop = 10.0 * (attempt / 3);
            p.yawDeg = kHeldYaws[attempt % 3];
            if (const auto x = firstReaching(pr.x0, reaches)) xf = *x, found = true;
          }
          for (int attempt = 0; attempt < 8 && !found; ++attempt) {
            drop = 10.0 * (attempt / 2);
            p.yawDeg = attempt % 2 ? -kHeldWideYawDeg : kHeldWideYawDeg;
            if (const auto x = firstReaching(pr.x0, reaches)) xf = *x, found = true;
          }
          // (Probing: further in over the keys too, the new notes deeper on their keys and the
          // thumb at its key's front, as for a wide chord; held keys where they were struck.)
          // Not for a hold shorter than kForwardMinSec: the hand would come in and go back out
          // within a blink, its fingers swinging through each other.
          constexpr double kForwardMinSec = 0.15;
          constexpr double kForwardYaws[] = {0.0, 8.0, -8.0, kHeldWideYawDeg, -kHeldWideYawDeg};
          if (probe && pr.offMin - on >= kForwardMinSec) {
            const std::vector<glm::dvec3> ideal = pr.targets;
            for (int attempt = 0; attempt < 40 && !found; ++attempt) {  // 20 and 40 mm in
              forward = 20.0 * (1 + attempt / 20);
              drop = 10.0 * (attempt / 5 % 4);
              p.yawDeg = kForwardYaws[attempt % 5];
              for (std::size_t k = 0; k < own; ++k) pr.targets[k].y = furtherInY(all[k], ideal[k].y, forward);
              if (firstReaching(pr.x0, reaches)) found = true;
            }
            if (!found) forward = 0.0, pr.targets = ideal;
          }
          if (found || all.size() <= own + 1) break;
          const auto first = std::min_element(all.begin() + static_cast<std::ptrdiff_t>(own), all.end(), [&](int i, int j) {
            return piece.notes[i].offsetSec < piece.notes[j].offsetSec;
          });
          all.erase(first);
        }
        if (!found) continue;
        if (probe) {
          if (forward == 0.0) continue;
          const double y = w.y.value(on) + forward;
          for (std::size_t k = 0; k < own; ++k) {
            forwardAt.push_back({on, std::max(on, pr.offMin), y - 0.5, y + 0.5, all[k]});
            forwardY[all[k]] = pr.targets[k].y;
          }
          continue;
        }
        const auto [lo, hi] = reachingRange(xf, cfg.reachInsideMm, reaches);
        xs.push_back({on, std::max(on, pr.offMin), lo, hi, all.front()});
        if (p.yawDeg != 0.0) yawAt.push_back({on, std::max(on, pr.offMin), p.yawDeg, p.yawDeg, all.front()});
        heldLow.push_back({on, std::max(on, pr.offMin), -std::numeric_limits<double>::infinity(), pr.zProbe - drop, all.front()});
      }
    };
    // The per-finger reach model's lateral ranges (lc) of the notes not in a chord reached whole,
    // as wrist positions, added to `to`.
    auto addLateral = [&](std::vector<IntervalConstraint>& to) {
      const double shift = refPad[2].x;
      for (IntervalConstraint c : lc) {
        if (c.note >= 0 && chordOf[c.note] >= 0 && replaced[chordOf[c.note]]) continue;
        c.lo -= shift;
        c.hi -= shift;
        to.push_back(c);
      }
    };
    if (cfg.keepHeld) {
      std::vector<IntervalConstraint> ranges = xs;
      addLateral(ranges);
      keepHeldPass(true, ranges);
    }
    // Chords played with the hand further in: the depth path passes there, and the strike
    // points and lateral ranges of the other notes follow the new path.
    if (!forwardAt.empty()) {
      std::vector<char> moved(piece.notes.size(), 0);
      for (const IntervalConstraint& c : forwardAt) moved[c.note] = 1;
      std::vector<IntervalConstraint> ys = forwardAt;
      for (const IntervalConstraint& c : depthRanges) {
        if (c.note < 0 || !moved[c.note]) ys.push_back(c);
      }
      w.y = ContainedSpline(earlyRelease(std::move(ys), cfg), settle);
      const std::vector<StrikePoint> sp2 = strikePoints(piece, fing, side, kb, w.y, padForward, fingerGap);
      for (int i : notes) {
        if (chordOf[i] < 0 || !replaced[chordOf[i]]) sp[i] = sp2[i];
        if (!std::isnan(forwardY[i])) sp[i].yMm = forwardY[i];
        strikeX[i] = sp[i].xMm;
      }
      lc = lateralConstraints(piece, fing, side, kb, lat, strikeX);
    }
    addLateral(xs);
    if (cfg.keepHeld) keepHeldPass(false, xs);
    w.x = ContainedSpline(earlyRelease(std::move(xs), cfg, cfg.leapComfortMmPerSec), settle);
    // The hand faces the keyboard square (within yawFreeDeg) at every other chord and note.
    if (!yawAt.empty()) {
      std::vector<char> turned(rolls.size(), 0);
      for (const IntervalConstraint& c : yawAt) turned[chordOf[c.note]] = 1;
      for (std::size_t ci = 0; ci < rolls.size(); ++ci) {
        if (!turned[ci]) yawAt.push_back({rolls[ci].onsetSec, rolls[ci].onsetSec, -cfg.yawFreeDeg, cfg.yawFreeDeg, -1});
      }
      // A turn sets off with the wrist's move toward it, not before (at most kTurnMinSec before
      // the chord it serves): where the wrist stays over held keys until shortly before the
      // chord, a hand turned early over them would take them from their fingers.
      constexpr double kTurnMinSec = 0.03;
      std::vector<IntervalConstraint> byStart = yawAt;
      std::stable_sort(byStart.begin(), byStart.end(),
                       [](const IntervalConstraint& a, const IntervalConstraint& b) { return a.t0 < b.t0; });
      const std::vector<double>& knots = w.x.knotTimes();
      for (std::size_t k = 1; k < byStart.size(); ++k) {
        const IntervalConstraint& c = byStart[k];
        const IntervalConstraint& before = byStart[k - 1];
        if (c.note < 0) continue;  // facing square: no turn to time
        const auto it = std::lower_bound(knots.begin(), knots.end(), c.t0 - 1e-9);
        if (it == knots.begin()) continue;
        const double departs = std::min(*std::prev(it), c.t0 - kTurnMinSec);
        if (departs > before.t1 + 1e-6) yawAt.push_back({departs, departs, before.lo, before.hi, -1});
      }
      w.yaw = ContainedSpline(earlyRelease(std::move(yawAt), cfg), SettleOptions{cfg.settleSec, cfg.yawSettleDegPerSec});
    }
  }

  // Where note i's pad presses its key: its strike point, pressFraction of the travel down.
  auto pressedTarget = [&](int i) {
    const KeyGeometry& k = kb.key(piece.notes[i].pitch);
    return glm::dvec3(sp[i].xMm, sp[i].yMm, k.topZMm - cfg.pressFraction * k.travelMm);
  };

  // Height: low enough that each striking finger reaches its pressed key from where the wrist
  // stands at the onset (the highest such wrist, found by bisection on the inverse kinematics),
  // and high enough that the following pads clear the key tops under them (the black tops where
  // those pads lie over the black keys' length). Reaching wins where both cannot hold.
  {
    std::vector<IntervalConstraint> zs;
    const KeyboardConfig& kc = kb.config();
    std::vector<double> highOf(piece.notes.size(), 0.0), lowOf(piece.notes.size(), 0.0);
    for (int i : notes) {
      const Note& n = piece.notes[i];
      const int f = fing[i] - 1;
      const KeyGeometry& key = kb.key(n.pitch);
      const glm::dvec3 target = pressedTarget(i);
      HandPose p;
      p.rootMm = glm::dvec3(w.x.value(n.onsetSec), w.y.value(n.onsetSec), 0.0);
      p.rollDeg = -w.roll(n.onsetSec);
      p.yawDeg = w.yaw.value(n.onsetSec);
      // The strike point may move a little across its key (the stroke moves it where it must):
      // a finger a hair outside its sideways range does not make the whole hand drop.
      const LateralRange across = strikableWidthAt(key, target.y, kc.whiteKeyPitchMm);
      auto reaches = [&](double z) {
        p.rootMm.z = z;
        for (double dx : {0.0, -2.5, 2.5, -5.0, 5.0}) {
          const double x = target.x + dx;
          if (dx != 0.0 && (x < across.loMm + kStrikeEdgeMm || x > across.hiMm - kStrikeEdgeMm)) continue;
          if (reachesStrike(hand, side, p, f, glm::dvec3(x, target.y, target.z))) return true;
        }
        return false;
      };
      double lo = target.z - refPad[f].z - 40.0, hi = target.z - refPad[f].z + 80.0;
      double high;
      if (!reaches(lo)) {
        high = target.z - refPad[f].z;  // out of reach anyway: the reference height
      } else {
        for (int it = 0; it < 8; ++it) {  // to 120 mm / 2^8 = 0.5 mm; lo stays a height that reaches
          const double mid = 0.5 * (lo + hi);
          (reaches(mid) ? lo : hi) = mid;
        }
        high = lo - cfg.reachMarginMm;
      }
      bool overBlack = false;
      for (int g = 0; g < kFingers; ++g) {
        if (g != f && sp[i].yMm + refPad[g].y - refPad[f].y >= kc.blackFrontMm) overBlack = true;
      }
      const double low = (overBlack ? kc.blackHeightMm : 0.0) + cfg.clearanceMm - lowestFollow;
      highOf[i] = high;
      lowOf[i] = low;

    }
    std::size_t heldFrom = 0;
    // A chord's notes share one range: the lowest of their highs, the highest of their lows. It
    // holds until the next chord: the height a stretched chord needs (a low, flat hand) is not
    // kept over the notes played while it is held; the held keys stay down while they reach.
    for (std::size_t ci = 0; ci < chords.size(); ++ci) {
      const Chord& c = chords[ci];
      const double nextOn = ci + 1 < chords.size() ? chords[ci + 1].onsetSec : std::numeric_limits<double>::infinity();
      double high = std::numeric_limits<double>::infinity(), low = -high, t1 = c.onsetSec;
      int first = -1;
      for (int i : c.notes) {
        if (fing[i] == 0) continue;
        high = std::min(high, highOf[i]);
        low = std::max(low, lowOf[i]);
        t1 = std::max(t1, piece.notes[i].offsetSec);
        if (first < 0) first = i;
      }
      if (first < 0) continue;
      double shortest = t1;
      for (int i : c.notes) {
        if (fing[i] != 0) shortest = std::min(shortest, piece.notes[i].offsetSec);
      }
      shortest = std::min(shortest, nextOn);
      // Held keys reached with the new notes (keepHeld): no higher than found there, where the
      // following pads still clear the keys (their holds start in time order, as the chords).
      while (heldFrom < heldLow.size() && heldLow[heldFrom].t1 < c.onsetSec - 1e-9) ++heldFrom;
      double cap = high;
      for (std::size_t h = heldFrom; h < heldLow.size() && heldLow[h].t0 <= c.onsetSec + 1e-9; ++h) {
        if (c.onsetSec <= heldLow[h].t1 + 1e-9) cap = std::min(cap, heldLow[h].hi);
      }
      const double lo = std::min(low, high) - cfg.heightGiveMm;
      if (cap >= lo) high = cap;
      zs.push_back({c.onsetSec, std::max(c.onsetSec, shortest), lo, high, first});
    }
    if (zs.empty()) zs.push_back({0.0, 0.0, 0.0, 0.0, -1});
    w.z = ContainedSpline(earlyRelease(std::move(zs), cfg));
  }

  // --- finger strokes ---
  std::array<std::vector<int>, kFingers> byFinger;
  for (int i : notes) byFinger[fing[i] - 1].push_back(i);
  std::array<std::vector<Stroke>, kFingers> strokes;
  std::array<std::vector<OwnKey>, kFingers> ownKeys;  // the keys each finger's strokes are for
  // Times in seconds, not frames: the motion is the same curve at every frame rate.
  const double minPress = cfg.minPressSec;
  for (std::vector<int>& list : byFinger) {
    std::stable_sort(list.begin(), list.end(), [&](int a, int b) {
      return piece.notes[a].onsetSec < piece.notes[b].onsetSec;
    });
  }
  // (The thumb last: it may let go with the other keys of its chord, see thumbWithChordMps.)
  std::vector<double> takenAt(piece.notes.size(), std::numeric_limits<double>::infinity());  // let go early, by the hand
  std::vector<int> chordIndex(piece.notes.size(), -1);
  for (std::size_t ci = 0; ci < chords.size(); ++ci) {
    for (int i : chords[ci].notes) chordIndex[i] = static_cast<int>(ci);
  }
  for (const int f : {1, 2, 3, 4, 0}) {
    std::vector<int>& list = byFinger[f];
    double freeFrom = -std::numeric_limits<double>::infinity();
    // Notes of one finger close together (less than a release and a lead apart) share one
    // stroke: the finger goes from over one key to over the next without returning to its
    // following posture in between.
    Stroke s;
    bool chained = false;
    int prevPitch = -1;    // the last note's key and release (for a key struck again)
    double prevOff = 0.0;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const int i = list[k];
      const Note& n = piece.notes[i];
      const KeyGeometry& key = kb.key(n.pitch);
      const double on = n.onsetSec;
      double off = std::max(n.offsetSec, on + minPress);
      // The first frame at or after the onset (frames on the grid k / fps).
      const double firstFrame = std::ceil(on * cfg.fps - 1e-9) / cfg.fps;
      // Every strike holds its key into that frame (a note no frame shows pressed is not seen
      // played, at any frame rate): no release rule lets go before this.
      const double shownUntil = firstFrame + 0.5 * cfg.keyDownSec + 0.005;
      const double nextOn = k + 1 < list.size() ? piece.notes[list[k + 1]].onsetSec
                                                : std::numeric_limits<double>::infinity();
      // The same finger plays again: release in time to come back up over the key.
      // (And one going on to another key lets go early enough to get there: its pad moves, in the
      // hand's frame, at most fingerTravelMmPerSec; else a thumb held to the last moment would
      // leap 100 mm across under the hand in a frame.)
      if (nextOn < std::numeric_limits<double>::infinity()) {
        const double liftAt = nextOn - cfg.repeatLiftSec;
        const glm::dvec3 from = pressedTarget(i), to = pressedTarget(list[k + 1]);
        const double dx = (to.x - w.x.value(nextOn)) - (from.x - w.x.value(liftAt));
        const double dy = (to.y - w.y.value(nextOn)) - (from.y - w.y.value(liftAt));
        const double by = std::max(cfg.repeatLiftSec, std::hypot(dx, dy) / cfg.fingerTravelMmPerSec);
        // (Not before shownUntil, unless the same finger strikes again sooner.)
        const double shown = std::min(nextOn - cfg.repeatLiftSec, shownUntil);
        off = std::min(off, std::max({on + minPress, nextOn - by, shown}));
      }
      // Legato into a neighbouring finger: where the two fingers, this one still down and the
      // neighbour pressing its key, would touch, this one lets go before the neighbour comes
      // down (legatoLiftSec before its onset), as a pianist lifts a finger out of the way. The
      // thumb and any finger are neighbours: a finger crossing over the thumb comes down beside
      // it, and the thumb passing under a finger comes up beside it (or onto its key).
      for (int g = 0; g < kFingers; ++g) {
        if (g == f || (f != 0 && g != 0 && std::abs(g - f) != 1)) continue;
        const std::vector<int>& other = byFinger[g];
        auto it = std::upper_bound(other.begin(), other.end(), on,
                                   [&](double x, int j) { return x < piece.notes[j].onsetSec; });
        // (Also a neighbour that presses just after this note ends, within the longer of the two
        // lifts, legatoLiftSec and crossingLiftSec: the finger is still near its key then, on its
        // way up.)
        for (; it != other.end() && piece.notes[*it].onsetSec < off + std::max(cfg.legatoLiftSec, cfg.crossingLiftSec); ++it) {
          const double onJ = piece.notes[*it].onsetSec;
          const HandPose q = poseAt(w, onJ, hand);
          // Whether the two fingers, their pads at these points (from where the hand is at the
          // neighbour's onset), come closer than legatoGapMm. (Where a finger does not reach
          // its key there, its nearest posture: a hold slides or lets go later, and a strike
          // moves on its key, near where that posture is.)
          auto touch = [&](const glm::dvec3& atF, const glm::dvec3& atG) {
            HandPose r = q;
            r.jointDeg[f] = solveStrike(hand, side, q, f, atF).jointDeg;
            r.jointDeg[g] = solveStrike(hand, side, q, g, atG).jointDeg;
            const HandGeometry gr = forwardKinematics(hand, side, r);
            return capsuleGap(gr.fingers[f], gr.fingers[g], cfg.legatoGapMm) < cfg.legatoGapMm;
          };
          const glm::dvec3 downF = pressedTarget(i), downG = pressedTarget(*it);
          const glm::dvec3 topF(downF.x, downF.y, key.topZMm + 0.3);
          const glm::dvec3 topG(downG.x, downG.y, kb.key(piece.notes[*it].pitch).topZMm + 0.3);
          // Touching with both keys down, or as the neighbour comes down onto its key: this one
          // lets go legatoLiftSec before. Clear then, but touching on the way up (a finger curls
          // as it lifts, and one turned toward its neighbour swings into it): its key is up by
          // the time the neighbour's goes down.
          // (Where the two cross, a finger coming down over the held thumb or the thumb passing
          // under the held finger, they pass within a few millimetres of each other on the way,
          // wherever they end: this one always lets go crossingLiftSec before.)
          const double towardThumb = (downG.x - downF.x) * (side == Hand::Right ? -1.0 : 1.0);
          const bool crossing = (f == 0 && towardThumb > 0.0) || (g == 0 && towardThumb < 0.0);
          double liftBy = crossing ? cfg.crossingLiftSec : cfg.legatoLiftSec;
          if (!crossing && !touch(downF, downG) && !touch(downF, topG)) {
            if (!touch(topF, downG)) continue;
            liftBy = cfg.keyDownSec;
          }
          off = std::max(on + minPress, std::min(off, onJ - liftBy));
          break;
        }
      }
      // While the key is held the hand may move on (toward the next notes): the pad keeps the
      // key at the strike point while it reaches it, else slides to the nearest point of the
      // key's surface it reaches (pressed at least holdPressFraction); where it reaches none the
      // key is let go at the last moment it still held it, as a pianist does (the pedal or the
      // ear holds the sound) rather than dragging a pressed pad onto other keys.
      auto solveAt = [&](double t, const glm::dvec3& target, double& err) {
        const HandPose p = poseAt(w, t, hand);
        const StrikeIk ik = solveStrike(hand, side, p, f, target);
        err = ik.errorMm;
        Keyframe kf;
        kf.t = t;
        for (int j = 0; j < kJoints; ++j) kf.offset[j] = ik.jointDeg[j] - p.jointDeg[f][j];
        return kf;
      };
      glm::dvec3 pressed = pressedTarget(i);
      // A strike point out of reach from where the hand is: another point of the key that the
      // finger reaches, pressed at least strikePressFraction; else the note is struck as well as
      // it can be (the check reports it) and let go at once rather than held in a wrong place.
      bool reachedOn = reachesStrike(hand, side, poseAt(w, on, hand), f, pressed);
      if (!reachedOn) {
        if (const auto other = holdPoint(hand, side, poseAt(w, on, hand), f, key, pressed, kb.config(), cfg,
                                         cfg.strikePressFraction, cfg.strikeMoveTries)) {
          pressed = *other;
          reachedOn = true;
        }
      }
      // (Held into the first frame after the onset all the same, as every strike is.)
      if (!reachedOn) off = std::max(on + minPress, std::min(off, std::max(on + 2 * minPress, shownUntil)));
      bool letGoEarly = false;  // the hand moved on and took the key from the finger
      bool flown = false;       // ... a thumb, as the hand flew across the keys (thumbLetGoMps)
      std::vector<std::pair<double, glm::dvec3>> holdAt;  // (from time, target), in time order
      holdAt.push_back({on, pressed});
      // The held posture is solved again every holdStepSec, and sooner where the wrist has moved
      // holdMoveMm since the last solution; these solutions are the stroke's hold keyframes.
      std::vector<Keyframe> holdKeys;
      {
        auto wristAt = [&](double t) { return glm::dvec3(w.x.value(t), w.y.value(t), w.z.value(t)); };
        auto holds = [&](double t, const glm::dvec3& target) {
          return holdsRoomily(hand, side, poseAt(w, t, hand), f, target);
        };
        double lastT = on;
        glm::dvec3 last = wristAt(on);
        double quietT = on;  // the last check skipped: the wrist had hardly moved since lastT
        // The key let go at time `at` (not before minPressSec after the strike, nor before the
        // first frame from the onset shows it down, as above).
        auto letGo = [&](double at) {
          const double letGoAt = std::max({on + minPress, shownUntil, at});
          if (letGoAt < off) {
            off = letGoAt;
            letGoEarly = true;
            ++out.heldReleasedEarly;
          }
        };
        // A thumb lets go with the first other key of its chord (released with it as written) that
        // the hand took, where the hand then moves toward the thumb's side (thumbWithChordMps).
        if (f == 0 && chordIndex[i] >= 0) {
          double taken = std::numeric_limits<double>::infinity();
          for (int j : chords[static_cast<std::size_t>(chordIndex[i])].notes) {
            if (j != i && std::abs(piece.notes[j].offsetSec - n.offsetSec) <= 0.01) taken = std::min(taken, takenAt[j]);
          }
          const double toThumb = side == Hand::Right ? -1.0 : 1.0;
          if (taken < off && w.x.slope(taken) * toThumb > 1000.0 * cfg.thumbWithChordMps) letGo(taken);
        }
        // The last check is at the end of the hold, the last moment the key is pressed (the hand
        // often sets off in its last moments).
        const double holdEnd = off - 0.5 * cfg.keyDownSec;
        // Checked every 10 ms, and as often as every 4 ms where the wrist moves fast (a hold
        // keyframe every holdMoveMm of wrist travel keeps the pad on its key in between).
        for (double step = on; reachedOn;) {
          const double speed = glm::length(glm::dvec3(w.x.slope(step), w.y.slope(step), w.z.slope(step)));
          step += std::clamp(cfg.holdMoveMm / std::max(speed, 1e-9), 0.004, 0.01);
          if (step >= holdEnd + 0.01 - 1e-9) break;
          const double t = std::min(step, holdEnd);
          const bool endCheck = t >= holdEnd - 1e-9;
          const glm::dvec3 now = wristAt(t);
          // (Twice as often just after the strike, within twice minPressSec, where the key is
          // to be fully down: the pad sags between keyframes as the wrist moves on.)
          const double moveMm = t < on + 2 * minPress ? 0.5 * cfg.holdMoveMm : cfg.holdMoveMm;
          if (!endCheck && t - lastT < cfg.holdStepSec && glm::length(now - last) < moveMm) {
            quietT = t;
            continue;
          }
          // Where the wrist sets off after a quiet while, the posture at the last quiet check is a
          // hold keyframe too: else the joints would ease toward the posture for the moved wrist
          // all that while, the wrist still, and carry the pad off its key before the hand moves.
          if (quietT > lastT + 0.004 && t - quietT >= 0.004) {
            double e = 0.0;
            holdKeys.push_back(solveAt(quietT, holdAt.back().second, e));
            lastT = quietT;
            last = wristAt(quietT);
          }
          if (endCheck && t - lastT < 0.002) break;
          // A thumb lets its key go where the hand sets off across the keys faster than
          // thumbLetGoMps (after its first moments): the hand is on its way elsewhere, and the
          // thumb held on would be dragged under the hand or out through the index finger.
          // The moment is found to a millisecond.
          const double flying = 1000.0 * cfg.thumbLetGoMps;
          if (f == 0 && t > on + 2 * minPress && std::abs(w.x.slope(t)) > flying) {
            double lo = lastT, hi = t;
            while (hi - lo > 0.001) {
              const double mid = 0.5 * (lo + hi);
              (std::abs(w.x.slope(mid)) > flying ? hi : lo) = mid;
            }
            letGo(lo);
            flown = letGoEarly;
            break;
          }
          const glm::dvec3 cur = holdAt.back().second;
          const HandPose pt = poseAt(w, t, hand);
          const StrikeIk ik = solveStrikeIfReached(hand, side, pt, f, cur);
          Keyframe kf;
          kf.t = t;
          for (int j = 0; j < kJoints; ++j) kf.offset[j] = ik.jointDeg[j] - pt.jointDeg[f][j];
          HandPose held = pt;
          held.jointDeg[f] = ik.jointDeg;
          if (ik.reached && leavesRoom(hand, side, held, f)) {
            holdKeys.push_back(kf);
            lastT = t;
            last = now;
            continue;
          }
          // The first moment it no longer holds, to a few milliseconds.
          double lo = lastT, hi = t;
          while (hi - lo > 0.004) {
            const double mid = 0.5 * (lo + hi);
            (holds(mid, cur) ? lo : hi) = mid;
          }
          // Just after the strike (within twice minPressSec) the key stays fully down where the
          // pad can keep it so by sliding on it, and where it struck until the last moment it
          // still reaches there: only then does it go shallower.
          const bool justStruck = hi <= on + 2 * minPress;
          const HandPose atHi = poseAt(w, hi, hand);
          auto slideTo = [&](double shallowest) {
            return holdPoint(hand, side, atHi, f, key, cur, kb.config(), cfg, shallowest, cfg.holdSlideTries, true);
          };
          std::optional<glm::dvec3> slid;
          if (justStruck) slid = slideTo(cfg.pressFraction);
          if (!slid) slid = slideTo(cfg.holdPressFraction);
          if (slid) {
            double e = 0.0;
            if (justStruck && lo > lastT + 1e-6) holdKeys.push_back(solveAt(lo, cur, e));
            holdAt.push_back({hi, *slid});
            holdKeys.push_back(solveAt(hi, *slid, e));
            lastT = hi;
            last = wristAt(hi);
            continue;
          }
          letGo(lo);
          break;
        }
      }
      auto heldTarget = [&](double t) {
        auto it = std::upper_bound(holdAt.begin(), holdAt.end(), t,
                                   [](double x, const auto& h) { return x < h.first; });
        return it == holdAt.begin() ? pressed : std::prev(it)->second;
      };
      const bool chainNext = nextOn - off < cfg.releaseSec + cfg.leadSec;
      const double start = chained ? s.keys.back().t : std::max(on - cfg.leadSec, freeFrom);
      const double approach = on - std::min(0.03, std::max(0.0, on - start) * 0.4);
      // Back in the following posture after the release (or on to the next note of the stroke).
      const double end = chainNext ? nextOn : off + cfg.releaseSec;
      // (Sooner where the hand moved on and took the key from the finger: it would carry the pad
      // low across the next keys.)
      const double lift = off + std::min(letGoEarly ? cfg.letGoLiftSec : 0.03, (end - off) * 0.4);
      // Over the key, clear of the black keys' tops where the strike point lies among them, so
      // that a pad coming down between two black keys does not dip into one on its way.
      auto over = [&](const glm::dvec3& at, double liftMm) {
        const bool amongBlacks = at.y >= kb.config().blackFrontMm - 10.0;
        return glm::dvec3(at.x, at.y, std::max(key.topZMm, amongBlacks ? kb.config().blackHeightMm : 0.0) + liftMm);
      };
      // A key struck again by the same finger soon after its release: the pad rises only as far
      // as the time between allows (repeatHopMmPerSec), straight up and down over its own key,
      // not to strikeLiftMm over the black tops: a quick repeat is a small hop, not a flick.
      auto hopMm = [&](double gapSec) {
        return std::min(cfg.strikeLiftMm, std::max(cfg.repeatHopMinMm, cfg.repeatHopMmPerSec * gapSec));
      };
      auto overOwn = [&](const glm::dvec3& at, double gapSec) {
        const double h = hopMm(gapSec);
        return h >= cfg.strikeLiftMm ? over(at, h) : glm::dvec3(at.x, at.y, key.topZMm + h);
      };
      const bool repeatFromPrev = chained && prevPitch == n.pitch;
      const glm::dvec3 above = repeatFromPrev ? overOwn(pressed, on - prevOff) : over(pressed, cfg.strikeLiftMm);
      const bool repeatNext = chainNext && piece.notes[list[k + 1]].pitch == n.pitch;  // (chainNext: a next note)

      const auto& solve = solveAt;
      if (!chained) {
        s = Stroke{};
        Keyframe k0;
        k0.t = start;
        s.keys.push_back(k0);
      }
      double err = 0.0, errOn = 0.0;
      // Keyframes keep at least kMinGapSec apart (a faster change is no motion a hand makes, and
      // no frame rate would show it): an optional one too near the last is left out; the pressed
      // one at the onset replaces an optional one before it.
      constexpr double kMinGapSec = 0.004;
      auto push = [&](const Keyframe& kf, bool required) {
        // (To a nanosecond: the touch and the release are keyDownSec = kMinGapSec from the
        // onset and the offset, and must not be lost to rounding.)
        while (required && s.keys.size() > 1 && kf.t - s.keys.back().t < kMinGapSec - 1e-9) s.keys.pop_back();
        if (!required && kf.t - s.keys.back().t < kMinGapSec - 1e-9) return;
        s.keys.push_back(kf);
      };
      // Between two keyframes the joints ease from one posture to the other, and the pad's path
      // bows (a finger curling as it lifts draws its pad back): over a white key's front part it
      // can pass below the top of the black key behind, or of another neighbour, as the hand
      // moves on. So can a pad that comes to the edge of its own key below the black tops: the
      // lift that clears a pad off its key straightens the knuckle, drawing it back too. Where
      // either would happen, the pad goes up or down over its own point to just above the black
      // tops first (a keyframe half way between).
      auto dipsIntoNeighbour = [&](const Keyframe& a, const Keyframe& b) {
        for (const double u : {0.25, 0.5, 0.75}) {
          const double t = a.t + u * (b.t - a.t);
          HandPose q = poseAt(w, t, hand);
          for (int j = 0; j < kJoints; ++j) q.jointDeg[f][j] += a.offset[j] + (b.offset[j] - a.offset[j]) * ease(u);
          const glm::dvec3 pad = padPosition(hand, side, q, f);
          const int k = keyUnder(kb, pad.x, pad.y);
          if (k >= 0 && k != n.pitch && pad.z < kb.key(k).topZMm + cfg.clearanceMm) return true;
          if (pad.z < kb.config().blackHeightMm + cfg.clearanceMm && outsideKeyMm(kb, key, pad) > -cfg.offKeyInsideMm) return true;
        }
        return false;
      };
      auto clearOfNeighbours = [&](const glm::dvec3& at) {
        return glm::dvec3(at.x, at.y, kb.config().blackHeightMm + cfg.clearanceMm);
      };
      auto pushClear = [&](const Keyframe& kf, const glm::dvec3& at) {
        if (kf.t - s.keys.back().t < 2 * kMinGapSec || !dipsIntoNeighbour(s.keys.back(), kf)) return;
        push(solve(0.5 * (s.keys.back().t + kf.t), clearOfNeighbours(at), err), false);
      };
      if (approach > start + 1e-9 && approach < on - 1e-9) {
        // Where the finger does not reach the point over its key yet (the hand still on its way,
        // as a thumb passing under the hand is before the hand has moved), it takes its striking
        // shape over the point the hand will carry to the key instead, if that comes nearer:
        // reaching across under the hand toward the key itself, it swings up high.
        Keyframe kApproach = solve(approach, above, err);
        if (err > cfg.approachShortMm) {
          const glm::dvec3 move(w.x.value(on) - w.x.value(approach), w.y.value(on) - w.y.value(approach), 0.0);
          double carriedErr = 0.0;
          const glm::dvec3 carriedTo = pressed - move;
          const Keyframe carried = solve(approach, glm::dvec3(carriedTo.x, carriedTo.y, above.z), carriedErr);
          if (carriedErr < err) {
            kApproach = carried;
            err = carriedErr;
          }
        }
        push(kApproach, false);
      }
      // The pad meets the key top just before the onset and presses it down quickly, as a key
      // goes down in the last few milliseconds before it sounds.
      const glm::dvec3 touch(pressed.x, pressed.y, key.topZMm + 0.3);
      const double touchOn = on - std::min(cfg.keyDownSec, 0.3 * (on - std::max(start, approach)));
      if (touchOn > start + 1e-9 && touchOn < on - 1e-9) {
        const Keyframe kTouch = solve(touchOn, touch, err);
        pushClear(kTouch, pressed);
        push(kTouch, false);
      }
      push(solve(on, pressed, errOn), true);
      // The first frame after the onset shows the key as pressed as the strike left it (at any
      // frame rate: between keyframes the pad sags a little as the wrist moves, and a frame up to
      // 1/fps after the strike could show it less than pressed): a hold keyframe there too.
      // Pressed until just before the release, and at the key top at the release.
      // (The key passes half its travel on the way up at the offset itself.)
      const double pressedUntil = std::max(on + 0.5 * (off - on), off - 0.5 * cfg.keyDownSec);
      if (reachedOn) {
        const bool near = std::any_of(holdKeys.begin(), holdKeys.end(),
                                      [&](const Keyframe& h) { return std::abs(h.t - firstFrame) < kMinGapSec; });
        if (!near && firstFrame > on + kMinGapSec && firstFrame < pressedUntil - 0.001) {
          double e = 0.0;
          const Keyframe kf = solve(firstFrame, heldTarget(firstFrame), e);
          const auto at = std::upper_bound(holdKeys.begin(), holdKeys.end(), kf.t,
                                           [](double t, const Keyframe& h) { return t < h.t; });
          holdKeys.insert(at, kf);
        }
      }
      for (const Keyframe& kf : holdKeys) push(kf, false);
      const double upAt = std::min(off + 0.5 * cfg.keyDownSec, 0.5 * (off + lift));
      const glm::dvec3 lastHeld = heldTarget(pressedUntil);
      if (pressedUntil > s.keys.back().t + 1e-9) push(solve(pressedUntil, lastHeld, err), false);
      const glm::dvec3 letGo(lastHeld.x, lastHeld.y, key.topZMm + 0.3);
      if (upAt > s.keys.back().t + 1e-9 && upAt < lift - 1e-9) push(solve(upAt, letGo, err), false);
      // A thumb that another finger has crossed over (that finger's key lies on the thumb's side
      // of the thumb's key, and is down as the thumb lets go its own, held to within
      // passUnderLetGoSec of its end) goes back under it: it rises only to just above the key
      // tops, slides along the white keys' front toward its place, under the crossing finger's
      // middle joint, and only then comes up into its following posture (or goes on to its next
      // note at once, where that lies beyond the crossing finger on the thumb's side: it passes
      // under the finger to get there). Lifted over its key as usual, it would swing back
      // through the crossing finger. (A thumb the hand took off its key well before the end is
      // already up, and does not dive back down.)
      std::optional<glm::dvec3> passUnder;  // where the thumb glides to, past the crossing finger
      if (f == 0 && reachedOn && !(letGoEarly && n.offsetSec - off > cfg.passUnderLetGoSec)) {
        const double toThumb = side == Hand::Right ? -1.0 : 1.0;
        std::optional<glm::dvec3> crossing;  // the crossing finger's strike point furthest toward the thumb
        for (int g = 1; g < kFingers; ++g) {
          for (int j : byFinger[g]) {
            const Note& nj = piece.notes[j];
            if (nj.onsetSec > lift) break;
            if (nj.offsetSec < off) continue;
            const glm::dvec3 at = pressedTarget(j);
            if ((at.x - lastHeld.x) * toThumb < cfg.passUnderMinMm) continue;
            if (!crossing || (at.x - crossing->x) * toThumb > 0.0) crossing = at;
          }
        }
        // (A thumb going on to its next note at once glides only where that note lies beyond
        // the crossing finger on the thumb's side: it passes under the finger to get there.)
        if (crossing && chainNext && (pressedTarget(list[k + 1]).x - crossing->x) * toThumb < cfg.passUnderMinMm) crossing.reset();
        if (crossing) {
          const double glideZ = cfg.clearanceMm + 1.5;  // above the white tops (z = 0)
          const double glideY = std::min({lastHeld.y, crossing->y - cfg.passUnderBehindMm, kb.config().blackFrontMm - 15.0});
          passUnder = glm::dvec3(crossing->x + toThumb * cfg.passUnderPastMm, glideY, glideZ);
        }
      }
      if (passUnder) {
        // (Up to just before its next key's press where it goes on to one at once.)
        s.glides.push_back({off, chainNext ? std::max(off, end - cfg.collisionFreeSec) : end});
        const glm::dvec3 low(lastHeld.x, passUnder->y, passUnder->z);
        if (lift > off + 1e-9 && lift < end - 1e-9) push(solve(lift, low, err), false);
        const double glideAt = lift + 0.5 * (end - lift);
        if (glideAt > s.keys.back().t + 1e-9 && glideAt < end - 1e-9) push(solve(glideAt, *passUnder, err), false);
      } else if (lift > off + 1e-9 && lift < end - 1e-9) {
        // (A thumb the flying hand took off its key lifts where the hand carries it, not over the
        // key left behind: over that key, it would reach in under the palm toward the fingers
        // and then swing back out through them, or fly up over them.)
        glm::dvec3 liftFrom = lastHeld;
        if (f == 0 && flown) {
          liftFrom.x += w.x.value(lift) - w.x.value(off);
          liftFrom.y += w.y.value(lift) - w.y.value(off);
        }
        const Keyframe kLift = solve(lift, repeatNext ? overOwn(liftFrom, nextOn - off) : over(liftFrom, cfg.strikeLiftMm), err);
        pushClear(kLift, lastHeld);
        push(kLift, false);
      }
      // A key the finger does not reach is not held down: the finger comes as near as it can, and
      // keeps clear of the other keys on its way (the check reports the note).
      bool pressesOwn = reachedOn;
      if (!pressesOwn) {  // near enough that the pad is on its key, pressed, all the same?
        HandPose q = poseAt(w, on, hand);
        q.jointDeg[f] = solveStrike(hand, side, q, f, pressed).jointDeg;
        const glm::dvec3 pad = padPosition(hand, side, q, f);
        pressesOwn = keyUnder(kb, pad.x, pad.y) == n.pitch && key.topZMm - pad.z >= 0.8 * key.travelMm;
      }
      const double downFrom = std::min(touchOn, on);
      if (pressesOwn) s.down.push_back({downFrom, off});
      // (From the touch at the latest: a stroke chained on from the same key struck again
      // starts after that.)
      ownKeys[f].push_back({std::min(start, downFrom), std::max(end, off), n.pitch});
      chained = chainNext;
      if (letGoEarly) takenAt[i] = off;
      prevPitch = n.pitch;
      prevOff = off;
      if (!chained) {
        Keyframe k1;
        k1.t = std::max(end, s.keys.back().t + kMinGapSec);
        s.keys.push_back(k1);
        freeFrom = k1.t;
        strokes[f].push_back(std::move(s));
      }

      NoteStrike& ns = out.strikes[i];
      ns.planned = true;
      ns.finger = f + 1;
      ns.targetMm = pressed;
      ns.ikErrorMm = errOn;
      if (errOn > 0.1) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      ": finger %d cannot reach the key from where the hand is (%.1f mm short of the "
                      "strike point %.1f, %.1f, %.1f mm; wrist at %.1f, %.1f, %.1f mm)",
                      f + 1, errOn, pressed.x, pressed.y, pressed.z, w.x.value(on), w.y.value(on),
                      w.z.value(on));
        out.notesOfConcern.push_back(describe(piece, i) + buf);
      }
    }
  }

  for (std::vector<OwnKey>& v : ownKeys) {
    std::stable_sort(v.begin(), v.end(), [](const OwnKey& a, const OwnKey& b) { return a.t0 < b.t0; });
  }
  // --- frames ---
  const double blackFront = kb.config().blackFrontMm, blackHeight = kb.config().blackHeightMm;
  // Pad height gained per radian of knuckle extension, per finger: 60 % of the pad's horizontal
  // distance from the knuckle (the thumb: from its base) in the reference posture, so that one
  // step lifts at least as much as needed, for any size of hand.
  std::array<double, kFingers> liftLeverMm{};
  {
    HandPose ref;
    ref.jointDeg = hand.refPostureDeg;
    const HandGeometry g = forwardKinematics(hand, side, ref);
    for (int f = 0; f < kFingers; ++f) {
      const glm::dvec3 d = g.fingers[f].padMm - g.fingers[f].jointMm[0];
      liftLeverMm[f] = std::max(10.0, 0.6 * std::hypot(d.x, d.y));
    }
  }
  // Sideways movement of the nearest point of a finger per radian of spread.
  constexpr double kCollisionLeverMm = 30.0;
  const std::size_t nf = out.frameTimes.size();
  hm.frames.assign(nf, {});
  std::array<std::size_t, kFingers> cursor{};
  // Per frame: the corrections clearFreeFingers asks for (joint changes of the free fingers),
  // how free each finger is, and which are holding a key down (see the pass after the loop).
  std::vector<std::pair<std::size_t, Corr>> corrs;  // the frames that ask for one, in order
  std::vector<std::array<float, kFingers>> freeAt(nf), gapAt(nf);  // gap: to the finger's key going down
  std::vector<std::array<bool, kFingers>> pinnedAt(nf);
  // Calls fn(pitch) for each of finger f's stroke windows that holds time t (windows sorted by
  // start; few overlap, so the latest 16 that start by t), until fn returns true; whether one did.
  auto anyOwnAt = [&](int f, double t, auto&& fn) {
    const std::vector<OwnKey>& v = ownKeys[f];
    auto it = std::upper_bound(v.begin(), v.end(), t, [](double x, const OwnKey& o) { return x < o.t0; });
    for (int k = 0; k < 16 && it != v.begin(); ++k) {
      --it;
      if (it->t1 >= t && fn(it->pitch)) return true;
    }
    return false;
  };
  // Whether finger f's strokes are for key `key` at time t.
  auto ownAt = [&](int f, int key, double t) { return anyOwnAt(f, t, [&](int pitch) { return pitch == key; }); };
  // How far finger f's pad lies outside the nearest of the keys its strokes are for at time t
  // (infinite where no stroke window holds t).
  auto offOwnKeyMm = [&](int f, const glm::dvec3& pad, double t) {
    double best = std::numeric_limits<double>::infinity();
    anyOwnAt(f, t, [&](int pitch) {
      best = std::min(best, outsideKeyMm(kb, kb.key(pitch), pad));
      return false;
    });
    return best;
  };
  for (std::size_t fi = 0; fi < nf; ++fi) {
    const double t = out.frameTimes[fi];
    HandPose p = poseAt(w, t, hand);
    std::array<double, kFingers> liftWeight{};
    // How free each finger is to make way for a neighbour: 1 when following; inside a stroke 0
    // while its key is down, rising smoothly to 1 over collisionFreeSec before and after.
    std::array<double, kFingers> freedom{};
    std::array<float, kFingers> fade{};  // time to the finger's key going down, or up (s)
    std::array<bool, kFingers> gliding{};  // a thumb going back under a crossing finger
    std::array<bool, kFingers> letGone{};  // the finger's nearest press is behind it (let go)
    for (int f = 0; f < kFingers; ++f) {
      liftWeight[f] = 1.0;
      freedom[f] = 1.0;
      fade[f] = 1e3f;
      std::vector<Stroke>& st = strokes[f];
      std::size_t& c = cursor[f];
      while (c < st.size() && st[c].keys.back().t <= t) ++c;
      if (c == st.size() || st[c].keys.front().t > t) continue;  // following posture
      const std::vector<Keyframe>& ks = st[c].keys;
      {
        double gap = std::numeric_limits<double>::infinity();
        for (const auto& [d0, d1] : st[c].down) {
          const double d = t < d0 ? d0 - t : (t > d1 ? t - d1 : 0.0);
          if (d < gap) letGone[f] = t > d1;
          gap = std::min(gap, d);
        }
        for (const auto& [g0, g1] : st[c].glides) gliding[f] = gliding[f] || (t >= g0 && t <= g1);
        freedom[f] = ease(gap / cfg.collisionFreeSec);
        fade[f] = static_cast<float>(std::min(gap, 1e3));
      }
      std::size_t j = 1;
      while (j + 1 < ks.size() && ks[j].t <= t) ++j;
      const Keyframe& a = ks[j - 1];
      const Keyframe& b = ks[j];
      const double u = ease((t - a.t) / std::max(1e-9, b.t - a.t));
      for (int q = 0; q < kJoints; ++q) {
        p.jointDeg[f][q] += a.offset[q] + u * (b.offset[q] - a.offset[q]);
      }
      // The lift that keeps a following finger clear hands over to the stroke from its first
      // keyframe to the next one, and back over its last two.
      const std::size_t n = ks.size();
      if (j == 1) {
        liftWeight[f] = 1.0 - u;
      } else if (j == n - 1) {
        liftWeight[f] = u;
      } else {
        liftWeight[f] = 0.0;
      }
    }
    // A finger turned sideways by its stroke takes its following neighbours along (fingers do
    // not spread alone, and a gap that closes is a collision): their spread moves by
    // spreadCoupling of its turn, in the same direction on the hand.
    {
      std::array<double, kFingers> turn{};  // sideways turn toward the thumb, degrees
      const double m = std::clamp(w.meanSpread.value(t), 0.0, 1.0);
      // Both weights change smoothly as strokes begin and end (liftWeight is 1 for a following
      // finger and 0 inside a stroke), so the coupling keeps the motion C1.
      for (int f = 1; f < kFingers; ++f) {
        if (liftWeight[f] >= 1.0) continue;  // not in a stroke
        const double d = p.jointDeg[f][0] - followingPosture(hand, f, m)[0];
        turn[f] = (f <= 2 ? d : -d) * (1.0 - liftWeight[f]);
      }
      for (int g = 1; g < kFingers; ++g) {
        double along = 0.0;
        if (g > 1) along += turn[g - 1];
        if (g + 1 < kFingers) along += turn[g + 1];
        p.jointDeg[g][0] += cfg.spreadCoupling * liftWeight[g] * (g <= 2 ? along : -along);
      }
    }
    // Following fingers clear the keys: where a pad would be lower than the key tops (the black
    // tops over the black keys' length, ramped in over 10 mm of depth) plus the clearance, its
    // knuckle (the thumb: its base) straightens by as much as lifts it there. The lift is a
    // smooth function of the shortfall, so the motion stays C1.
    // The geometry of p, kept up to date finger by finger as the steps below change it (and
    // handed to clearFreeFingers).
    HandGeometry g = forwardKinematics(hand, side, p);
    for (int f = 0; f < kFingers; ++f) {
      // A striking finger away from its key's press (on its way, or let go) is lifted too, by
      // its freedom: a stroke whose target the hand has not reached yet, or has left, must not
      // sweep low over other keys.
      // (And one whose pad strays off its own key: see offKeyRampMm.)
      const glm::dvec3 pad = g.fingers[f].padMm;
      // (Not a thumb going back under a crossing finger by its freedom: its keyframes keep it
      // low along the keys, and lifted at its base it would rise into the finger over it.)
      double weight = gliding[f] ? liftWeight[f] : std::max(liftWeight[f], freedom[f]);
      if (weight < 1.0) {
        const double off = offOwnKeyMm(f, pad, t);
        if (off < std::numeric_limits<double>::infinity()) weight = 1.0 - (1.0 - weight) * (1.0 - ease((off + cfg.offKeyInsideMm) / cfg.offKeyRampMm));  // a smooth max
      }
      if (weight <= 0.0) continue;
      const double ramp = ease((pad.y - (blackFront - 10.0)) / 10.0);
      const double need = cfg.clearanceMm + 1.0 + blackHeight * ramp - pad.z;
      constexpr double kSoft = 2.0;
      const double lift = need >= kSoft ? need : (need > -kSoft ? (need + kSoft) * (need + kSoft) / (4 * kSoft) : 0.0);
      if (lift <= 0.0) continue;
      p.jointDeg[f][1] -= weight * lift / liftLeverMm[f] * (180.0 / M_PI);
      updateFinger(hand, side, p, f, g);
    }
    // Neighbouring fingers keep apart: where two capsules come closer than collisionMarginMm,
    // both turn their spread away, each by its freedom (a smooth function of the overlap and of
    // the time to its own key's press, so that the motion stays continuous); a finger whose key
    // is down keeps its course.
    for (int pass = 0; pass < 2; ++pass) {
      const HandBounds bd = boundsOf(g);
      std::array<double, kFingers> turnBy{}, raiseBy{};
      bool any = false;
      for (int a = 0; a + 1 < kFingers; ++a) {
        const int b = a + 1;
        // (A thumb going back under a crossing finger, or just let go beneath the index (its pad
        // no more than kUnderIndexMm toward the thumb's side of the index's), makes way in full
        // at once, not only as its freedom grows: the finger over it is on its way down, and
        // turning the finger does not take it off a thumb beneath it.)
        constexpr double kUnderIndexMm = 10.0;
        const bool thumbBeneath = a == 0 && letGone[0] &&
                                  (g.fingers[0].padMm.x - g.fingers[1].padMm.x) * (side == Hand::Right ? 1.0 : -1.0) > -kUnderIndexMm;
        const double wa = a == 0 && (gliding[0] || thumbBeneath) ? 1.0 : freedom[a], wb = freedom[b];
        if (wa + wb <= 0.0) continue;
        constexpr double kSoft = 1.0;
        const double gap = capsuleGap(g.fingers[a], bd[a], g.fingers[b], bd[b], cfg.collisionMarginMm + kSoft);
        const double short_ = cfg.collisionMarginMm - gap;
        const double need = short_ >= kSoft ? short_ : (short_ > -kSoft ? (short_ + kSoft) * (short_ + kSoft) / (4 * kSoft) : 0.0);
        if (need <= 0.0) continue;
        // Each turns away from the other: a toward the thumb side, b toward the little finger
        // (spread is positive away from the middle finger, and toward the thumb for the middle
        // finger itself). A fixed lever keeps the turn a smooth function of the overlap.
        const double awayA = a <= 2 ? 1.0 : -1.0, awayB = b <= 2 ? -1.0 : 1.0;
        for (int q : {a, b}) {
          const double wq = q == a ? wa : wb;
          if (wq <= 0.0) continue;
          const double share = wq / std::max(1.0, wa + wb);
          const double turn = std::min(cfg.collisionTurnMaxDeg, share * need / kCollisionLeverMm * (180.0 / M_PI));
          turnBy[q] += (q == a ? awayA : awayB) * turn;
          // The thumb passes under the index finger: the index also rises over it (its knuckle
          // straightens), since turning alone cannot make room above a thumb beneath it.
          if (a == 0 && q == 1) raiseBy[q] -= turn;
          any = true;
        }
      }
      if (!any) break;
      for (int q = 0; q < kFingers; ++q) {
        p.jointDeg[q][0] += turnBy[q];
        p.jointDeg[q][1] += raiseBy[q];
        if (turnBy[q] != 0.0 || raiseBy[q] != 0.0) updateFinger(hand, side, p, q, g);
      }
    }
    // Following postures move with the mean spread while a stroke's offsets were solved against
    // the posture at its keyframes: keep the sum inside the joint ranges.
    for (int f = 0; f < kFingers; ++f) {
      bool changed = false;
      for (int q = 0; q < kJoints; ++q) {
        const JointRange& r = hand.jointLimits[f][q];
        const double v = softClamp(p.jointDeg[f][q], r.minDeg, r.maxDeg);
        changed = changed || v != p.jointDeg[f][q];
        p.jointDeg[f][q] = v;
      }
      if (changed) updateFinger(hand, side, p, f, g);
    }
    {
      std::array<bool, kFingers> pinned{};
      for (int f = 0; f < kFingers; ++f) {
        const std::vector<Stroke>& st = strokes[f];
        const std::size_t c = cursor[f];
        if (c == st.size() || st[c].keys.front().t > t) continue;
        for (const auto& [d0, d1] : st[c].down) pinned[f] = pinned[f] || (t >= d0 && t <= d1);
      }
      auto own = [&](int f, int key) { return ownAt(f, key, t); };
      for (int f = 0; f < kFingers; ++f) freeAt[fi][f] = static_cast<float>(freedom[f]);
      gapAt[fi] = fade;
      HandPose q = p;
      std::array<bool, kFingers> low{};
      clearFreeFingers(hand, side, kb, q, pinned, freeAt[fi], own, &g, &low);
      // A finger whose pad is below the top of a key it is not playing (its own key down and the
      // pad carried onto another by the hand, or its key just let go and the pad carried there
      // before it is up) is lifted off that key in full: its correction is not faded out as its
      // own key's press or release would fade it.
      for (int f = 0; f < kFingers; ++f) {
        if (low[f]) gapAt[fi][f] = 1e3f;
      }
      Corr c{};
      if (correctionOf(hand, p, q, c)) corrs.push_back({fi, c});
      pinnedAt[fi] = pinned;
    }
    hm.frames[fi] = p.toParams();
  }
  // The corrections, eased in time over +-clearEaseSec (easeInTime); each fades out as the
  // finger's key goes down. Corrections can make new contacts (a finger
  // turned aside meets the next one), so the frames they changed are looked at again, twice.
  // Contacts left after that are those of fingers that press or release their keys against each
  // other: clearing them at once would put a jump in the motion, and the check reports them.
  if (corrs.empty()) return;
  // Pose p of frame fi with its free fingers cleared (clearFreeFingers).
  auto clearedAt = [&](std::size_t fi, const HandPose& p) {
    const double t = out.frameTimes[fi];
    auto own = [&](int f, int key) { return ownAt(f, key, t); };
    HandPose q = p;
    clearFreeFingers(hand, side, kb, q, pinnedAt[fi], freeAt[fi], own);
    return q;
  };
  const long rad = std::max(1L, static_cast<long>(std::ceil(cfg.clearEaseSec * out.fps - 1e-9)));
  constexpr int kRounds = 3;
  // Each round spreads a correction 2 rad frames further: clusters of corrections closer than
  // that are eased together, each in a window wide enough for every round.
  const long margin = 2 * rad * kRounds + 1;
  for (std::size_t ci = 0; ci < corrs.size();) {
    std::size_t cj = ci;
    while (cj + 1 < corrs.size() && static_cast<long>(corrs[cj + 1].first - corrs[cj].first) <= 2 * margin) ++cj;
    const long a = std::max(0L, static_cast<long>(corrs[ci].first) - margin);
    const long b = std::min(static_cast<long>(nf) - 1, static_cast<long>(corrs[cj].first) + margin);
    const long n = b - a + 1;
    std::vector<Corr> corr(n, Corr{});
    for (std::size_t k = ci; k <= cj; ++k) corr[static_cast<long>(corrs[k].first) - a] = corrs[k].second;
    ci = cj + 1;
    bool anyCorr = true;
    for (int round = 0; round < kRounds && anyCorr; ++round) {
      const std::vector<Corr> eased = easeInTime(corr, rad);
      anyCorr = false;
      for (long i = 0; i < n; ++i) {
        const std::size_t fi = static_cast<std::size_t>(a + i);
        HandPose p = HandPose::fromParams(hm.frames[fi]);
        bool moved = false;
        for (int f = 0; f < kFingers; ++f) {
          for (int j = 0; j < kJoints; ++j) {
            // A large correction fades out more slowly (no faster than clearFadeDegPerSec), so
            // that a finger held far aside does not snap onto its key.
            const double share = eased[i][f][j];
            if (share == 0.0f) continue;
            const JointRange& r = hand.jointLimits[f][j];
            const double room = share > 0.0 ? std::max(0.0, r.maxDeg - p.jointDeg[f][j]) : std::max(0.0, p.jointDeg[f][j] - r.minDeg);
            const double e = share * room;
            const double fadeSec = std::hypot(cfg.clearFadeSec, e / cfg.clearFadeDegPerSec);  // a smooth max
            const double d = e * ease(gapAt[fi][f] / fadeSec);
            if (d == 0.0) continue;
            p.jointDeg[f][j] = std::clamp(p.jointDeg[f][j] + d, r.minDeg, r.maxDeg);
            moved = true;
          }
        }
        corr[i] = Corr{};
        if (!moved) continue;
        hm.frames[fi] = p.toParams();
        if (round + 1 == kRounds) continue;
        anyCorr = correctionOf(hand, p, clearedAt(fi, p), corr[i]) || anyCorr;
      }
    }
    // Contacts left by the eased rounds (a correction that made another, or eased too thin): each
    // such frame's free fingers move by clearFreeFingers' least amount where no joint moves more
    // than polishMaxDeg, in full at the frame and eased out over polishSec either side (the
    // largest share of any such fix, per joint). Twice, for the contacts the first makes.
    const long polishRad = static_cast<long>(std::ceil(cfg.polishSec * out.fps - 1e-9));
    using Fix = std::array<std::array<double, kJoints>, kFingers>;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::pair<long, Fix>> fixes;
      for (long i = 0; i < n; ++i) {
        const std::size_t fi = static_cast<std::size_t>(a + i);
        const HandPose p = HandPose::fromParams(hm.frames[fi]);
        const HandPose q = clearedAt(fi, p);
        Fix d{};
        double most = 0.0;
        for (int f = 0; f < kFingers; ++f) {
          for (int j = 0; j < kJoints; ++j) {
            d[f][j] = q.jointDeg[f][j] - p.jointDeg[f][j];
            most = std::max(most, std::abs(d[f][j]));
          }
        }
        if (most > 0.0 && most <= cfg.polishMaxDeg) fixes.push_back({a + i, d});
      }
      if (fixes.empty()) break;
      std::map<long, Fix> add;
      for (const auto& [k, d] : fixes) {
        for (long o = -polishRad; o <= polishRad; ++o) {
          const long kk = k + o;
          if (kk < 0 || kk >= static_cast<long>(nf)) continue;
          const double share = ease(1.0 - static_cast<double>(std::abs(o)) / static_cast<double>(polishRad + 1));
          Fix& slot = add[kk];
          for (int f = 0; f < kFingers; ++f) {
            for (int j = 0; j < kJoints; ++j) {
              const double v = share * d[f][j];
              if (std::abs(v) > std::abs(slot[f][j])) slot[f][j] = v;
            }
          }
        }
      }
      for (const auto& [kk, d] : add) {
        HandPose p = HandPose::fromParams(hm.frames[static_cast<std::size_t>(kk)]);
        for (int f = 0; f < kFingers; ++f) {
          // (Faded out near the finger's own press, as the rounds' corrections are.)
          const double fade = ease(gapAt[static_cast<std::size_t>(kk)][f] / cfg.clearFadeSec);
          for (int j = 0; j < kJoints; ++j) {
            const JointRange& r = hand.jointLimits[f][j];
            p.jointDeg[f][j] = std::clamp(p.jointDeg[f][j] + fade * d[f][j], r.minDeg, r.maxDeg);
          }
        }
        hm.frames[static_cast<std::size_t>(kk)] = p.toParams();
      }
    }
  }
}

}  // namespace

// A finger turned toward its neighbour by the full clinical range would run into the
// neighbour's knuckle, which no turn of the neighbour avoids.

HandModel withCollisionFreeSpreads(const HandModel& hand) {
  HandModel m = hand;
  constexpr double kStepDeg = 0.5, kGapMm = 0.3;
  for (int f = 1; f < kFingers; ++f) {
    const JointRange r = hand.jointLimits[f][0];
    for (double dir : {-1.0, 1.0}) {
      double ok = hand.refPostureDeg[f][0];
      for (double a = ok + dir * kStepDeg; a >= r.minDeg - 1e-9 && a <= r.maxDeg + 1e-9; a += dir * kStepDeg) {
        bool clear = true;
        for (int n : {f - 1, f + 1}) {
          if (n < 1 || n >= kFingers) continue;
          double best = -std::numeric_limits<double>::infinity();
          for (double lim : {hand.jointLimits[n][0].minDeg, hand.jointLimits[n][0].maxDeg}) {
            HandPose p;
            p.jointDeg = hand.refPostureDeg;
            p.jointDeg[f][0] = a;
            p.jointDeg[n][0] = lim;
            const HandGeometry g = forwardKinematics(hand, Hand::Right, p);
            best = std::max(best, capsuleGap(g.fingers[f], g.fingers[n]));
          }
          if (best < kGapMm) clear = false;
        }
        if (!clear) break;
        ok = a;
      }
      (dir < 0 ? m.jointLimits[f][0].minDeg : m.jointLimits[f][0].maxDeg) = ok;
    }
  }
  return m;
}

std::vector<double> keyHeldUntil(const Piece& piece, const MotionConfig& config) {
  std::vector<double> until(piece.notes.size());
  std::vector<int> order(piece.notes.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = static_cast<int>(i);
    until[i] = piece.notes[i].offsetSec;
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const Note& x = piece.notes[a];
    const Note& y = piece.notes[b];
    return x.pitch != y.pitch ? x.pitch < y.pitch : x.onsetSec < y.onsetSec;
  });
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const int a = order[k], b = order[k + 1];
    const Note& na = piece.notes[a];
    const Note& nb = piece.notes[b];
    if (nb.pitch != na.pitch || nb.onsetSec <= na.onsetSec || until[a] <= nb.onsetSec) continue;
    until[b] = std::max(until[b], until[a]);
    until[a] = std::max(na.onsetSec + config.minPressSec, std::min(until[a], nb.onsetSec - config.repeatLiftSec));
  }
  return until;
}

Motion planMotion(const Piece& piece, std::span<const int> fingers, const Keyboard& keyboard,
                  const HandModel& modelHand, const MotionConfig& config) {
  const HandModel hand = withCollisionFreeSpreads(modelHand);
  assert(fingers.size() == piece.notes.size());
  Motion m;
  m.fps = config.fps;
  m.handModel = modelHand.name;
  m.strikes.assign(piece.notes.size(), {});
  double end = 0.0;
  for (const Note& n : piece.notes) end = std::max(end, n.offsetSec);
  end += config.releaseSec + 0.1;
  if (config.framesToSec >= 0.0) end = std::min(end, config.framesToSec);
  // Frames on the grid k / fps, from framesFromSec (the whole piece from 0 by default).
  const long first = static_cast<long>(std::ceil(std::max(0.0, config.framesFromSec) * config.fps - 1e-9));
  const long last = static_cast<long>(std::ceil(end * config.fps));
  for (long k = first; k <= last; ++k) m.frameTimes.push_back(static_cast<double>(k) / config.fps);
  // A key struck again while its note still sounds (overlapping notes of one pitch, common in
  // performed MIDI) is let go first, so that two fingers never press one key; the new strike
  // holds it on (keyHeldUntil).
  Piece trimmed = piece;
  const std::vector<double> until = keyHeldUntil(piece, config);
  for (std::size_t i = 0; i < trimmed.notes.size(); ++i) trimmed.notes[i].offsetSec = until[i];
  planHand(trimmed, fingers, Hand::Right, keyboard, hand, config, m);
  planHand(trimmed, fingers, Hand::Left, keyboard, hand, config, m);
  return m;
}

}  // namespace kenban
