// Hand kinematics: pose parameters, forward kinematics, the striking finger's inverse kinematics.
// Sections: the model's geometry (constants and the per-model layout); pose parameters;
// forward kinematics; inverse kinematics.
//
// Geometry of the right hand in its hand frame (wrist at the origin, fingers along +y, thumb
// toward -x, z up); the left hand is this geometry with x negated, orientation included.
//
// Finger planes. Each digit bends in a vertical plane through its base joint: the rest splay
// plus the spread joint turn the plane about the vertical (angle a toward +x, the little
// finger: a = splay + d * spread, d = -1 for thumb, index and middle, +1 for ring and little,
// splay thumb 0, index -15, middle -6, ring 0, little +7 degrees, as in config/hands). Inside
// the plane the flexion joints turn the segments downward; a straight digit at zero flexion
// points kFingerTiltDeg (fingers) or the thumb's own tilt above the horizontal, because the
// arched hand over the keys rises from the wrist to the knuckles.
//
// Knuckles (fingers 2-5): at the end of the metacarpal from the wrist (|knuckle - wrist| is the
// metacarpal length), laterally at the model's knuckle offset. The middle knuckle lies on the
// kFingerTiltDeg line; the others are raised or lowered on their metacarpal's sphere so that in
// the reference posture every pad lies at the middle pad's height (the transverse arch: the
// little finger, short and less curled, has the lowest knuckle).
//
// Thumb: its base (CMC) is at the wrist's height, laterally at the thumb's knuckle offset. Its
// zero-flexion tilt is chosen so that the reference thumb pad is at the fingers' pad height, and
// its forward place so that the reference thumb pad lies kThumbSetBackFraction of the hand
// length nearer the player than the middle pad (the thumb strikes nearer the keys' front). The
// lateral place follows from the geometry; for the presets it is within 2 mm of refOffsetMm.
//
// Pads: the point of the distal capsule's round end that faces straight down in the reference
// posture: tip + r * (cos(psi) * axis + sin(psi) * palm normal), psi = 90 degrees minus the
// distal segment's downward angle in the reference posture (kept in 0..90: between the very
// tip and the palm side). A pad on the capsule surface means a pad on a key leaves the rest of
// the finger's capsules above the key top.
//
// Capsule radii: nominal values for a hand 80 mm across (fingers 9/8/7 mm, little 8/7/6, thumb
// 10/9/8), scaled with the hand breadth, then reduced where the reference posture would make
// two neighbouring digits' capsules closer than kCapsuleClearanceMm: the knuckle offsets of the
// presets put neighbouring knuckles only 10-13 mm apart, so the proximal capsules come out
// thinner than nominal; a distal capsule is kept no thicker than the middle one.
//
// The layout is derived once per hand model and kept in a small per-thread cache, so that
// forward kinematics and the solver do no allocation and no set-up work per call.
#include "hand/kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <limits>
#include <numbers>

namespace kenban {

// --- the model's geometry ----------------------------------------------------------------------

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr double kRestSplayDeg[kFingers] = {0.0, -15.0, -6.0, 0.0, 7.0};
constexpr double kSpreadSign[kFingers] = {-1.0, -1.0, -1.0, 1.0, 1.0};
// The straight fingers and the middle metacarpal rise this much from the wrist.
constexpr double kFingerTiltDeg = 25.0;
constexpr double kThumbSetBackFraction = 0.14;
constexpr double kNominalBreadthMm = 80.0;
constexpr double kNominalRadiusMm[kFingers][3] = {
    {10.0, 9.0, 8.0}, {9.0, 8.0, 7.0}, {9.0, 8.0, 7.0}, {9.0, 8.0, 7.0}, {8.0, 7.0, 6.0}};
constexpr double kCapsuleClearanceMm = 0.5;

// One digit of the right hand in the hand frame. Planar coordinates inside the digit's plane:
// u forward (horizontal, along the plane), v downward; angles turn from +u toward +v (flexion).
struct Digit {
  glm::dvec3 baseMm{0.0};
  std::array<double, 3> lenMm{};  // the three moving segments, base to tip
  double tiltRad = 0.0;           // zero-flexion direction above the horizontal
  double splayRad = 0.0;
  double spreadSign = 1.0;
  std::array<double, 3> radiusMm{};
  double padCos = 1.0, padSin = 0.0;  // pad direction from the distal axis toward the palm
  double effLenMm = 0.0, effAngleRad = 0.0;  // distal joint to pad: length and angle off the axis
  std::array<double, kJoints> loRad{}, hiRad{};
  // Edges of the last two joints' workspace (the solver's nearest-point search): with the
  // third joint fixed, the pad circles the second joint (radius, angle offset); with the second
  // fixed, it circles the third joint (where that joint is).
  struct ArcThird {
    double t3, radiusMm, offsetRad;
  };
  struct ArcSecond {
    double t2, jointU, jointV;
  };
  std::array<ArcThird, 3> arcThird{};
  int arcThirdCount = 0;
  std::array<ArcSecond, 2> arcSecond{};
  // The solver's fixed grids, which do not depend on the target (set by setSolverGrids): the
  // tied chain at s = i / kTiedCells, and cos and sin of the first segment's angle at the
  // grid points of the reaching and the nearest-point searches over theta_1.
  struct TiedAt {
    double fu, fv, len2, dlen2;
  };
  static constexpr int kTiedCells = 16, kReachCells = 48, kNearestCells = 32;
  std::array<TiedAt, kTiedCells + 1> tiedGrid{};
  std::array<double, kReachCells + 1> reachCos{}, reachSin{};
  std::array<double, kNearestCells + 1> nearestCos{}, nearestSin{};
};

struct Layout {
  std::array<Digit, kFingers> digit{};
};

// The model's fields the layout depends on, compared bit for bit to reuse a cached layout.
struct LayoutKey {
  FingerJoints segmentMm{};
  std::array<double, kFingers> knuckleMm{};
  FingerJoints refDeg{};
  std::array<std::array<double, 2>, kFingers * kJoints> limits{};
  double lengthMm = 0.0, breadthMm = 0.0;
};

LayoutKey keyOf(const HandModel& m) {
  LayoutKey k;
  k.segmentMm = m.segmentMm;
  k.knuckleMm = m.knuckleLateralMm;
  k.refDeg = m.refPostureDeg;
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) {
      k.limits[f * kJoints + j] = {m.jointLimits[f][j].minDeg, m.jointLimits[f][j].maxDeg};
    }
  }
  k.lengthMm = m.handLengthMm;
  k.breadthMm = m.handBreadthMm;
  return k;
}

// Planar pad and joints for the flexion angles t1..t3 (radians).
struct Planar {
  double u[4], v[4];  // base, next joint, next joint, tip
  double padU, padV;
};

Planar planar(const Digit& d, double t1, double t2, double t3) {
  Planar p{};
  const double a1 = t1 - d.tiltRad, a2 = a1 + t2, a3 = a2 + t3;
  const double c1 = std::cos(a1), s1 = std::sin(a1);
  const double c2 = std::cos(a2), s2 = std::sin(a2);
  const double c3 = std::cos(a3), s3 = std::sin(a3);
  p.u[0] = 0.0;
  p.v[0] = 0.0;
  p.u[1] = d.lenMm[0] * c1;
  p.v[1] = d.lenMm[0] * s1;
  p.u[2] = p.u[1] + d.lenMm[1] * c2;
  p.v[2] = p.v[1] + d.lenMm[1] * s2;
  p.u[3] = p.u[2] + d.lenMm[2] * c3;
  p.v[3] = p.v[2] + d.lenMm[2] * s3;
  const double r = d.radiusMm[2];
  p.padU = p.u[3] + r * (c3 * d.padCos - s3 * d.padSin);
  p.padV = p.v[3] + r * (s3 * d.padCos + c3 * d.padSin);
  return p;
}

// Planar point (u, v) of the plane turned a toward +x, to the hand frame (right hand).
glm::dvec3 toHand(const Digit& d, double sinA, double cosA, double u, double v) {
  return d.baseMm + glm::dvec3(u * sinA, u * cosA, -v);
}


// The reference posture's chain points (hand frame, right hand) of one digit.
std::array<glm::dvec3, 4> referenceChain(const Digit& d, const std::array<double, kJoints>& refDeg,
                                         glm::dvec3* pad) {
  const double a = d.splayRad + d.spreadSign * refDeg[0] * kDeg;
  const double sa = std::sin(a), ca = std::cos(a);
  const Planar p = planar(d, refDeg[1] * kDeg, refDeg[2] * kDeg, refDeg[3] * kDeg);
  std::array<glm::dvec3, 4> c{};
  for (int i = 0; i < 4; ++i) c[i] = toHand(d, sa, ca, p.u[i], p.v[i]);
  if (pad) *pad = toHand(d, sa, ca, p.padU, p.padV);
  return c;
}

// The pad faces straight down in the reference posture: psi = 90 degrees minus the distal
// segment's downward angle there, kept in 0..90.
void setPadDirection(Digit& d, const std::array<double, kJoints>& refDeg) {
  const double distalDown = (refDeg[1] + refDeg[2] + refDeg[3]) * kDeg - d.tiltRad;
  const double psi = std::clamp(kPi / 2 - distalDown, 0.0, kPi / 2);
  d.padCos = std::cos(psi);
  d.padSin = std::sin(psi);
  const double r = d.radiusMm[2];
  const double eu = d.lenMm[2] + r * d.padCos, ev = r * d.padSin;
  d.effLenMm = std::hypot(eu, ev);
  d.effAngleRad = std::atan2(ev, eu);
  const double l2 = d.lenMm[1], e = d.effLenMm, delta = d.effAngleRad;
  d.arcThirdCount = 0;
  auto addThird = [&](double t3) {
    const double wu = l2 + e * std::cos(t3 + delta), wv = e * std::sin(t3 + delta);
    d.arcThird[d.arcThirdCount++] = {t3, std::hypot(wu, wv), std::atan2(wv, wu)};
  };
  addThird(d.loRad[3]);
  addThird(d.hiRad[3]);
  if (-delta > d.loRad[3] && -delta < d.hiRad[3]) addThird(-delta);  // fully extended
  d.arcSecond[0] = {d.loRad[2], l2 * std::cos(d.loRad[2]), l2 * std::sin(d.loRad[2])};
  d.arcSecond[1] = {d.hiRad[2], l2 * std::cos(d.hiRad[2]), l2 * std::sin(d.hiRad[2])};
}

// Places the knuckles, the thumb base and the pad directions for the current radii.
void placeDigits(Layout& L, const HandModel& m) {
  const FingerJoints& ref = m.refPostureDeg;
  auto sphereRadius = [&](int f) {
    const double mc = m.segmentMm[f][0], k = m.knuckleLateralMm[f];
    return std::sqrt(std::max(0.0, mc * mc - k * k));
  };
  for (int f = 0; f < kFingers; ++f) setPadDirection(L.digit[f], ref[f]);

  // The middle knuckle on the tilt line sets the pads' height.
  Digit& mid = L.digit[2];
  const double rhoMid = sphereRadius(2);
  mid.baseMm = glm::dvec3(-m.knuckleLateralMm[2], rhoMid * std::cos(kFingerTiltDeg * kDeg),
                          rhoMid * std::sin(kFingerTiltDeg * kDeg));
  glm::dvec3 midPad;
  referenceChain(mid, ref[2], &midPad);
  const double padZ = midPad.z;

  for (int f : {1, 3, 4}) {
    Digit& d = L.digit[f];
    const double rho = sphereRadius(f);
    d.baseMm = glm::dvec3(-m.knuckleLateralMm[f], 0.0, 0.0);
    glm::dvec3 pad;
    referenceChain(d, ref[f], &pad);  // pad relative to a knuckle at the wrist's height
    const double sinB = rho > 0.0 ? std::clamp((padZ - pad.z) / rho, -1.0, 1.0) : 0.0;
    const double b = std::asin(sinB);
    d.baseMm = glm::dvec3(-m.knuckleLateralMm[f], rho * std::cos(b), rho * std::sin(b));
  }

  // Thumb: tilt so that its reference pad is at padZ (the pad height falls as the tilt falls),
  // then the forward place from the set-back.
  Digit& th = L.digit[0];
  th.baseMm = glm::dvec3(-m.knuckleLateralMm[0], 0.0, 0.0);
  double lo = -60.0 * kDeg, hi = 60.0 * kDeg;
  for (int it = 0; it < 60; ++it) {
    th.tiltRad = 0.5 * (lo + hi);
    setPadDirection(th, ref[0]);
    glm::dvec3 pad;
    referenceChain(th, ref[0], &pad);
    (pad.z < padZ ? lo : hi) = th.tiltRad;
  }
  th.tiltRad = 0.5 * (lo + hi);
  setPadDirection(th, ref[0]);
  glm::dvec3 thumbPad;
  referenceChain(th, ref[0], &thumbPad);
  const double wantY = midPad.y - kThumbSetBackFraction * m.handLengthMm;
  th.baseMm.y = std::clamp(wantY - thumbPad.y, 0.0, 0.25 * m.handLengthMm);
}

void setSolverGrids(Digit& d);  // with the solver, below

Layout buildLayout(const HandModel& m) {
  Layout L;
  const double scale = m.handBreadthMm / kNominalBreadthMm;
  for (int f = 0; f < kFingers; ++f) {
    Digit& d = L.digit[f];
    const auto& seg = m.segmentMm[f];
    d.lenMm = f == 0 ? std::array<double, 3>{seg[0], seg[1], seg[3]}
                     : std::array<double, 3>{seg[1], seg[2], seg[3]};
    d.tiltRad = kFingerTiltDeg * kDeg;
    d.splayRad = kRestSplayDeg[f] * kDeg;
    d.spreadSign = kSpreadSign[f];
    for (int j = 0; j < kJoints; ++j) {
      d.loRad[j] = m.jointLimits[f][j].minDeg * kDeg;
      d.hiRad[j] = m.jointLimits[f][j].maxDeg * kDeg;
    }
  }
  // Radii: each pair of neighbouring segments closer than their nominal radii allow shares the
  // room in proportion to the nominal radii; a segment keeps the smallest share it gets.
  // Placing the digits uses the radii (a pad lies one radius from its tip), so alternate.
  auto fitRadii = [&]() {
    std::array<std::array<glm::dvec3, 4>, kFingers> chain;
    for (int f = 0; f < kFingers; ++f) {
      chain[f] = referenceChain(L.digit[f], m.refPostureDeg[f], nullptr);
      for (int s = 0; s < 3; ++s) L.digit[f].radiusMm[s] = kNominalRadiusMm[f][s] * scale;
    }
    for (int f = 0; f + 1 < kFingers; ++f) {
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          const double na = kNominalRadiusMm[f][a] * scale;
          const double nb = kNominalRadiusMm[f + 1][b] * scale;
          const double gap =
              segmentDistance(chain[f][a], chain[f][a + 1], chain[f + 1][b], chain[f + 1][b + 1]);
          const double room = gap - kCapsuleClearanceMm;
          if (room >= na + nb) continue;
          const double k = std::max(0.0, room) / (na + nb);
          L.digit[f].radiusMm[a] = std::min(L.digit[f].radiusMm[a], na * k);
          L.digit[f + 1].radiusMm[b] = std::min(L.digit[f + 1].radiusMm[b], nb * k);
        }
      }
    }
    // A fingertip no thicker than the segment before it.
    for (Digit& d : L.digit) d.radiusMm[2] = std::min(d.radiusMm[2], d.radiusMm[1]);
  };
  for (int f = 0; f < kFingers; ++f) {
    for (int s = 0; s < 3; ++s) L.digit[f].radiusMm[s] = kNominalRadiusMm[f][s] * scale;
  }
  for (int round = 0; round < 4; ++round) {
    placeDigits(L, m);
    fitRadii();
  }
  for (int f = 0; f < kFingers; ++f) setPadDirection(L.digit[f], m.refPostureDeg[f]);
  for (Digit& d : L.digit) setSolverGrids(d);
  return L;
}

// A few models per thread (two hands may use different ones), replaced round-robin.
const Layout& layoutFor(const HandModel& m) {
  constexpr int kSlots = 4;
  struct Slot {
    bool valid = false;
    LayoutKey key;
    Layout layout;
  };
  struct Cache {
    std::array<Slot, kSlots> slot;
    int next = 0;
  };
  thread_local Cache cache;
  const LayoutKey key = keyOf(m);
  for (Slot& s : cache.slot) {
    if (s.valid && std::memcmp(&key, &s.key, sizeof key) == 0) return s.layout;
  }
  Slot& s = cache.slot[cache.next];
  cache.next = (cache.next + 1) % kSlots;
  s.layout = buildLayout(m);
  s.key = key;
  s.valid = true;
  return s.layout;
}

// --- orientation ---
// R = Rz(yaw) * Rx(pitch) * Ry(roll) with the signs of kinematics.h (right-hand hand frame).
glm::dmat3 rotationOf(const HandPose& pose) {
  const double cy = std::cos(pose.yawDeg * kDeg), sy = std::sin(pose.yawDeg * kDeg);
  const double cp = std::cos(pose.pitchDeg * kDeg), sp = std::sin(pose.pitchDeg * kDeg);
  const double cr = std::cos(pose.rollDeg * kDeg), sr = std::sin(pose.rollDeg * kDeg);
  // glm is column-major: dmat3(col0, col1, col2).
  const glm::dmat3 rz(glm::dvec3(cy, sy, 0.0), glm::dvec3(-sy, cy, 0.0), glm::dvec3(0.0, 0.0, 1.0));
  const glm::dmat3 rx(glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(0.0, cp, -sp), glm::dvec3(0.0, sp, cp));
  const glm::dmat3 ry(glm::dvec3(cr, 0.0, -sr), glm::dvec3(0.0, 1.0, 0.0), glm::dvec3(sr, 0.0, cr));
  return rz * rx * ry;
}

// The last orientation computed on this thread: the solvers and the motion's checks pose the
// fingers of one wrist placement many times in a row.
glm::dmat3 orientation(const HandPose& pose) {
  struct Last {
    double yaw = 0.0, pitch = 0.0, roll = 0.0;
    glm::dmat3 rot{1.0};
  };
  thread_local Last last;
  // Compared bit for bit (-0 and 0, NaN): the same bits give the same matrix.
  const double now[3] = {pose.yawDeg, pose.pitchDeg, pose.rollDeg};
  const double was[3] = {last.yaw, last.pitch, last.roll};
  if (std::memcmp(now, was, sizeof now) != 0) {
    last.rot = rotationOf(pose);
    last.yaw = pose.yawDeg;
    last.pitch = pose.pitchDeg;
    last.roll = pose.rollDeg;
  }
  return last.rot;
}

// Hand frame (right hand) to the keyboard frame; the left hand mirrors x about the wrist.
struct Placement {
  glm::dmat3 rot;
  glm::dvec3 root;
  double mirror;  // +1 right, -1 left

  glm::dvec3 toKeyboard(const glm::dvec3& local) const {
    glm::dvec3 w = rot * local;
    w.x *= mirror;
    return root + w;
  }
  glm::dvec3 toLocal(const glm::dvec3& world) const {
    glm::dvec3 w = world - root;
    w.x *= mirror;
    return glm::transpose(rot) * w;
  }
};

Placement placementOf(Hand side, const HandPose& pose) {
  return {orientation(pose), pose.rootMm, side == Hand::Left ? -1.0 : 1.0};
}

double normalised(const Digit& d, int j, double rad) {
  const double span = d.hiRad[j] - d.loRad[j];
  return span > 0.0 ? (rad - d.loRad[j]) / span : 0.0;
}

}  // namespace

// --- pose parameters ---------------------------------------------------------------------------

const std::array<std::string_view, kPoseParams>& poseParamNames() {
  static const std::array<std::string_view, kPoseParams> kNames = {
      "hand_x_mm", "hand_y_mm", "hand_z_mm", "yaw_deg",   "pitch_deg", "roll_deg",  "f1_j0_deg",
      "f1_j1_deg", "f1_j2_deg", "f1_j3_deg", "f2_j0_deg", "f2_j1_deg", "f2_j2_deg", "f2_j3_deg",
      "f3_j0_deg", "f3_j1_deg", "f3_j2_deg", "f3_j3_deg", "f4_j0_deg", "f4_j1_deg", "f4_j2_deg",
      "f4_j3_deg", "f5_j0_deg", "f5_j1_deg", "f5_j2_deg", "f5_j3_deg"};
  return kNames;
}

std::array<double, kPoseParams> HandPose::toParams() const {
  std::array<double, kPoseParams> p{};
  p[0] = rootMm.x;
  p[1] = rootMm.y;
  p[2] = rootMm.z;
  p[3] = yawDeg;
  p[4] = pitchDeg;
  p[5] = rollDeg;
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) p[6 + f * kJoints + j] = jointDeg[f][j];
  }
  return p;
}

HandPose HandPose::fromParams(const std::array<double, kPoseParams>& p) {
  HandPose h;
  h.rootMm = glm::dvec3(p[0], p[1], p[2]);
  h.yawDeg = p[3];
  h.pitchDeg = p[4];
  h.rollDeg = p[5];
  for (int f = 0; f < kFingers; ++f) {
    for (int j = 0; j < kJoints; ++j) h.jointDeg[f][j] = p[6 + f * kJoints + j];
  }
  return h;
}

// --- forward kinematics ------------------------------------------------------------------------

namespace {
void poseFinger(const Digit& d, const Placement& pl, const std::array<double, kJoints>& q, FingerGeometry& fg) {
  const double a = d.splayRad + d.spreadSign * q[0] * kDeg;
  const double sa = std::sin(a), ca = std::cos(a);
  const Planar p = planar(d, q[1] * kDeg, q[2] * kDeg, q[3] * kDeg);
  for (int i = 0; i < 4; ++i) fg.jointMm[i] = pl.toKeyboard(toHand(d, sa, ca, p.u[i], p.v[i]));
  fg.padMm = pl.toKeyboard(toHand(d, sa, ca, p.padU, p.padV));
  fg.radiusMm = d.radiusMm;
}
}  // namespace

HandGeometry forwardKinematics(const HandModel& hand, Hand side, const HandPose& pose) {
  const Layout& L = layoutFor(hand);
  const Placement pl = placementOf(side, pose);
  HandGeometry g;
  g.wristMm = pose.rootMm;
  for (int f = 0; f < kFingers; ++f) poseFinger(L.digit[f], pl, pose.jointDeg[f], g.fingers[f]);
  return g;
}

void updateFinger(const HandModel& hand, Hand side, const HandPose& pose, int finger, HandGeometry& g) {
  assert(finger >= 0 && finger < kFingers);
  poseFinger(layoutFor(hand).digit[finger], placementOf(side, pose), pose.jointDeg[finger], g.fingers[finger]);
}

glm::dvec3 padPosition(const HandModel& hand, Hand side, const HandPose& pose, int finger) {
  assert(finger >= 0 && finger < kFingers);
  const Digit& d = layoutFor(hand).digit[finger];
  const auto& q = pose.jointDeg[finger];
  const double a = d.splayRad + d.spreadSign * q[0] * kDeg;
  const Planar p = planar(d, q[1] * kDeg, q[2] * kDeg, q[3] * kDeg);
  return placementOf(side, pose).toKeyboard(toHand(d, std::sin(a), std::cos(a), p.padU, p.padV));
}

std::array<glm::dvec3, kFingers> referencePadOffsets(const HandModel& hand, Hand side) {
  HandPose pose;
  pose.jointDeg = hand.refPostureDeg;
  const HandGeometry g = forwardKinematics(hand, side, pose);
  std::array<glm::dvec3, kFingers> out{};
  for (int f = 0; f < kFingers; ++f) out[f] = g.fingers[f].padMm;
  return out;
}

// --- inverse kinematics ------------------------------------------------------------------------
// The yaw of the digit's plane is fixed by the target's direction from the base (or, for a
// digit curled back past its base, the opposite direction); what remains is a planar 3-joint
// problem to a point (U, V), solved in stages:
//  1. theta*_2 = theta*_3 = s (the criterion's zero): |F(s)| = |T| is one equation in s (F: the
//     chain's pad with the first joint at 0); each root gives theta_1 from the angles.
//  2. Else (the tied posture breaks the first joint's limits, or no tied posture reaches):
//     over theta_1, the last two joints reach the target in closed form (two elbow branches);
//     minimise the criterion over theta_1 by a grid, then bisection to the edge of the feasible
//     set and golden-section search around the best grid point.
//  3. Else (out of reach): for each theta_1 the nearest point of the two-joint workspace is
//     on an edge of the joint box (or the fully extended arc), each an arc with a closed-form
//     nearest point; minimise over theta_1 the same way.
// All steps use fixed grids and iteration counts: the same input gives the same bits.

namespace {

struct PlanarSolution {
  double t1 = 0.0, t2 = 0.0, t3 = 0.0;  // radians
  double errorMm = kInf;
  double criterion = kInf;
};

// x - centre reduced to [-pi, pi] (as std::remainder, but inline: it runs in the solver's loops).
inline double wrapPi(double y) { return y - 2.0 * kPi * std::nearbyint(y / (2.0 * kPi)); }

double wrapNear(double x, double centre) { return centre + wrapPi(x - centre); }

bool within(const Digit& d, int j, double& x) {
  constexpr double kTol = 1e-10;
  if (x < d.loRad[j] - kTol || x > d.hiRad[j] + kTol) return false;
  x = std::clamp(x, d.loRad[j], d.hiRad[j]);
  return true;
}

// The target in the frame of the first segment, from its end (the second joint).
struct Rest {
  double u, v;
};

// With c, s the cosine and sine of the first segment's angle t1 - tilt.
Rest restOf(const Digit& d, double U, double V, double c, double s) {
  const double du = U - d.lenMm[0] * c, dv = V - d.lenMm[0] * s;
  return {c * du + s * dv, -s * du + c * dv};
}

Rest restOf(const Digit& d, double U, double V, double t1) {
  const double a1 = t1 - d.tiltRad;
  return restOf(d, U, V, std::cos(a1), std::sin(a1));
}

// The grid points of minimise1d over [lo, hi].
inline double gridPoint(double lo, double hi, int cells, int i) {
  return i == cells ? hi : lo + (hi - lo) / cells * i;
}

// Stage 2's closed form: with theta_1 given, the last two joints that reach; the lowest
// criterion of the feasible elbow branches (kInf if none).
double twoJointReach(const Digit& d, const Rest& r, double& t2, double& t3) {
  const double l2 = d.lenMm[1], e = d.effLenMm, delta = d.effAngleRad;
  const double rho2 = r.u * r.u + r.v * r.v;
  const double c = (rho2 - l2 * l2 - e * e) / (2.0 * l2 * e);
  if (c > 1.0 + 1e-12 || c < -1.0 - 1e-12) return kInf;
  const double gamma = std::acos(std::clamp(c, -1.0, 1.0));
  const double sg = std::sin(gamma);
  const double toTarget = std::atan2(r.v, r.u);
  const double mid2 = 0.5 * (d.loRad[2] + d.hiRad[2]);
  double best = kInf;
  for (double sign : {1.0, -1.0}) {
    double a3 = sign * gamma - delta;
    if (!within(d, 3, a3)) continue;
    double a2 = wrapNear(toTarget - std::atan2(e * sign * sg, l2 + e * c), mid2);
    if (!within(d, 2, a2)) continue;
    const double g = normalised(d, 2, a2) - normalised(d, 3, a3);
    if (g * g < best) {
      best = g * g;
      t2 = a2;
      t3 = a3;
    }
  }
  return best;
}

// Stage 3's inner problem: the distance from r to the last two joints' workspace, whose nearest
// point lies on one of the precomputed edge arcs (the caller has found no posture that reaches).
double twoJointNearest(const Digit& d, const Rest& r, double& t2, double& t3) {
  const double e = d.effLenMm, delta = d.effAngleRad;
  const double mid2 = 0.5 * (d.loRad[2] + d.hiRad[2]);
  const double mid3 = 0.5 * (d.loRad[3] + d.hiRad[3]);
  const double toTarget = std::atan2(r.v, r.u);
  double best = kInf;
  for (int i = 0; i < d.arcThirdCount; ++i) {
    const Digit::ArcThird& a = d.arcThird[i];
    const double a2 = std::clamp(wrapNear(toTarget - a.offsetRad, mid2), d.loRad[2], d.hiRad[2]);
    const double ang = a2 + a.offsetRad;
    const double pu = a.radiusMm * std::cos(ang) - r.u, pv = a.radiusMm * std::sin(ang) - r.v;
    const double dist = pu * pu + pv * pv;
    if (dist < best) {
      best = dist;
      t2 = a2;
      t3 = a.t3;
    }
  }
  for (const Digit::ArcSecond& a : d.arcSecond) {
    const double du = r.u - a.jointU, dv = r.v - a.jointV;
    const double a3 =
        std::clamp(wrapNear(std::atan2(dv, du) - a.t2 - delta, mid3), d.loRad[3], d.hiRad[3]);
    const double ang = a.t2 + a3 + delta;
    const double pu = e * std::cos(ang) - du, pv = e * std::sin(ang) - dv;
    const double dist = pu * pu + pv * pv;
    if (dist < best) {
      best = dist;
      t2 = a.t2;
      t3 = a3;
    }
  }
  return std::sqrt(best);
}

// Minimises f over [lo, hi]: a grid, then the feasible part of the best grid point's two
// neighbouring cells (bisection to where f becomes infinite), then golden-section search.
// grid(i) is f at gridPoint(lo, hi, cells, i).
template <class G, class F>
double minimise1d(G&& grid, F&& f, double lo, double hi, int cells, double& bestX) {
  double bestV = kInf;
  bestX = lo;
  int bestI = -1;
  const double step = (hi - lo) / cells;
  for (int i = 0; i <= cells; ++i) {
    const double x = gridPoint(lo, hi, cells, i);
    const double v = grid(i);
    if (v < bestV) {
      bestV = v;
      bestX = x;
      bestI = i;
    }
  }
  if (bestI < 0 || !(hi > lo)) return bestV;
  const double xk = bestX;
  auto edge = [&](double outer) {
    if (f(outer) < kInf) return outer;
    double in = xk, out = outer;
    for (int it = 0; it < 30; ++it) {
      const double m = 0.5 * (in + out);
      (f(m) < kInf ? in : out) = m;
    }
    return in;
  };
  double a = edge(std::max(lo, xk - step));
  double b = edge(std::min(hi, xk + step));
  auto track = [&](double x) {
    const double v = f(x);
    if (v < bestV) {
      bestV = v;
      bestX = x;
    }
    return v;
  };
  track(a);
  track(b);
  constexpr double kGolden = 0.6180339887498949;
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
  double f1 = track(x1), f2 = track(x2);
  for (int it = 0; it < 36; ++it) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kGolden * (b - a);
      f1 = track(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kGolden * (b - a);
      f2 = track(x2);
    }
  }
  return bestV;
}

// Stage 1: the tied postures. F(s) in the first segment's frame, its squared length and the
// derivative of that in s.
using Tied = Digit::TiedAt;

Tied tiedChain(const Digit& d, double s) {
  const double t2 = d.loRad[2] + s * (d.hiRad[2] - d.loRad[2]);
  const double t3 = d.loRad[3] + s * (d.hiRad[3] - d.loRad[3]);
  const double w2 = d.hiRad[2] - d.loRad[2], w23 = w2 + d.hiRad[3] - d.loRad[3];
  const double b = t2 + t3 + d.effAngleRad;
  const double c2 = std::cos(t2), s2 = std::sin(t2), cb = std::cos(b), sb = std::sin(b);
  const double l2 = d.lenMm[1], e = d.effLenMm;
  Tied t;
  t.fu = d.lenMm[0] + l2 * c2 + e * cb;
  t.fv = l2 * s2 + e * sb;
  const double du = -l2 * s2 * w2 - e * sb * w23, dv = l2 * c2 * w2 + e * cb * w23;
  t.len2 = t.fu * t.fu + t.fv * t.fv;
  t.dlen2 = 2.0 * (t.fu * du + t.fv * dv);
  return t;
}

void setSolverGrids(Digit& d) {
  for (int i = 0; i <= Digit::kTiedCells; ++i) {
    d.tiedGrid[i] = tiedChain(d, static_cast<double>(i) / Digit::kTiedCells);
  }
  for (int i = 0; i <= Digit::kReachCells; ++i) {
    const double a1 = gridPoint(d.loRad[1], d.hiRad[1], Digit::kReachCells, i) - d.tiltRad;
    d.reachCos[i] = std::cos(a1);
    d.reachSin[i] = std::sin(a1);
  }
  for (int i = 0; i <= Digit::kNearestCells; ++i) {
    const double a1 = gridPoint(d.loRad[1], d.hiRad[1], Digit::kNearestCells, i) - d.tiltRad;
    d.nearestCos[i] = std::cos(a1);
    d.nearestSin[i] = std::sin(a1);
  }
}

bool solveTied(const Digit& d, double U, double V, double refS, double refN1,
               PlanarSolution& out) {
  constexpr int kCells = Digit::kTiedCells;
  const double target2 = U * U + V * V;
  const double mid1 = 0.5 * (d.loRad[1] + d.hiRad[1]);
  bool found = false;
  double bestDist = kInf;
  double sPrev = 0.0;
  double gPrev = d.tiedGrid[0].len2 - target2;
  for (int i = 1; i <= kCells; ++i) {
    const double sCur = static_cast<double>(i) / kCells;
    const double gCur = d.tiedGrid[i].len2 - target2;
    if ((gPrev <= 0.0) != (gCur <= 0.0) || gPrev == 0.0) {
      // Safeguarded Newton inside the bracket [a, b] where g changes sign.
      double a = sPrev, b = sCur, ga = gPrev;
      double s = 0.5 * (a + b);
      for (int it = 0; it < 40; ++it) {
        const Tied t = tiedChain(d, s);
        const double g = t.len2 - target2;
        if ((g <= 0.0) == (ga <= 0.0)) {
          a = s;
          ga = g;
        } else {
          b = s;
        }
        double next = t.dlen2 != 0.0 ? s - g / t.dlen2 : 0.5 * (a + b);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        if (std::abs(next - s) < 1e-15) {
          s = next;
          break;
        }
        s = next;
      }
      const Tied t = tiedChain(d, s);
      double t1 = wrapNear(std::atan2(V, U) - std::atan2(t.fv, t.fu) + d.tiltRad, mid1);
      if (within(d, 1, t1)) {
        // Among several tied postures, the one nearest the reference posture.
        const double dist = std::abs(s - refS) + std::abs(normalised(d, 1, t1) - refN1);
        if (dist < bestDist) {
          bestDist = dist;
          out.t1 = t1;
          out.t2 = d.loRad[2] + s * (d.hiRad[2] - d.loRad[2]);
          out.t3 = d.loRad[3] + s * (d.hiRad[3] - d.loRad[3]);
          out.criterion = 0.0;
          out.errorMm = std::abs(std::sqrt(t.len2) - std::sqrt(target2));
          found = true;
        }
      }
    }
    sPrev = sCur;
    gPrev = gCur;
  }
  return found;
}

// What the solver is asked: the posture, or the nearest one where out of reach (Nearest); the
// posture where reached, else nothing (IfReached); only whether it is reached (TestOnly).
enum class Ask { Nearest, IfReached, TestOnly };

PlanarSolution solvePlanar(const Digit& d, double U, double V, double refS, double refN1, Ask ask) {
  PlanarSolution sol;
  if (solveTied(d, U, V, refS, refN1, sol)) return sol;

  constexpr int kCells = Digit::kReachCells;
  double t2 = 0.0, t3 = 0.0, t1 = 0.0;
  auto reachAt = [&](int i) {
    return twoJointReach(d, restOf(d, U, V, d.reachCos[i], d.reachSin[i]), t2, t3);
  };
  if (ask == Ask::TestOnly) {
    // The grid decides: minimise1d finds a posture exactly where a grid point reaches.
    for (int i = 0; i <= kCells; ++i) {
      if (reachAt(i) < kInf) {
        sol.errorMm = 0.0;
        return sol;
      }
    }
    return sol;
  }
  auto reach = [&](double x) { return twoJointReach(d, restOf(d, U, V, x), t2, t3); };
  const double crit = minimise1d(reachAt, reach, d.loRad[1], d.hiRad[1], kCells, t1);
  if (crit < kInf) {
    twoJointReach(d, restOf(d, U, V, t1), t2, t3);
    sol.t1 = t1;
    sol.t2 = t2;
    sol.t3 = t3;
    sol.criterion = crit;
    sol.errorMm = 0.0;
    return sol;
  }
  if (ask != Ask::Nearest) {
    sol.errorMm = kInf;
    return sol;
  }
  constexpr int kNearestCells = Digit::kNearestCells;
  auto nearestAt = [&](int i) {
    return twoJointNearest(d, restOf(d, U, V, d.nearestCos[i], d.nearestSin[i]), t2, t3);
  };
  auto nearest = [&](double x) { return twoJointNearest(d, restOf(d, U, V, x), t2, t3); };
  sol.errorMm = minimise1d(nearestAt, nearest, d.loRad[1], d.hiRad[1], kNearestCells, t1);
  twoJointNearest(d, restOf(d, U, V, t1), t2, t3);
  sol.t1 = t1;
  sol.t2 = t2;
  sol.t3 = t3;
  const double g = normalised(d, 2, t2) - normalised(d, 3, t3);
  sol.criterion = g * g;
  return sol;
}

// The yaw in [lo, hi] nearest (around the circle) to a.
double clampAngle(double a, double lo, double hi) {
  const double mid = 0.5 * (lo + hi);
  const double w = wrapNear(a, mid);
  if (w >= lo && w <= hi) return w;
  const double toLo = std::abs(wrapPi(w - lo));
  const double toHi = std::abs(wrapPi(w - hi));
  return toLo <= toHi ? lo : hi;
}

// solveStrike (Ask::Nearest); with IfReached no search for the nearest posture where the target
// is out of reach (that search is most of the cost of a miss); with TestOnly only `reached`
// is set.
StrikeIk strike(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                const glm::dvec3& targetMm, Ask ask) {
  const bool reachOnly = ask != Ask::Nearest;
  assert(finger >= 0 && finger < kFingers);
  const Digit& d = layoutFor(hand).digit[finger];
  const Placement pl = placementOf(side, pose);
  const glm::dvec3 q = pl.toLocal(targetMm) - d.baseMm;

  // The plane's yaw range from the spread limits, and the reference posture for ties.
  const double yA = d.splayRad + d.spreadSign * d.loRad[0];
  const double yB = d.splayRad + d.spreadSign * d.hiRad[0];
  const double yawLo = std::min(yA, yB), yawHi = std::max(yA, yB);
  const auto& ref = hand.refPostureDeg[finger];
  const double refS = 0.5 * (normalised(d, 2, ref[2] * kDeg) + normalised(d, 3, ref[3] * kDeg));
  const double refN1 = normalised(d, 1, ref[1] * kDeg);

  const double toward = std::atan2(q.x, q.y);
  struct Candidate {
    double yaw;
    PlanarSolution p;
    double errorMm;
  };
  auto across = [&](double yaw) { return q.x * std::cos(yaw) - q.y * std::sin(yaw); };
  auto tryYaw = [&](double yaw) {
    const double along = q.x * std::sin(yaw) + q.y * std::cos(yaw);
    Candidate c{yaw, solvePlanar(d, along, -q.z, refS, refN1, ask), 0.0};
    c.errorMm = std::hypot(across(yaw), c.p.errorMm);
    return c;
  };
  auto better = [](const Candidate& a, const Candidate& b) {
    if (std::abs(a.errorMm - b.errorMm) > 1e-9) return a.errorMm < b.errorMm;
    return a.p.criterion < b.p.criterion;
  };
  // The plane pointing at the target, or away from it (a digit curled back past its base); the
  // second only where its distance out of the plane, a bound on its error, could still win.
  constexpr double kReachMm = 0.1;
  const double yaw0 = clampAngle(toward, yawLo, yawHi);
  const double backYaw = clampAngle(toward + kPi, yawLo, yawHi);
  StrikeIk out;
  if (reachOnly && std::abs(across(yaw0)) > kReachMm && std::abs(across(backYaw)) > kReachMm) {
    out.errorMm = kInf;
    return out;
  }
  Candidate best = tryYaw(yaw0);
  if ((best.errorMm > 1e-9 || best.p.criterion > 0.0) && backYaw != best.yaw &&
      std::abs(across(backYaw)) <= best.errorMm + 1e-9 &&
      (!reachOnly || std::abs(across(backYaw)) <= kReachMm)) {
    const Candidate back = tryYaw(backYaw);
    if (better(back, best)) best = back;
  }
  if (reachOnly && best.errorMm > kReachMm) {
    out.errorMm = kInf;
    return out;
  }
  if (ask == Ask::TestOnly) {
    out.errorMm = best.errorMm;
    out.reached = true;
    return out;
  }

  out.jointDeg[0] = d.spreadSign * (best.yaw - d.splayRad) / kDeg;
  out.jointDeg[1] = best.p.t1 / kDeg;
  out.jointDeg[2] = best.p.t2 / kDeg;
  out.jointDeg[3] = best.p.t3 / kDeg;
  for (int j = 0; j < kJoints; ++j) {
    out.jointDeg[j] = std::clamp(out.jointDeg[j], hand.jointLimits[finger][j].minDeg,
                                 hand.jointLimits[finger][j].maxDeg);
  }
  HandPose solved = pose;
  solved.jointDeg[finger] = out.jointDeg;
  out.errorMm = glm::length(padPosition(hand, side, solved, finger) - targetMm);
  out.reached = out.errorMm <= kReachMm;
  return out;
}

}  // namespace

StrikeIk solveStrike(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                     const glm::dvec3& targetMm) {
  return strike(hand, side, pose, finger, targetMm, Ask::Nearest);
}

StrikeIk solveStrikeIfReached(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                              const glm::dvec3& targetMm) {
  return strike(hand, side, pose, finger, targetMm, Ask::IfReached);
}

bool reachesStrike(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                   const glm::dvec3& targetMm) {
  return strike(hand, side, pose, finger, targetMm, Ask::TestOnly).reached;
}

SegmentClosest segmentClosest(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                              const glm::dvec3& q1) {
  // Closest points of two segments (clamped parameters, both orders tried at the ends).
  const glm::dvec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-18 && e <= 1e-18) return {glm::length(r), p0, q0};
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), den = a * e - b * b;
      s = den > 1e-18 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const glm::dvec3 onP = p0 + s * d1, onQ = q0 + t * d2;
  return {glm::length(onP - onQ), onP, onQ};
}

double segmentDistance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                       const glm::dvec3& q1) {
  return segmentClosest(p0, p1, q0, q1).distance;
}

}  // namespace kenban
