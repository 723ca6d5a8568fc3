// Hand kinematics: pose parameters, forward kinematics (segment lengths, mirror symmetry,
// orientation), the reference posture against the planner's offsets for every preset, and the
// striking finger's inverse kinematics (accuracy, limits, the seed's criterion against the
// generating posture and a brute-force search, determinism, unreachable targets).
// Sections: helpers; pose parameters; forward kinematics; reference posture; inverse kinematics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/ext/matrix_transform.hpp>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "hand/kinematics.h"
#include "test_support.h"

namespace kenban {
namespace {

// --- helpers -----------------------------------------------------------------------------------

const char* const kPresetNames[] = {"adult-large", "adult-medium", "adult-small", "child-8"};

HandModel loadPreset(const std::string& name) {
  auto m = loadHandModel(test::sourceDir() / "config" / "hands" / (name + ".toml"));
  EXPECT_TRUE(m) << (m ? "" : m.error().toString());
  return m ? *m : HandModel{};
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

std::array<double, kJoints> randomJoints(const HandModel& m, int f, std::mt19937_64& rng) {
  std::array<double, kJoints> q{};
  for (int j = 0; j < kJoints; ++j) {
    q[j] = uniform(rng, m.jointLimits[f][j].minDeg, m.jointLimits[f][j].maxDeg);
  }
  return q;
}

HandPose randomPose(const HandModel& m, std::mt19937_64& rng, bool oriented = true) {
  HandPose p;
  p.rootMm = glm::dvec3(uniform(rng, 0, 1200), uniform(rng, -120, 20), uniform(rng, 20, 80));
  if (oriented) {
    p.yawDeg = uniform(rng, -40, 40);
    p.pitchDeg = uniform(rng, -25, 25);
    p.rollDeg = uniform(rng, -25, 25);
  }
  for (int f = 0; f < kFingers; ++f) p.jointDeg[f] = randomJoints(m, f, rng);
  return p;
}

double normalised(const HandModel& m, int f, int j, double deg) {
  const JointRange& r = m.jointLimits[f][j];
  return (deg - r.minDeg) / (r.maxDeg - r.minDeg);
}

// The seed's criterion (theta*_2 - theta*_3)^2.
double criterion(const HandModel& m, int f, const std::array<double, kJoints>& q) {
  const double d = normalised(m, f, 2, q[2]) - normalised(m, f, 3, q[3]);
  return d * d;
}

bool insideLimits(const HandModel& m, int f, const std::array<double, kJoints>& q) {
  for (int j = 0; j < kJoints; ++j) {
    if (q[j] < m.jointLimits[f][j].minDeg || q[j] > m.jointLimits[f][j].maxDeg) return false;
  }
  return true;
}

// The three moving segments of a digit, base to tip (the thumb has no middle phalanx).
std::array<double, 3> chainLengths(const HandModel& m, int f) {
  const auto& s = m.segmentMm[f];
  return f == 0 ? std::array<double, 3>{s[0], s[1], s[3]} : std::array<double, 3>{s[1], s[2], s[3]};
}

// Distance between two segments by ternary search (the distance from a point moving along one
// segment to the other segment is convex in the point's parameter).
double pointSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double l2 = glm::dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

double segmentGap(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                  const glm::dvec3& q1) {
  double lo = 0.0, hi = 1.0;
  auto f = [&](double s) { return pointSegment(p0 + s * (p1 - p0), q0, q1); };
  for (int it = 0; it < 200; ++it) {
    const double a = lo + (hi - lo) / 3, b = hi - (hi - lo) / 3;
    if (f(a) <= f(b)) {
      hi = b;
    } else {
      lo = a;
    }
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))});
}

// Every point of a hand's geometry, in a fixed order.
std::vector<glm::dvec3> points(const HandGeometry& g) {
  std::vector<glm::dvec3> v;
  for (const FingerGeometry& f : g.fingers) {
    for (const glm::dvec3& p : f.jointMm) v.push_back(p);
    v.push_back(f.padMm);
  }
  return v;
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

// --- pose parameters ---------------------------------------------------------------------------

TEST(PoseParams, NamesAreTheTwentySixInOrder) {
  std::vector<std::string> want = {"hand_x_mm", "hand_y_mm", "hand_z_mm",
                                   "yaw_deg",   "pitch_deg", "roll_deg"};
  for (int f = 1; f <= 5; ++f) {
    for (int j = 0; j <= 3; ++j) {
      want.push_back("f" + std::to_string(f) + "_j" + std::to_string(j) + "_deg");
    }
  }
  const auto& names = poseParamNames();
  ASSERT_EQ(names.size(), want.size());
  ASSERT_EQ(kPoseParams, 26);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(names[i], want[i]) << i;
}

TEST(PoseParams, RoundTripKeepsEveryValueInItsNamedPlace) {
  std::mt19937_64 rng(11);
  const HandModel& m = defaultHandModel();
  for (int trial = 0; trial < 20; ++trial) {
    const HandPose p = randomPose(m, rng);
    const auto v = p.toParams();
    EXPECT_EQ(v[0], p.rootMm.x);
    EXPECT_EQ(v[1], p.rootMm.y);
    EXPECT_EQ(v[2], p.rootMm.z);
    EXPECT_EQ(v[3], p.yawDeg);
    EXPECT_EQ(v[4], p.pitchDeg);
    EXPECT_EQ(v[5], p.rollDeg);
    for (int f = 0; f < kFingers; ++f) {
      for (int j = 0; j < kJoints; ++j) EXPECT_EQ(v[6 + 4 * f + j], p.jointDeg[f][j]);
    }
    const HandPose back = HandPose::fromParams(v);
    EXPECT_EQ(back.toParams(), v);
    EXPECT_EQ(back.rootMm, p.rootMm);
    EXPECT_EQ(back.jointDeg, p.jointDeg);
  }
}

// --- forward kinematics ------------------------------------------------------------------------

TEST(ForwardKinematics, SegmentLengthsHoldForAnyJointAngles) {
  std::mt19937_64 rng(12);
  for (const char* name : kPresetNames) {
    SCOPED_TRACE(name);
    const HandModel m = loadPreset(name);
    for (Hand side : {Hand::Right, Hand::Left}) {
      for (int trial = 0; trial < 100; ++trial) {
        HandPose p = randomPose(m, rng);
        // Far outside the limits too: lengths do not depend on the angles.
        for (auto& finger : p.jointDeg) {
          for (double& a : finger) a = uniform(rng, -120, 200);
        }
        const HandGeometry g = forwardKinematics(m, side, p);
        EXPECT_EQ(g.wristMm, p.rootMm);
        for (int f = 0; f < kFingers; ++f) {
          const FingerGeometry& fg = g.fingers[f];
          const auto len = chainLengths(m, f);
          for (int s = 0; s < 3; ++s) {
            EXPECT_NEAR(glm::length(fg.jointMm[s + 1] - fg.jointMm[s]), len[s], 1e-9) << f << s;
          }
          if (f > 0) {  // the knuckle sits at the end of the metacarpal from the wrist
            EXPECT_NEAR(glm::length(fg.jointMm[0] - g.wristMm), m.segmentMm[f][0], 1e-9) << f;
          }
          // The pad is on the distal capsule's surface, and padPosition agrees.
          EXPECT_NEAR(glm::length(fg.padMm - fg.jointMm[3]), fg.radiusMm[2], 1e-9) << f;
          expectNear(padPosition(m, side, p, f), fg.padMm, 1e-12, "padPosition");
        }
      }
    }
  }
}

TEST(ForwardKinematics, LeftHandIsTheMirrorImageOfTheRightHand) {
  std::mt19937_64 rng(13);
  const HandModel m = loadPreset("adult-small");
  for (int trial = 0; trial < 200; ++trial) {
    const HandPose p = randomPose(m, rng);
    const HandGeometry r = forwardKinematics(m, Hand::Right, p);
    const HandGeometry l = forwardKinematics(m, Hand::Left, p);
    const auto pr = points(r), pl = points(l);
    for (std::size_t i = 0; i < pr.size(); ++i) {
      const glm::dvec3 mirrored(2.0 * p.rootMm.x - pr[i].x, pr[i].y, pr[i].z);
      expectNear(pl[i], mirrored, 1e-9, "point " + std::to_string(i));
    }
    for (int f = 0; f < kFingers; ++f) EXPECT_EQ(l.fingers[f].radiusMm, r.fingers[f].radiusMm);
  }
  // And the thumb lies toward -x for the right hand, +x for the left.
  HandPose ref;
  ref.jointDeg = m.refPostureDeg;
  EXPECT_LT(forwardKinematics(m, Hand::Right, ref).fingers[0].padMm.x, 0.0);
  EXPECT_GT(forwardKinematics(m, Hand::Left, ref).fingers[0].padMm.x, 0.0);
}

// R = Rz(yaw) * Rx(pitch) * Ry(roll) built from glm's axis rotations: pitch tips +y down
// (a negative turn about +x), roll lowers +x (a positive turn about +y).
glm::dmat3 expectedRotation(double yawDeg, double pitchDeg, double rollDeg) {
  const double k = std::numbers::pi / 180.0;
  const glm::dmat4 id(1.0);
  const glm::dmat4 rz = glm::rotate(id, yawDeg * k, glm::dvec3(0, 0, 1));
  const glm::dmat4 rx = glm::rotate(id, -pitchDeg * k, glm::dvec3(1, 0, 0));
  const glm::dmat4 ry = glm::rotate(id, rollDeg * k, glm::dvec3(0, 1, 0));
  return glm::dmat3(rz * rx * ry);
}

TEST(ForwardKinematics, OrientationTurnsTheHandRigidlyAboutTheWrist) {
  std::mt19937_64 rng(14);
  const HandModel& m = defaultHandModel();
  for (int trial = 0; trial < 200; ++trial) {
    const HandPose p = randomPose(m, rng);
    HandPose flat = p;
    flat.yawDeg = flat.pitchDeg = flat.rollDeg = 0.0;
    const glm::dmat3 r = expectedRotation(p.yawDeg, p.pitchDeg, p.rollDeg);
    const auto turned = points(forwardKinematics(m, Hand::Right, p));
    const auto still = points(forwardKinematics(m, Hand::Right, flat));
    for (std::size_t i = 0; i < turned.size(); ++i) {
      expectNear(turned[i], p.rootMm + r * (still[i] - p.rootMm), 1e-9, std::to_string(i));
    }
  }
}

TEST(ForwardKinematics, OrientationSigns) {
  const HandModel& m = defaultHandModel();
  HandPose base;
  base.rootMm = glm::dvec3(500, -80, 60);
  base.jointDeg = m.refPostureDeg;
  for (Hand side : {Hand::Right, Hand::Left}) {
    SCOPED_TRACE(handName(side));
    const double thumbward = side == Hand::Right ? -1.0 : 1.0;
    const HandGeometry g0 = forwardKinematics(m, side, base);

    HandPose pitched = base;
    pitched.pitchDeg = 20;
    const HandGeometry gp = forwardKinematics(m, side, pitched);
    for (int f = 0; f < kFingers; ++f) {
      EXPECT_LT(gp.fingers[f].jointMm[3].z, g0.fingers[f].jointMm[3].z - 5) << f;
      EXPECT_LT(gp.fingers[f].padMm.z, g0.fingers[f].padMm.z - 5) << f;
    }

    // Yaw 90: what pointed along +y points along -x for the right hand (toward its thumb), along
    // +x for the left hand (the mirror image, toward its thumb too).
    HandPose yawed = base;
    yawed.yawDeg = 90;
    const auto p0 = points(g0), py = points(forwardKinematics(m, side, yawed));
    for (std::size_t i = 0; i < p0.size(); ++i) {
      const glm::dvec3 d0 = p0[i] - base.rootMm, dy = py[i] - base.rootMm;
      EXPECT_NEAR(dy.x, thumbward * d0.y, 1e-9) << i;
      EXPECT_NEAR(dy.y, -thumbward * d0.x, 1e-9) << i;
      EXPECT_NEAR(dy.z, d0.z, 1e-9) << i;
    }
    const glm::dvec3 middlePad = forwardKinematics(m, side, yawed).fingers[2].padMm;
    EXPECT_LT(thumbward * (base.rootMm.x - middlePad.x), -100.0);

    // Roll: positive lowers the little-finger side and raises the thumb side, for both hands.
    HandPose rolled = base;
    rolled.rollDeg = 20;
    const HandGeometry gr = forwardKinematics(m, side, rolled);
    EXPECT_LT(gr.fingers[4].padMm.z, g0.fingers[4].padMm.z - 3);
    EXPECT_GT(gr.fingers[0].padMm.z, g0.fingers[0].padMm.z + 3);
  }
}

TEST(ForwardKinematics, ADifferentModelIsNotServedStaleGeometry) {
  const HandModel& a = defaultHandModel();
  HandModel b = a;
  b.segmentMm[2][3] += 5.0;
  HandPose p;
  p.jointDeg = a.refPostureDeg;
  const HandGeometry ga = forwardKinematics(a, Hand::Right, p);
  const HandGeometry gb = forwardKinematics(b, Hand::Right, p);
  EXPECT_NEAR(glm::length(gb.fingers[2].jointMm[3] - gb.fingers[2].jointMm[2]), 24.548, 1e-9);
  EXPECT_GT(glm::length(gb.fingers[2].padMm - ga.fingers[2].padMm), 1.0);
  const HandGeometry again = forwardKinematics(a, Hand::Right, p);
  EXPECT_EQ(std::memcmp(&again, &ga, sizeof again), 0);
}

// --- reference posture ---------------------------------------------------------------------------

TEST(ReferencePosture, PadsMatchThePlannerOffsetsAndSitOnTheKeys) {
  for (const char* name : kPresetNames) {
    SCOPED_TRACE(name);
    const HandModel m = loadPreset(name);
    const auto pads = referencePadOffsets(m, Hand::Right);
    const auto padsLeft = referencePadOffsets(m, Hand::Left);
    HandPose ref;
    ref.jointDeg = m.refPostureDeg;
    const HandGeometry g = forwardKinematics(m, Hand::Right, ref);
    for (int f = 0; f < kFingers; ++f) {
      SCOPED_TRACE(fingerKey(f));
      expectNear(pads[f], g.fingers[f].padMm, 1e-12, "FK at the reference posture");
      expectNear(padsLeft[f], glm::dvec3(-pads[f].x, pads[f].y, pads[f].z), 1e-9, "left");
      // Laterally where the planner puts the fingertips (relative to the middle finger).
      EXPECT_NEAR(pads[f].x - pads[2].x, m.refOffsetMm[f], 8.0);
      // Below and ahead of the wrist, all at one height (resting on the keys), facing down.
      EXPECT_LT(pads[f].z, -0.1 * m.handLengthMm);
      EXPECT_GT(pads[f].y, 0.4 * m.handLengthMm);
      EXPECT_NEAR(pads[f].z, pads[2].z, 0.5);
      const FingerGeometry& fg = g.fingers[f];
      const glm::dvec3 out = glm::normalize(fg.padMm - fg.jointMm[3]);
      EXPECT_LT(out.z, -0.999) << "the pad faces down";
      EXPECT_GE(glm::dot(out, fg.jointMm[3] - fg.jointMm[2]), 0.0) << "on the round end";
      if (f > 0) {
        // The thumb strikes nearer the player than the long fingers (the little finger, short and
        // set back on the hand, strikes about as near).
        if (f < 4) {
          EXPECT_LT(pads[0].y, pads[f].y) << "the thumb strikes nearer the player";
        }
        EXPECT_LT(pads[f - 1].x, pads[f].x) << "thumb..little along +x";
        EXPECT_GT(padsLeft[f - 1].x, padsLeft[f].x) << "left: thumb..little along -x";
      }
    }
    EXPECT_GT(pads[2].y - pads[0].y, 0.08 * m.handLengthMm);
  }
}

TEST(ReferencePosture, CapsulesOfDifferentFingersDoNotIntersect) {
  for (const char* name : kPresetNames) {
    SCOPED_TRACE(name);
    const HandModel m = loadPreset(name);
    HandPose ref;
    ref.jointDeg = m.refPostureDeg;
    const HandGeometry g = forwardKinematics(m, Hand::Right, ref);
    for (int a = 0; a < kFingers; ++a) {
      for (int b = a + 1; b < kFingers; ++b) {
        for (int sa = 0; sa < 3; ++sa) {
          for (int sb = 0; sb < 3; ++sb) {
            const FingerGeometry& fa = g.fingers[a];
            const FingerGeometry& fb = g.fingers[b];
            const double gap = segmentGap(fa.jointMm[sa], fa.jointMm[sa + 1], fb.jointMm[sb],
                                          fb.jointMm[sb + 1]);
            EXPECT_GT(gap, fa.radiusMm[sa] + fb.radiusMm[sb])
                << fingerKey(a) << " " << sa << " / " << fingerKey(b) << " " << sb;
          }
        }
      }
    }
  }
}

TEST(ReferencePosture, CapsuleRadiiFitTheHandSize) {
  const HandModel m = defaultHandModel();
  HandPose ref;
  ref.jointDeg = m.refPostureDeg;
  const HandGeometry g = forwardKinematics(m, Hand::Right, ref);
  for (int f = 0; f < kFingers; ++f) {
    const auto& r = g.fingers[f].radiusMm;
    for (double x : r) EXPECT_GE(x, 4.5) << fingerKey(f);
    EXPECT_GE(r[1], r[2]) << fingerKey(f);  // tapering toward the tip
    if (f >= 1 && f <= 3) {
      EXPECT_NEAR(r[2], 7.0, 0.5) << fingerKey(f);
    }
    if (f >= 1) {
      EXPECT_GT(g.fingers[0].radiusMm[2], r[2]) << "the thumb is thicker";
    }
    // Neighbouring fingertips one white key apart do not overlap.
    EXPECT_LT(2.0 * r[2], 23.5);
  }
  // Radii grow with the hand.
  const HandModel child = loadPreset("child-8"), large = loadPreset("adult-large");
  const HandGeometry gc = forwardKinematics(child, Hand::Right, ref);
  const HandGeometry gl = forwardKinematics(large, Hand::Right, ref);
  for (int f = 0; f < kFingers; ++f) {
    for (int s = 0; s < 3; ++s) EXPECT_LT(gc.fingers[f].radiusMm[s], gl.fingers[f].radiusMm[s]);
  }
}

// --- inverse kinematics --------------------------------------------------------------------------

TEST(StrikeIk, ReachesTargetsMadeByForwardKinematicsWithTheBestCriterion) {
  std::mt19937_64 rng(15);
  int untied = 0, tied = 0;
  for (const char* name : {"adult-medium", "child-8"}) {
    SCOPED_TRACE(name);
    const HandModel m = loadPreset(name);
    for (Hand side : {Hand::Right, Hand::Left}) {
      for (int f = 0; f < kFingers; ++f) {
        for (int trial = 0; trial < 300; ++trial) {
          HandPose p = randomPose(m, rng);
          const auto gen = p.jointDeg[f];
          const glm::dvec3 target = padPosition(m, side, p, f);
          p.jointDeg[f] = m.refPostureDeg[f];  // the solver must not see the generating angles
          const StrikeIk ik = solveStrike(m, side, p, f, target);
          SCOPED_TRACE(testing::Message() << handName(side) << " finger " << f << " gen " << gen[0]
                                          << " " << gen[1] << " " << gen[2] << " " << gen[3]);
          ASSERT_TRUE(ik.reached);
          EXPECT_LE(ik.errorMm, 1e-6);
          EXPECT_TRUE(insideLimits(m, f, ik.jointDeg));
          HandPose solved = p;
          solved.jointDeg[f] = ik.jointDeg;
          EXPECT_NEAR(glm::length(padPosition(m, side, solved, f) - target), ik.errorMm, 1e-12);
          EXPECT_LE(criterion(m, f, ik.jointDeg), criterion(m, f, gen) + 1e-6);
          (criterion(m, f, ik.jointDeg) > 1e-9 ? untied : tied) += 1;
        }
      }
    }
  }
  // Both kinds of optimum occur: the tied posture, and one held off it by the first joint's
  // limits.
  EXPECT_GT(tied, 1000);
  EXPECT_GT(untied, 50);
}

// Brute force, independent of the solver's method: the third joint on a fine grid, the first two
// flexion joints by Gauss-Newton from a grid of starts, keeping exact reaches inside the limits.
double bruteForceCriterion(const HandModel& m, Hand side, HandPose p, int f, const glm::dvec3& t,
                           double spreadDeg) {
  const auto& l = m.jointLimits[f];
  double best = 1e9;
  auto pad = [&](double a, double b, double c) {
    p.jointDeg[f] = {spreadDeg, a, b, c};
    return padPosition(m, side, p, f);
  };
  for (double c = l[3].minDeg; c <= l[3].maxDeg + 1e-9; c += 0.2) {
    for (int i1 = 0; i1 <= 4; ++i1) {
      for (int i2 = 0; i2 <= 4; ++i2) {
        double a = l[1].minDeg + (l[1].maxDeg - l[1].minDeg) * i1 / 4;
        double b = l[2].minDeg + (l[2].maxDeg - l[2].minDeg) * i2 / 4;
        for (int it = 0; it < 30; ++it) {
          const glm::dvec3 r = pad(a, b, c) - t;
          if (glm::length(r) < 1e-10) break;
          const double h = 1e-6;
          const glm::dvec3 ja = (pad(a + h, b, c) - pad(a - h, b, c)) / (2 * h);
          const glm::dvec3 jb = (pad(a, b + h, c) - pad(a, b - h, c)) / (2 * h);
          const double a11 = glm::dot(ja, ja), a12 = glm::dot(ja, jb), a22 = glm::dot(jb, jb);
          const double g1 = glm::dot(ja, r), g2 = glm::dot(jb, r);
          const double det = a11 * a22 - a12 * a12;
          if (std::abs(det) < 1e-12) break;
          const double da = -(a22 * g1 - a12 * g2) / det, db = -(-a12 * g1 + a11 * g2) / det;
          const double scale = std::min(1.0, 10.0 / std::max(std::abs(da), std::abs(db)));
          a += scale * da;
          b += scale * db;
        }
        if (glm::length(pad(a, b, c) - t) > 1e-6) continue;
        if (a < l[1].minDeg || a > l[1].maxDeg || b < l[2].minDeg || b > l[2].maxDeg) continue;
        best = std::min(best, criterion(m, f, {spreadDeg, a, b, c}));
      }
    }
  }
  return best;
}

TEST(StrikeIk, NoWorseThanABruteForceSearch) {
  std::mt19937_64 rng(16);
  const HandModel& m = defaultHandModel();
  int checkedUntied = 0, checkedTied = 0;
  for (int trial = 0; trial < 400 && (checkedUntied < 5 || checkedTied < 2); ++trial) {
    const int f = trial % kFingers;
    const Hand side = trial % 2 ? Hand::Left : Hand::Right;
    HandPose p = randomPose(m, rng);
    const auto gen = p.jointDeg[f];
    const glm::dvec3 target = padPosition(m, side, p, f);
    const StrikeIk ik = solveStrike(m, side, p, f, target);
    ASSERT_TRUE(ik.reached);
    const double c = criterion(m, f, ik.jointDeg);
    if (c > 1e-6 ? checkedUntied >= 5 : checkedTied >= 2) continue;
    (c > 1e-6 ? checkedUntied : checkedTied) += 1;
    const double brute = bruteForceCriterion(m, side, p, f, target, gen[0]);
    EXPECT_LE(c, brute + 1e-6) << "finger " << f << " solver " << c << " brute " << brute;
    EXPECT_LT(brute, 1.0) << "the brute force finds the generating posture's neighbourhood";
  }
  EXPECT_EQ(checkedUntied, 5);
  EXPECT_EQ(checkedTied, 2);
}

TEST(StrikeIk, SameInputSameBits) {
  std::mt19937_64 rng(17);
  const HandModel& a = defaultHandModel();
  const HandModel b = loadPreset("adult-large");
  struct Case {
    HandPose pose;
    Hand side;
    int finger;
    glm::dvec3 target;
  };
  std::vector<Case> cases;
  for (int i = 0; i < 60; ++i) {
    const HandPose p = randomPose(a, rng);
    const int f = i % kFingers;
    glm::dvec3 t = padPosition(a, Hand::Right, p, f);
    if (i % 3 == 2) t += glm::dvec3(uniform(rng, -60, 60), uniform(rng, -60, 60), -80);
    cases.push_back({p, i % 2 ? Hand::Left : Hand::Right, f, t});
  }
  std::vector<StrikeIk> first;
  for (const Case& c : cases) first.push_back(solveStrike(a, c.side, c.pose, c.finger, c.target));
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    solveStrike(b, c.side, c.pose, c.finger, c.target);  // another model in between
    const StrikeIk again = solveStrike(a, c.side, c.pose, c.finger, c.target);
    EXPECT_EQ(std::memcmp(&again.jointDeg, &first[i].jointDeg, sizeof again.jointDeg), 0) << i;
    EXPECT_EQ(std::memcmp(&again.errorMm, &first[i].errorMm, sizeof again.errorMm), 0) << i;
    EXPECT_EQ(again.reached, first[i].reached) << i;
  }
}

// The best pad distance over a coarse grid of all four joints.
double gridNearest(const HandModel& m, Hand side, HandPose p, int f, const glm::dvec3& t) {
  constexpr int kSteps = 12;
  const auto& l = m.jointLimits[f];
  auto at = [&](int j, int k) { return l[j].minDeg + (l[j].maxDeg - l[j].minDeg) * k / kSteps; };
  double best = 1e18;
  for (int i0 = 0; i0 <= kSteps; ++i0) {
    for (int i1 = 0; i1 <= kSteps; ++i1) {
      for (int i2 = 0; i2 <= kSteps; ++i2) {
        for (int i3 = 0; i3 <= kSteps; ++i3) {
          p.jointDeg[f] = {at(0, i0), at(1, i1), at(2, i2), at(3, i3)};
          best = std::min(best, glm::length(padPosition(m, side, p, f) - t));
        }
      }
    }
  }
  return best;
}

TEST(StrikeIk, UnreachableTargetsGiveTheNearestPad) {
  std::mt19937_64 rng(18);
  const HandModel& m = defaultHandModel();
  int cases = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int f = trial % kFingers;
    const Hand side = trial % 2 ? Hand::Left : Hand::Right;
    HandPose p = randomPose(m, rng, trial % 3 != 0);
    const HandGeometry g = forwardKinematics(m, side, p);
    glm::dvec3 target;
    switch (trial % 3) {
      case 0:  // anywhere far off
        target = p.rootMm + glm::dvec3(uniform(rng, -250, 250), uniform(rng, -150, 300),
                                       uniform(rng, -200, 100));
        break;
      case 1: {  // just beyond the straight finger's reach
        HandPose straight = p;
        straight.jointDeg[f] = {0.0, 0.0, 0.0, 0.0};
        const glm::dvec3 pad = padPosition(m, side, straight, f);
        target = pad + 15.0 * glm::normalize(pad - g.fingers[f].jointMm[0]);
        break;
      }
      default: {  // within the finger's length but straight out sideways, beyond its spread
        const glm::dvec3 littleward =
            glm::normalize(g.fingers[4].jointMm[0] - g.fingers[1].jointMm[0]);
        const double out = f <= 2 ? -1.0 : 1.0;
        target = g.fingers[f].jointMm[0] + 60.0 * out * littleward;
        break;
      }
    }
    const StrikeIk ik = solveStrike(m, side, p, f, target);
    SCOPED_TRACE(testing::Message() << "trial " << trial << " finger " << f);
    EXPECT_FALSE(ik.reached);
    EXPECT_GT(ik.errorMm, 0.1);
    EXPECT_TRUE(insideLimits(m, f, ik.jointDeg));
    HandPose solved = p;
    solved.jointDeg[f] = ik.jointDeg;
    EXPECT_NEAR(glm::length(padPosition(m, side, solved, f) - target), ik.errorMm, 1e-12);
    EXPECT_LE(ik.errorMm, gridNearest(m, side, p, f, target) + 1e-9);
    ++cases;
  }
  EXPECT_EQ(cases, 30);
}

// The cheap reach test answers as the full solver does, on targets made by forward kinematics
// (reachable), nudged a little (at the edge) and thrown far off (out of reach).
TEST(StrikeIk, ReachTestAgreesWithTheSolver) {
  std::mt19937_64 rng(29);
  const HandModel& m = defaultHandModel();
  int reached = 0, missed = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int f = trial % kFingers;
    const Hand side = trial % 2 ? Hand::Left : Hand::Right;
    HandPose p = randomPose(m, rng, true);
    HandPose q = randomPose(m, rng, true);
    q.rootMm = p.rootMm;
    q.yawDeg = p.yawDeg;
    q.pitchDeg = p.pitchDeg;
    q.rollDeg = p.rollDeg;
    glm::dvec3 target = padPosition(m, side, q, f);
    if (trial % 3 == 1) target += glm::dvec3(uniform(rng, -8, 8), uniform(rng, -8, 8), uniform(rng, -8, 8));
    if (trial % 3 == 2) target += glm::dvec3(uniform(rng, -120, 120), uniform(rng, -120, 120), uniform(rng, -60, 60));
    const StrikeIk fullIk = solveStrike(m, side, p, f, target);
    const bool full = fullIk.reached;
    SCOPED_TRACE(testing::Message() << "trial " << trial << " finger " << f);
    EXPECT_EQ(reachesStrike(m, side, p, f, target), full);
    // The posture without the search: the same where it reaches.
    const StrikeIk cheap = solveStrikeIfReached(m, side, p, f, target);
    EXPECT_EQ(cheap.reached, reachesStrike(m, side, p, f, target));
    if (cheap.reached && full) {
      for (int j = 0; j < kJoints; ++j) EXPECT_EQ(cheap.jointDeg[j], fullIk.jointDeg[j]);
    }
    (full ? reached : missed) += 1;
  }
  // Both answers occur often enough for the agreement to mean something.
  EXPECT_GT(reached, 150);
  EXPECT_GT(missed, 150);
}

}  // namespace
}  // namespace kenban
