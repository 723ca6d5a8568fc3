// Motion generation: the seed's following-finger formula, and planned motion of lines and chords
// that the check measures as played (keys pressed at their onsets, frame F1, joint limits).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "fingering/planner.h"
#include "motion/check.h"
#include "motion/motion.h"
#include "test_support.h"

namespace kenban {
namespace {

TEST(FollowingPosture, IsTheSeedFormula) {
  const HandModel& h = defaultHandModel();
  for (double m : {0.0, 0.3, 1.0}) {
    for (int f = 0; f < kFingers; ++f) {
      const auto p = followingPosture(h, f, m);
      for (int j = 0; j < kJoints; ++j) {
        const double b = h.followB[f][j];
        const double want =
            b * (m * h.drawnInDeg[f][j] + (1 - m) * h.spreadOutDeg[f][j]) + (1 - b) * h.refPostureDeg[f][j];
        EXPECT_DOUBLE_EQ(p[j], want);
      }
    }
  }
  // m = 0 gives the spread-out end, m = 1 the drawn-in end, for a joint that follows fully.
  HandModel g = h;
  g.followB[1][0] = 1.0;
  EXPECT_DOUBLE_EQ(followingPosture(g, 1, 0.0)[0], g.spreadOutDeg[1][0]);
  EXPECT_DOUBLE_EQ(followingPosture(g, 1, 1.0)[0], g.drawnInDeg[1][0]);
}

Piece line(const std::vector<int>& pitches, Hand hand, double dt, double t0 = 0.5) {
  Piece p;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    Note n;
    n.onsetSec = t0 + i * dt;
    n.offsetSec = n.onsetSec + dt;
    n.pitch = pitches[i];
    n.hand = hand;
    p.notes.push_back(n);
  }
  return p;
}

MotionCheckReport planAndCheck(const Piece& p, Motion* out = nullptr) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult r = planFingering(p, kb, hand);
  const Motion m = planMotion(p, r.finger, kb, hand);
  if (out) *out = m;
  return checkMotion(p, r.finger, kb, hand, m);
}

TEST(Motion, AScaleInEachHandIsPlayedKeyByKey) {
  const std::vector<int> up = {60, 62, 64, 65, 67, 69, 71, 72, 74, 76, 77, 79, 81, 83, 84};
  for (Hand h : {Hand::Right, Hand::Left}) {
    std::vector<int> ps = up;
    if (h == Hand::Left) for (int& x : ps) x -= 24;
    for (double dt : {0.5, 0.25}) {
      Motion m;
      const MotionCheckReport r = planAndCheck(line(ps, h, dt), &m);
      EXPECT_EQ(r.notesAccurate, r.notes) << handName(h) << " dt " << dt
                                          << (r.inaccurate.empty() ? "" : ": " + r.inaccurate[0]);
      EXPECT_GE(r.f1, 0.98) << handName(h) << " dt " << dt;
      EXPECT_EQ(r.jointViolations, 0);
      for (const NoteStrike& s : m.strikes) {
        EXPECT_TRUE(s.planned);
        EXPECT_LE(s.ikErrorMm, 0.1);
      }
      // The frames cover the piece, one per 1/120 s, and the other hand has none.
      EXPECT_NEAR(m.frameTimes[1] - m.frameTimes[0], 1.0 / 120.0, 1e-12);
      EXPECT_EQ((h == Hand::Right ? m.left : m.right).used, false);
    }
  }
}

TEST(Motion, AChordIsPressedTogether) {
  Piece p;
  for (int k = 0; k < 3; ++k) {
    for (int pitch : {60, 64, 67}) {
      Note n;
      n.onsetSec = 0.5 + k * 1.0;
      n.offsetSec = n.onsetSec + 0.8;
      n.pitch = pitch;
      n.hand = Hand::Right;
      p.notes.push_back(n);
    }
  }
  const MotionCheckReport r = planAndCheck(p);
  EXPECT_EQ(r.notesAccurate, 9) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_GE(r.f1, 0.98);
  EXPECT_EQ(r.jointViolations, 0);
}

TEST(Motion, NotesOffTheKeyboardAreReportedNotPlayed) {
  Piece p = line({60, 20, 62}, Hand::Right, 0.5);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const std::vector<int> fingers = {1, 2, 2};
  const Motion m = planMotion(p, fingers, kb, hand);
  EXPECT_FALSE(m.strikes[1].planned);
  EXPECT_TRUE(m.strikes[0].planned);
  ASSERT_FALSE(m.notesOfConcern.empty());
  EXPECT_NE(m.notesOfConcern[0].find("outside the keyboard"), std::string::npos);
}

TEST(MotionCheck, KeyUnderFindsWhiteAndBlackKeys) {
  const Keyboard kb;
  const KeyGeometry& c4 = kb.key(60);
  const KeyGeometry& cs4 = kb.key(61);
  EXPECT_EQ(keyUnder(kb, c4.lateralMm, 20.0), 60);
  EXPECT_EQ(keyUnder(kb, cs4.lateralMm, 100.0), 61);  // over the black key's length
  EXPECT_EQ(keyUnder(kb, cs4.lateralMm, 20.0), cs4.lateralMm < c4.lateralMm + 11.75 ? 60 : 62);
  EXPECT_EQ(keyUnder(kb, c4.lateralMm, -5.0), -1);
  EXPECT_EQ(keyUnder(kb, -50.0, 20.0), -1);
}

TEST(MotionCheck, SegmentDistance) {
  const glm::dvec3 a(0, 0, 0), b(10, 0, 0);
  EXPECT_DOUBLE_EQ(segmentDistance(a, b, {5, 3, 0}, {5, 3, 10}), 3.0);     // crossing above
  EXPECT_DOUBLE_EQ(segmentDistance(a, b, {13, 4, 0}, {20, 4, 0}), 5.0);    // beyond the end
  EXPECT_DOUBLE_EQ(segmentDistance(a, b, {0, 2, 0}, {10, 2, 0}), 2.0);     // parallel
  EXPECT_DOUBLE_EQ(segmentDistance(a, a, {3, 4, 0}, {3, 4, 0}), 5.0);      // points
}

// The spread ranges the motion plans with are the model's, narrowed to where a finger clears its
// neighbours turned away from it: at each narrowed end it still clears them, one step further it
// would touch one of them whatever way that neighbour turns.
TEST(Motion, SpreadRangesAreNarrowedToWhereNeighboursClear) {
  const HandModel& h = defaultHandModel();
  const HandModel m = withCollisionFreeSpreads(h);
  auto bestGap = [&](int f, double spread, int n) {
    double best = -1e9;
    for (double lim : {h.jointLimits[n][0].minDeg, h.jointLimits[n][0].maxDeg}) {
      HandPose p;
      p.jointDeg = h.refPostureDeg;
      p.jointDeg[f][0] = spread;
      p.jointDeg[n][0] = lim;
      const HandGeometry g = forwardKinematics(h, Hand::Right, p);
      double gap = 1e9;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          gap = std::min(gap, segmentDistance(g.fingers[f].jointMm[a], g.fingers[f].jointMm[a + 1],
                                              g.fingers[n].jointMm[b], g.fingers[n].jointMm[b + 1]) -
                                  g.fingers[f].radiusMm[a] - g.fingers[n].radiusMm[b]);
        }
      }
      best = std::max(best, gap);
    }
    return best;
  };
  int narrowed = 0;
  for (int f = 1; f < kFingers; ++f) {
    const JointRange& was = h.jointLimits[f][0];
    const JointRange& now = m.jointLimits[f][0];
    EXPECT_GE(now.minDeg, was.minDeg);
    EXPECT_LE(now.maxDeg, was.maxDeg);
    EXPECT_LE(now.minDeg, h.refPostureDeg[f][0]);
    EXPECT_GE(now.maxDeg, h.refPostureDeg[f][0]);
    for (int n : {f - 1, f + 1}) {
      if (n < 1 || n >= kFingers) continue;
      EXPECT_GE(bestGap(f, now.minDeg, n), 0.0) << "finger " << f + 1 << " beside " << n + 1;
      EXPECT_GE(bestGap(f, now.maxDeg, n), 0.0) << "finger " << f + 1 << " beside " << n + 1;
    }
    for (double end : {now.minDeg - 1.0, now.maxDeg + 1.0}) {
      if (end < was.minDeg || end > was.maxDeg) continue;
      ++narrowed;
      double worst = 1e9;
      for (int n : {f - 1, f + 1}) {
        if (n >= 1 && n < kFingers) worst = std::min(worst, bestGap(f, end, n));
      }
      EXPECT_LT(worst, 0.3) << "finger " << f + 1 << " could turn further, to " << end;
    }
  }
  EXPECT_GE(narrowed, 1);  // the ring finger toward the middle finger, at least
  // The other joints and the thumb keep their ranges.
  for (int f = 0; f < kFingers; ++f) {
    for (int j = f == 0 ? 0 : 1; j < kJoints; ++j) {
      EXPECT_EQ(m.jointLimits[f][j].minDeg, h.jointLimits[f][j].minDeg);
      EXPECT_EQ(m.jointLimits[f][j].maxDeg, h.jointLimits[f][j].maxDeg);
    }
  }
}

// A key held while the hand has to move far on (two octaves up, the same hand) is let go when
// the finger no longer reaches it, not dragged across other keys while still down.
TEST(Motion, AHeldKeyTheHandMustLeaveIsLetGoNotDragged) {
  Piece p;
  test::addNote(p, 60, 0.5, 3.0);  // C4, held through what follows
  test::addNote(p, 64, 0.8, 1.0);
  test::addNote(p, 67, 1.0, 1.2);
  test::addNote(p, 84, 1.6, 1.9);  // two octaves above the held key
  test::addNote(p, 88, 1.9, 2.2);
  test::addNote(p, 91, 2.2, 2.6);
  Motion m;
  const MotionCheckReport r = planAndCheck(p, &m);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
  EXPECT_GE(m.heldReleasedEarly, 1);
  // The frame F1 pays for the early release: C4 is not down while the hand is away.
  EXPECT_LT(r.recall, 0.99);
}

// The check counts the key-frames the motion misses by cause. Here C4 is held while the hand
// plays two octaves higher: most misses are C4 let go early, and the count of each frame's keys
// not down (measured here from the pads) matches the check's total.
TEST(MotionCheck, MissedKeyFramesAreCountedByCause) {
  Piece p;
  test::addNote(p, 60, 0.5, 3.0);
  test::addNote(p, 84, 1.6, 1.9);
  test::addNote(p, 88, 1.9, 2.2);
  test::addNote(p, 91, 2.2, 2.6);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  struct {
    std::vector<int> finger{1, 2, 3, 5};  // the thumb holds C4; the others play above
  } plan;
  const Motion m = planMotion(p, plan.finger, kb, hand);
  const MotionCheckReport r = checkMotion(p, plan.finger, kb, hand, m);
  long expected = 0, missed = 0;
  for (std::size_t f = 0; f < m.frameTimes.size(); ++f) {
    const HandGeometry g = forwardKinematics(hand, Hand::Right, HandPose::fromParams(m.right.frames[f]));
    for (std::size_t i = 0; i < p.notes.size(); ++i) {
      const Note& n = p.notes[i];
      if (m.frameTimes[f] < n.onsetSec - 1e-9 || m.frameTimes[f] >= n.offsetSec) continue;
      ++expected;
      const glm::dvec3& pad = g.fingers[plan.finger[i] - 1].padMm;
      const KeyGeometry& k = kb.key(n.pitch);
      const bool down = keyUnder(kb, pad.x, pad.y) == n.pitch && k.topZMm - pad.z >= 0.5 * k.travelMm;
      missed += down ? 0 : 1;
    }
  }
  EXPECT_EQ(r.keyFramesExpected, expected);
  EXPECT_EQ(r.missedRestrike + r.missedFingerMoves + r.missedEdges + r.missedLetGo, missed);
  EXPECT_GE(r.missedLetGo, static_cast<long>(1.0 * m.fps));  // away for more than a second
  EXPECT_EQ(r.missedRestrike, 0);
  ASSERT_FALSE(r.letGoNotes.empty());
  EXPECT_EQ(r.letGoNotes[0].rfind("note 0 (C4", 0), 0u) << r.letGoNotes[0];
}

// A frame whose parameters are not all finite numbers (a hand that cannot be drawn) is counted
// and named; it counts for no joint, collision or accidental press, and its keys are not down.
TEST(MotionCheck, FramesThatAreNotNumbersAreCountedAndNamed) {
  const Piece p = line({60, 64, 67}, Hand::Right, 0.3);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult plan = planFingering(p, kb, hand);
  Motion m = planMotion(p, plan.finger, kb, hand);
  const MotionCheckReport clean = checkMotion(p, plan.finger, kb, hand, m);
  EXPECT_EQ(clean.nonFiniteFrames, 0);
  EXPECT_TRUE(clean.nonFiniteExamples.empty());
  // Two frames while C4 is down: one with a NaN wrist x, one with an infinite joint.
  std::size_t f = 0;
  while (m.frameTimes[f] < 0.6) ++f;
  m.right.frames[f][0] = std::nan("");
  m.right.frames[f + 1][10] = std::numeric_limits<double>::infinity();
  const MotionCheckReport r = checkMotion(p, plan.finger, kb, hand, m);
  EXPECT_EQ(r.nonFiniteFrames, 2);
  ASSERT_EQ(r.nonFiniteExamples.size(), 2u);
  EXPECT_EQ(r.nonFiniteExamples[0].rfind("right hand, 0.6", 0), 0u) << r.nonFiniteExamples[0];
  EXPECT_EQ(r.jointViolations, clean.jointViolations);
  EXPECT_EQ(r.accidentalPresses, clean.accidentalPresses);
  EXPECT_EQ(r.keyFramesExpected, clean.keyFramesExpected);
  EXPECT_EQ(r.missedLetGo + r.missedEdges + r.missedFingerMoves + r.missedRestrike,
            clean.missedLetGo + clean.missedEdges + clean.missedFingerMoves + clean.missedRestrike + 2);
}

// The thumb passing under a finger with vertical clearance is not a collision; through or
// beside it is. Thumb postures are searched on a grid, each classified here from closest points
// found by sampling the segments, and one of each kind is checked as a one-frame motion.
TEST(MotionCheck, AThumbPassingUnderAFingerIsNotACollision) {
  const HandModel& hand = defaultHandModel();
  const Keyboard kb;
  auto overlaps = [&](const HandGeometry& g, int a, int b, bool& under) {
    bool any = false;
    under = true;
    for (int sa = 0; sa < 3; ++sa) {
      for (int sb = 0; sb < 3; ++sb) {
        const double ra = g.fingers[a].radiusMm[sa], rb = g.fingers[b].radiusMm[sb];
        if (segmentDistance(g.fingers[a].jointMm[sa], g.fingers[a].jointMm[sa + 1], g.fingers[b].jointMm[sb],
                            g.fingers[b].jointMm[sb + 1]) > ra + rb + 1.0) continue;
        double best = 1e9, dz = 0.0;
        for (int i = 0; i <= 100; ++i) {
          for (int j = 0; j <= 100; ++j) {
            const glm::dvec3 p = g.fingers[a].jointMm[sa] + (g.fingers[a].jointMm[sa + 1] - g.fingers[a].jointMm[sa]) * (i / 100.0);
            const glm::dvec3 q = g.fingers[b].jointMm[sb] + (g.fingers[b].jointMm[sb + 1] - g.fingers[b].jointMm[sb]) * (j / 100.0);
            const double d = glm::length(p - q);
            if (d < best) {
              best = d;
              dz = q.z - p.z;
            }
          }
        }
        if (best >= ra + rb - 0.3) continue;  // clearly overlapping only
        any = true;
        if (dz < std::max(ra, rb) + 0.5) under = false;  // clearly under, or not
      }
    }
    return any;
  };
  HandPose underPose, throughPose;
  bool haveUnder = false, haveThrough = false;
  const auto& lim = hand.jointLimits[0];
  for (double j0 = lim[0].minDeg; j0 <= lim[0].maxDeg && !(haveUnder && haveThrough); j0 += 5.0) {
    for (double j1 = lim[1].minDeg; j1 <= lim[1].maxDeg; j1 += 5.0) {
      for (double j2 = lim[2].minDeg; j2 <= lim[2].maxDeg; j2 += 10.0) {
        HandPose p;
        p.rootMm = {600.0, -80.0, 40.0};
        p.jointDeg = hand.refPostureDeg;
        p.jointDeg[0][0] = j0;
        p.jointDeg[0][1] = j1;
        p.jointDeg[0][2] = j2;
        const HandGeometry g = forwardKinematics(hand, Hand::Right, p);
        bool others = false, under = false, u = false;
        for (int a = 0; a < kFingers; ++a) {
          for (int b = a + 1; b < kFingers; ++b) {
            if (a == 0 && b == 1) continue;
            others = others || overlaps(g, a, b, u) || segmentDistance(g.fingers[a].jointMm[0], g.fingers[a].jointMm[3], g.fingers[b].jointMm[0], g.fingers[b].jointMm[3]) < 20.0;
          }
        }
        if (others || !overlaps(g, 0, 1, under)) continue;
        if (under && !haveUnder) {
          underPose = p;
          haveUnder = true;
        } else if (!under && !haveThrough) {
          throughPose = p;
          haveThrough = true;
        }
      }
    }
  }
  ASSERT_TRUE(haveUnder && haveThrough) << "no thumb posture of each kind found";
  auto checkOne = [&](const HandPose& p) {
    Motion m;
    m.frameTimes = {0.0};
    m.right.used = true;
    m.right.side = Hand::Right;
    m.right.frames = {p.toParams()};
    return checkMotion(Piece{}, std::vector<int>{}, kb, hand, m);
  };
  const MotionCheckReport u = checkOne(underPose), t = checkOne(throughPose);
  EXPECT_EQ(u.collisions, 0) << (u.collisionExamples.empty() ? "" : u.collisionExamples[0]);
  EXPECT_EQ(u.thumbUnderContacts, 1);
  EXPECT_EQ(t.collisions, 1);
  EXPECT_EQ(t.thumbUnderContacts, 0);
  ASSERT_FALSE(t.collisionExamples.empty());
  EXPECT_NE(t.collisionExamples[0].find("fingers 1 and 2"), std::string::npos) << t.collisionExamples[0];
}

// A key struck again right after its note ends must come up in between: those misses are the
// restrike's, none is counted as let go early.
TEST(MotionCheck, AKeyStruckAgainMissesFramesToTheRestrike) {
  const Piece p = line({60, 60, 60, 60}, Hand::Right, 0.2);
  const MotionCheckReport r = planAndCheck(p);
  EXPECT_GT(r.missedRestrike, 0);
  EXPECT_EQ(r.missedLetGo, 0);
  EXPECT_TRUE(r.letGoNotes.empty());
}

// A triad held and let go as the hand leaps an octave and a half down: the fingers that let go
// are carried off their keys by the leaving hand, and lift clear of the keys they pass over
// rather than sweeping across them.
TEST(Motion, FingersCarriedOffTheirKeysLiftClear) {
  Piece p;
  test::addNote(p, 65, 0.5, 1.0);  // F4, G4, A4, held to 1.0 s
  test::addNote(p, 67, 0.6, 1.0);
  test::addNote(p, 69, 0.7, 1.0);
  test::addNote(p, 46, 1.08, 1.38);  // Bb2 80 ms later
  test::addNote(p, 48, 1.38, 1.68);
  const MotionCheckReport r = planAndCheck(p);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
}

// A key comes up at its note's offset: at 1000 fps, it is down (the check's share of the travel)
// a millisecond before the offset and up in the first frame after it.
TEST(Motion, KeysComeUpAtTheirOffsets) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  // Detached notes late in a piece (times whose differences round below the keyframe spacing).
  Piece p = line({60, 64, 67, 64, 60, 64, 67, 64, 60}, Hand::Right, 0.3, 33.3);
  for (Note& n : p.notes) n.offsetSec -= 0.1;
  const PlanResult r = planFingering(p, kb, hand);
  MotionConfig mc;
  mc.fps = 1000.0;  // a frame within a millisecond of each offset
  const Motion m = planMotion(p, r.finger, kb, hand, mc);
  auto pressedShare = [&](std::size_t f, int pitch) {
    const HandGeometry g = forwardKinematics(hand, Hand::Right, HandPose::fromParams(m.right.frames[f]));
    double best = 0.0;
    for (const FingerGeometry& fg : g.fingers) {
      if (keyUnder(kb, fg.padMm.x, fg.padMm.y) != pitch) continue;
      best = std::max(best, (kb.key(pitch).topZMm - fg.padMm.z) / kb.key(pitch).travelMm);
    }
    return best;
  };
  MotionCheckConfig cc;
  for (const Note& n : p.notes) {
    std::size_t after = 0, before = 0;
    for (std::size_t f = 0; f < m.frameTimes.size(); ++f) {
      if (m.frameTimes[f] < n.offsetSec - 0.001) before = f;
      if (m.frameTimes[f] > n.offsetSec) {
        after = f;
        break;
      }
    }
    EXPECT_GE(pressedShare(before, n.pitch), cc.downShare) << "note at " << n.onsetSec << " s, before its release";
    EXPECT_LT(pressedShare(after, n.pitch), cc.downShare) << "note at " << n.onsetSec << " s, after its offset";
  }
}

// An octave with thumb and little finger (a stretch the thumb makes by swinging toward the
// front of its key) and a sixth with thumb and index, in both hands.
TEST(Motion, WideChordsAreReached) {
  for (Hand h : {Hand::Right, Hand::Left}) {
    for (const std::vector<int>& chord : {std::vector<int>{60, 72}, std::vector<int>{60, 64, 67, 72}}) {
      Piece p;
      for (int k = 0; k < 2; ++k) {
        for (int pitch : chord) {
          Note n;
          n.onsetSec = 0.5 + k;
          n.offsetSec = n.onsetSec + 0.6;
          n.pitch = h == Hand::Left ? pitch - 24 : pitch;
          n.hand = h;
          p.notes.push_back(n);
        }
      }
      const MotionCheckReport r = planAndCheck(p);
      EXPECT_EQ(r.notesAccurate, r.notes) << handName(h) << " " << chord.size() << " notes: "
                                          << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
      EXPECT_EQ(r.collisions, 0) << handName(h) << (r.collisionExamples.empty() ? "" : ": " + r.collisionExamples[0]);
    }
  }
}

// Frames in which the pad of finger f (1..5) of `side` is pressed at least `share` of the key's
// travel into key `pitch`.
// (Only frames from t0 to before t1, where given.)
int framesPressed(const Motion& m, Hand side, int f, int pitch, double share,
                  double t0 = -std::numeric_limits<double>::infinity(),
                  double t1 = std::numeric_limits<double>::infinity()) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const HandMotion& hm = side == Hand::Right ? m.right : m.left;
  const KeyGeometry& k = kb.key(pitch);
  int n = 0;
  for (std::size_t fi = 0; fi < hm.frames.size(); ++fi) {
    if (m.frameTimes[fi] < t0 || m.frameTimes[fi] >= t1) continue;
    const glm::dvec3 pad = padPosition(hand, side, HandPose::fromParams(hm.frames[fi]), f - 1);
    if (keyUnder(kb, pad.x, pad.y) == pitch && k.topZMm - pad.z >= share * k.travelMm) ++n;
  }
  return n;
}

// The share of the frames from t0 to before t1 in which finger f holds key `pitch` down (at
// least half its travel).
double shareHeldDown(const Motion& m, Hand side, int f, int pitch, double t0, double t1) {
  int frames = 0;
  for (double t : m.frameTimes) frames += t >= t0 && t < t1;
  return frames ? static_cast<double>(framesPressed(m, side, f, pitch, 0.5, t0, t1)) / frames : 0.0;
}

Note note(int pitch, Hand hand, double on, double off) {
  Note n;
  n.pitch = pitch;
  n.hand = hand;
  n.onsetSec = on;
  n.offsetSec = off;
  return n;
}

// Motion planned with the given fingers, and its check.
struct Fingered {
  Motion m;
  MotionCheckReport r;
};
Fingered planFingered(const Piece& p, const std::vector<int>& fingers, const MotionConfig& cfg = {}) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  Fingered out;
  out.m = planMotion(p, fingers, kb, hand, cfg);
  out.r = checkMotion(p, fingers, kb, hand, out.m);
  return out;
}

// planFingered for notes of one hand given as {pitch, onset, offset, finger}.
Fingered planNotes(Hand hand, const std::vector<std::array<double, 4>>& notes, const MotionConfig& cfg = {}) {
  Piece p;
  std::vector<int> fingers;
  for (const auto& n : notes) {
    p.notes.push_back(note(static_cast<int>(n[0]), hand, n[1], n[2]));
    fingers.push_back(static_cast<int>(n[3]));
  }
  return planFingered(p, fingers, cfg);
}

// Every note struck, no two fingers touching, no pad below the top of a key it is not playing.
void expectPlayedCleanly(const MotionCheckReport& r) {
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
}

// A dyad held long (ring on F5, little finger on Ab5, the little finger stretched onto the black
// key's front) keeps both keys down to its release: the wrist stays near where it struck instead
// of drifting toward the next notes' depth, which would pull the little finger off its key.
TEST(Motion, AHeldDyadKeepsItsKeysDown) {
  Piece p;
  p.notes = {note(77, Hand::Right, 0.5, 2.3), note(80, Hand::Right, 0.5, 2.3),
             note(73, Hand::Right, 2.3, 3.5), note(77, Hand::Right, 2.3, 3.5)};
  const std::vector<int> fingers = {4, 5, 2, 4};
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  // Down (half the travel, as the frame F1 counts a key) from the onset to the release.
  const int want = static_cast<int>((2.3 - 0.5) * m.fps) - 3;
  EXPECT_GE(framesPressed(m, Hand::Right, 5, 80, 0.5), want);
  EXPECT_GE(framesPressed(m, Hand::Right, 4, 77, 0.5), want);
  EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
}

// A semitone struck together by neighbouring fingers (two bars of K. 545 with its ornaments
// written out: C#6 + D6 and G#5 + A5, index and middle finger): the two pads strike apart on their
// keys, so the fingers stay parallel instead of leaning into each other for the whole hold, as
// they did before (3 and 16 frames touching).
TEST(Motion, ASemitoneHeldByNeighboursKeepsTheFingersApart) {
  struct N {
    int pitch, finger;
    double on, off;
  };
  const std::vector<std::vector<N>> runs = {
      {{74, 1, 0.5625, 1.5625}, {73, 2, 1.5625, 1.6875}, {74, 3, 1.5625, 2.0625}, {73, 2, 2.0625, 2.1875}, {74, 3, 2.0625, 2.5625}},
      {{80, 4, 0.5625, 0.6875}, {81, 5, 0.5625, 1.0625}, {80, 2, 1.0625, 1.1875}, {81, 3, 1.0625, 1.5625}, {79, 1, 1.5625, 1.8125}}};
  for (const auto& run : runs) {
    Piece p;
    std::vector<int> fingers;
    for (const N& n : run) {
      p.notes.push_back(note(n.pitch, Hand::Right, n.on, n.off));
      fingers.push_back(n.finger);
    }
    const auto [m, r] = planFingered(p, fingers);
    EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
    EXPECT_EQ(r.collisions, 0) << run[0].pitch << (r.collisionExamples.empty() ? "" : ": " + r.collisionExamples[0]);
    EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
  }
}

// A chord held long before a note the hand cannot reach with it (the right hand's F6-Ab6 with
// the index and middle finger, then Ab5 with the thumb, as at the end of Clair de lune): the hand
// stays where it struck and keeps both keys down until shortly before it must move on, instead
// of drifting across the chord's range from the strike on, which pulls the middle finger off
// its black key seconds early.
TEST(Motion, AHeldChordStaysUntilTheHandMustMoveOn) {
  Piece p;
  p.notes = {note(89, Hand::Right, 0.5, 5.8), note(92, Hand::Right, 0.5, 5.8), note(80, Hand::Right, 5.3, 6.0)};
  const std::vector<int> fingers = {2, 3, 1};
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  // Both keys down from the onset to within a fifth of a second of the thumb's note.
  const int want = static_cast<int>((5.3 - 0.5 - 0.2) * m.fps);
  EXPECT_GE(framesPressed(m, Hand::Right, 2, 89, 0.5), want);
  EXPECT_GE(framesPressed(m, Hand::Right, 3, 92, 0.5), want);
  EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
  // (Unsettled, the string would drift across the chord's range from the onset on; see
  // ContainedSpline.SettledTheCurveStaysUntilItMustMove.)
}

// A chord whose notes end at different times: the longer ones stay down after the first is
// released (Chopin's study op. 10 no. 3, bar 1, right hand: A3 with the thumb under D#4 and F#4,
// which go on sounding while the thumb and index play the inner voice).
TEST(Motion, AChordsLongerNotesStayDownAfterItsFirstRelease) {
  Piece p;
  p.notes = {note(57, Hand::Right, 0.5, 0.925), note(63, Hand::Right, 0.5, 3.068), note(66, Hand::Right, 0.5, 2.64),
             note(59, Hand::Right, 0.929, 1.354), note(57, Hand::Right, 1.358, 1.783), note(59, Hand::Right, 1.786, 2.211),
             note(57, Hand::Right, 2.215, 2.64)};
  const std::vector<int> fingers = {1, 4, 5, 2, 1, 2, 1};
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  const int want = static_cast<int>((2.64 - 0.5 - 0.2) * m.fps);
  const int dSharp = framesPressed(m, Hand::Right, 4, 63, 0.5);
  EXPECT_GE(dSharp, want);
  // Where its pad may slide to the nearest few points of the key only, D#4 stays down too; but
  // held only until the chord's first release, the ring finger then loses it when the hand
  // moves back for the index's B3.
  MotionConfig longer;
  longer.holdSlideTries = 12;
  EXPECT_GE(framesPressed(planFingered(p, fingers, longer).m, Hand::Right, 4, 63, 0.5), want);
  MotionConfig chordOnly = longer;
  chordOnly.keepLonger = false;
  EXPECT_LT(framesPressed(planFingered(p, fingers, chordOnly).m, Hand::Right, 4, 63, 0.5), want);
}

// A held note that a later note cannot be reached from is left in good time, not in the last
// frames before that note: the hand's lateral speed stays that of an ordinary shift. Here (the
// left hand of Bach's C minor prelude, BWV 847, bar 6, as fingered there) Bb2 is still held
// when the ring finger takes Bb3 an octave up.
TEST(Motion, AHoldThatALaterNoteCannotKeepEndsInGoodTime) {
  Piece p;
  p.notes = {note(57, Hand::Left, 0.5, 0.62), note(46, Hand::Left, 0.617, 0.761), note(58, Hand::Left, 0.741, 0.869),
             note(57, Hand::Left, 0.854, 0.985)};
  const std::vector<int> fingers = {1, 4, 4, 5};
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_LE(r.peakSpeedLeftMps, 4.0);
}

// Notes played while others are held, where the per-finger reach model sees no common hand
// position but the hand can reach them all turned and flattened a little (Clair de lune's right
// hand: F#4 and Bb4 held with the thumb and index while the ring and little fingers play Eb5,
// F5, Eb5): the held keys stay down.
TEST(Motion, HeldKeysStayDownWhereTheHandReachesTheNewNotesToo) {
  Piece p;
  p.notes = {note(66, Hand::Right, 0.5, 3.8), note(70, Hand::Right, 0.5, 3.8), note(75, Hand::Right, 0.5, 0.9),
             note(77, Hand::Right, 0.9, 1.3), note(75, Hand::Right, 1.3, 4.2)};
  const std::vector<int> fingers = {1, 2, 4, 5, 4};
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  const int want = static_cast<int>((3.8 - 0.5 - 0.2) * m.fps);
  EXPECT_GE(framesPressed(m, Hand::Right, 1, 66, 0.5), want);
  EXPECT_GE(framesPressed(m, Hand::Right, 2, 70, 0.5), want);
  EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
  // By the reach model alone the thumb lets F#4 go at F5.
  MotionConfig modelOnly;
  modelOnly.keepHeld = false;
  EXPECT_LT(framesPressed(planFingered(p, fingers, modelOnly).m, Hand::Right, 1, 66, 0.5), want);
}

// A key struck again while its note still sounds (overlapping notes of one pitch, as performed
// MIDI has them), by another finger: the first finger lets go before the second comes down, so
// that never are two pads pressing one key.
TEST(Motion, AKeyStruckAgainIsLetGoFirst) {
  Piece p;
  p.notes = {note(76, Hand::Right, 0.5, 1.3), note(76, Hand::Right, 1.0, 1.5), note(74, Hand::Right, 1.5, 2.0)};
  const std::vector<int> fingers = {2, 4, 2};  // not neighbours: only the re-strike rule applies
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  const Keyboard kb;
  const HandModel& h = defaultHandModel();
  int both = 0;
  for (const auto& frame : m.right.frames) {
    const HandPose pose = HandPose::fromParams(frame);
    const glm::dvec3 a = padPosition(h, Hand::Right, pose, 1), b = padPosition(h, Hand::Right, pose, 3);
    const KeyGeometry& k = kb.key(76);
    if (keyUnder(kb, a.x, a.y) == 76 && a.z < k.topZMm && keyUnder(kb, b.x, b.y) == 76 && b.z < k.topZMm) ++both;
  }
  EXPECT_EQ(both, 0);
  // The index held E5 until shortly before the ring finger struck it.
  EXPECT_GE(framesPressed(m, Hand::Right, 2, 76, 0.5), static_cast<int>(0.45 * m.fps));
}

// A line of one hand from 0.5 s, a note every stepSec, each 0.124 s long, with its fingers:
// every note struck accurately and no two fingers touching.
MotionCheckReport legatoLine(const std::vector<int>& pitches, const std::vector<int>& fingers, Hand hand,
                             double stepSec) {
  Piece p;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    p.notes.push_back(note(pitches[i], hand, 0.5 + stepSec * i, 0.5 + stepSec * i + 0.124));
  }
  const MotionCheckReport r = planFingered(p, fingers).r;
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  return r;
}

// Legato between neighbouring fingers a semitone apart (the left hand's middle finger on G3 held
// into the index on Ab3, which the wrist reaches only by turning the two fingers toward each
// other): the held finger lets go before the neighbour presses, rather than the two touching.
TEST(Motion, LegatoIntoANeighbourLetsGoBeforeTheyTouch) {
  const MotionCheckReport r = legatoLine({53, 56, 55, 56, 48, 51}, {3, 2, 3, 2, 5, 4}, Hand::Left, 0.107);
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
}

// The same legato as written in scores, each note ending a millisecond before the next begins
// (the Mozart sonata's right hand: A5 with the middle finger, then G#5 with the index): the
// middle finger, still on its way up as the index presses, lets go in time.
TEST(Motion, LegatoEndingJustBeforeTheNeighbourPressesLetsGoInTime) {
  legatoLine({83, 81, 80, 81, 80, 81}, {5, 3, 2, 3, 2, 3}, Hand::Right, 0.125);
}

// An E-flat major scale, right hand (test_scales_all_keys.xml, 38.0 to 39.5 s), each note held
// into the next: the index holds G4 into the middle finger's Ab4. Both down, the two fingers,
// turned toward each other, just clear; but the index curls as it lifts and its middle joint
// swings into the middle finger coming down. Its key is up by the time the neighbour's goes down.
TEST(Motion, AFingerThatWouldTouchItsNeighbourOnTheWayUpLetsGoAsTheNeighbourPresses) {
  const auto [m, r] = planNotes(Hand::Right, {
      {63, 0.50, 0.75, 3}, {65, 0.75, 1.00, 1}, {67, 1.00, 1.25, 2}, {68, 1.25, 1.50, 3},
      {70, 1.50, 1.75, 4}, {72, 1.75, 2.00, 1}, {74, 2.00, 2.25, 2}});
  expectPlayedCleanly(r);
  // G4 stays down until just before Ab4 goes down: no earlier than keyDownSec and a frame.
  const double want = (1.25 - 1.00 - MotionConfig{}.keyDownSec) * m.fps - 1.0;
  EXPECT_GE(framesPressed(m, Hand::Right, 2, 67, 0.5), static_cast<int>(want));
}

// A scale, as legato as the fingers allow: test_scales.xml (pianoplayer), 6.5 to 8.0 s (shifted
// by 6 s), right hand, E4 to D5 with 3-1-2-3-4-1-2. The middle finger holds A4 into the ring
// finger's B4; the two would touch with both keys down, so it lets go legatoLiftSec (8 ms) before,
// less than a frame at 120 frames a second: A4 is down in every frame of its note. (It let go
// 12 ms before, and lost the last frame.)
TEST(Motion, AFingerHoldsItsKeyIntoItsNeighboursNoteAlmostToTheEnd) {
  const auto [m, r] = planNotes(Hand::Right, {
      {64, 0.50, 0.75, 3}, {65, 0.75, 1.00, 1}, {67, 1.00, 1.25, 2}, {69, 1.25, 1.50, 3},
      {71, 1.50, 1.75, 4}, {72, 1.75, 2.00, 1}, {74, 2.00, 2.25, 2}});
  expectPlayedCleanly(r);
  EXPECT_EQ(framesPressed(m, Hand::Right, 3, 69, 0.5), 30);
}

// 05-ScarboroughFair.mid (pianobooster), 27.0 to 30.0 s (shifted by 26.5 s), right hand: A4 with
// 5, G4 and F4 with 4, E4 with 3, D4 with 2. The ring and middle fingers pass within 2 mm of each
// other from F4 to E4 but do not touch: 4 holds F4 to the end of its note, a frame more than
// letting go 8 ms early.
TEST(Motion, AFingerPassingCloseToItsNeighbourWithoutTouchingHoldsToTheEnd) {
  const auto [m, r] = planNotes(Hand::Right, {
      {69, 0.772700, 1.318154, 5}, {67, 1.318154, 2.409062, 4}, {65, 2.409062, 2.954516, 4},
      {64, 2.954516, 3.499970, 3}, {62, 3.499970, 4.045424, 2}});
  expectPlayedCleanly(r);
  int frames = 0;
  for (double t : m.frameTimes) frames += t >= 2.409062 && t < 2.954516 ? 1 : 0;
  EXPECT_EQ(framesPressed(m, Hand::Right, 4, 65, 0.5, 2.409062, 2.954516), frames);
}

// Menuet (piano-midi.de), 128.7 to 130.3 s, right hand, a run down with the thumb held under
// it: the middle finger holds Eb5 into the index's D5. Both down they clear each other, but the
// index, coming down onto D5 beside the black key, meets the middle finger still on it. The
// middle finger lets go first, as a pianist lifts a finger out of the way.
TEST(Motion, AFingerLetsGoBeforeItsNeighbourComesDownBesideIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {65, 0.670739, 1.057850, 3}, {69, 0.670739, 1.057850, 5}, {67, 1.113151, 1.891939, 1},
      {79, 1.113151, 1.310093, 5}, {77, 1.310093, 1.407067, 4}, {75, 1.407067, 1.504042, 3},
      {74, 1.504042, 1.601016, 2}, {72, 1.601016, 1.697991, 1}, {70, 1.697991, 1.794965, 4},
      {69, 1.794965, 1.891939, 3}, {67, 1.891939, 2.891330, 2}});
  expectPlayedCleanly(r);
  // Eb5 is let go no more than legatoLiftSec and two frames early.
  const double want = (1.504042 - 1.407067 - MotionConfig{}.legatoLiftSec) * m.fps - 2.0;
  EXPECT_GE(framesPressed(m, Hand::Right, 3, 75, 0.5), static_cast<int>(want));
}

// Bach, Prelude in C (BWV 846), the score MIDI file of the ASAP performances, 41.0 to 44.8 s,
// left hand: the thumb holds C3 while the hand sets off for G#2 with the little finger. The last
// moment the key is pressed is checked too, not only a key-down time before the release: the
// hand moves 2 mm a millisecond there, and in those last moments the thumb, held, was turned
// under the hand into the index finger.
TEST(Motion, AHeldKeyIsCheckedToItsLastPressedMoment) {
  const auto [m, r] = planNotes(Hand::Left, {
      {41, 0.500, 1.498958, 5}, {53, 0.625, 1.498958, 1}, {42, 1.500, 2.498958, 4},
      {48, 1.625, 2.498958, 1}, {42, 2.500, 3.498958, 4}, {48, 2.625, 3.498958, 1},
      {44, 3.500, 4.498958, 5}, {53, 3.625, 4.498958, 1}});
  expectPlayedCleanly(r);
  // Both C3s are held to their ends, all but a frame or two of each (the key goes up at the
  // release).
  EXPECT_GE(framesPressed(m, Hand::Left, 1, 48, 0.5), static_cast<int>(2 * (3.498958 - 2.625) * m.fps) - 4);
}

// Clair de lune (piano-midi.de), 122.3 to 123.7 s, right hand: the little finger holds E6 while
// the hand plays on under it and then sets off for G#6. Where the moving hand carries the pad
// onto D6, the finger no longer holds its key there: it is lifted off D6 at once (before, the
// lift was faded out as for a finger pressing its own key, and D6 went down for a frame).
TEST(Motion, AHeldFingerCarriedOntoTheNextKeyIsLiftedOffIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {80, 0.583408, 0.824217, 3}, {76, 0.703812, 0.824217, 1}, {88, 0.824217, 1.559204, 5},
      {76, 1.197816, 1.322349, 1}, {85, 1.322349, 1.559204, 4}, {80, 1.440776, 1.559204, 2},
      {92, 1.559204, 2.301511, 2}});
  expectPlayedCleanly(r);
}

// A key struck twice at once (Chopin, op. 10 no. 3, the score MIDI file of the ASAP
// performances, at 2.57 s: B1 as a note of no length and again as a long one), both with the
// little finger: the second note's stroke, chained on from the first, still counts the key as
// the finger's own from its touch, so its press is not taken for one on another key and lifted.
TEST(Motion, AKeyStruckTwiceAtOnceIsPlayedByItsFinger) {
  const auto [m, r] = planNotes(Hand::Left, {
      {47, 0.642859, 1.067859, 1}, {35, 1.071431, 1.071431, 5}, {35, 1.071431, 2.782146, 5},
      {47, 1.500002, 2.353574, 1}});
  expectPlayedCleanly(r);
  EXPECT_GE(framesPressed(m, Hand::Left, 5, 35, 0.5), static_cast<int>((2.782146 - 1.071431) * m.fps) - 2);
}

// The highest point of finger f's (1..5) pad (above the white key tops, mm) in the frames from t0
// to t1.
double highestPad(const Motion& m, Hand side, int f, double t0, double t1) {
  const HandModel& hand = defaultHandModel();
  const HandMotion& hm = side == Hand::Right ? m.right : m.left;
  double z = -std::numeric_limits<double>::infinity();
  for (std::size_t fi = 0; fi < m.frameTimes.size(); ++fi) {
    if (m.frameTimes[fi] < t0 || m.frameTimes[fi] > t1) continue;
    z = std::max(z, padPosition(hand, side, HandPose::fromParams(hm.frames[fi]), f - 1).z);
  }
  return z;
}

// The thumb's pad stays within 25 mm of the white key tops from t0 to t1.
void expectThumbLow(const Motion& m, Hand side, double t0, double t1) {
  const double highest = highestPad(m, side, 1, t0, t1);
  EXPECT_LT(highest, 25.0) << "the thumb's pad rises " << highest << " mm above the white keys";
}

// A key struck again by the same finger right after its release (repeated notes, each lasting
// to the next, as in 02-ChordOfCMajor.mid): between the strikes the pad rises just over the key
// top, so that the key comes all the way up, and a few millimetres more at most: a small hop,
// not a 12 mm flick in a few milliseconds. Where the repeats are far apart the finger lifts to strikeLiftMm as usual.
TEST(Motion, AKeyStruckAgainAtOnceIsAHopNotAFlick) {
  for (const Hand side : {Hand::Right, Hand::Left}) {
    Piece p;
    std::vector<int> fingers;
    for (int k = 0; k < 4; ++k) {
      p.notes.push_back(note(64, side, 0.5 + 0.4 * k, 0.9 + 0.4 * k));
      fingers.push_back(3);
    }
    p.notes.push_back(note(64, side, 2.5, 2.8));  // after a rest of 0.2 s
    fingers.push_back(3);
    MotionConfig cfg;
    cfg.fps = 1000.0;
    const auto [m, r] = planFingered(p, fingers, cfg);
    expectPlayedCleanly(r);
    const double top = Keyboard().key(64).topZMm;
    // The pad's highest point between the press of one note and the next.
    auto highestBetween = [&](double t0, double t1) { return highestPad(m, side, 3, t0, t1); };
    for (int k = 0; k < 3; ++k) {
      const double z = highestBetween(0.6 + 0.4 * k, 0.88 + 0.4 * k + 0.02);
      EXPECT_GE(z, top) << handName(side) << " hand, repeat " << k + 1 << ": the key does not come up";
      EXPECT_LE(z, top + 5.0) << handName(side) << " hand, repeat " << k + 1 << ": the finger flicks up";
    }
    EXPECT_GE(highestBetween(2.0, 2.45), top + MotionConfig{}.strikeLiftMm - 0.5) << handName(side);
  }
}

// prelude.mid, 139.5 to 141.5 s, left hand: F3-C4-Eb4-A4 rolled from the bottom (a tenth with
// keys inside), so the hand sets off for C4 just after the little finger strikes F3. Between
// hold keyframes the pad sags as the wrist moves; just after the strike they come twice as
// often, so that F3 is still pressed as far as a strike counts in the next frame.
TEST(Motion, AKeyIsFullyDownJustAfterItsStrikeAsTheHandMovesOn) {
  const auto [m, r] = planNotes(Hand::Left, {
      {55, 0.916245, 1.592306, 5}, {60, 0.916245, 1.592306, 3}, {63, 0.916245, 1.592306, 2},
      {67, 0.916245, 1.592306, 1}, {53, 1.592306, 2.268411, 5}, {60, 1.627306, 2.268411, 3},
      {63, 1.662306, 2.268411, 2}, {69, 1.697306, 2.268411, 1}, {55, 2.268411, 2.935078, 5},
      {60, 2.268411, 2.935078, 3}, {63, 2.268411, 2.935078, 2}, {67, 2.268411, 2.935078, 1}});
  expectPlayedCleanly(r);
}

// Mozart, K. 331, third movement (the score MIDI file of the ASAP performances, 127.0 to 128.3 s),
// right hand: octaves with the thumb, the last A4+A5 held until the hand sets off an octave
// down for B4 with the little finger. Held on while the hand flies, the thumb was dragged under
// it into the index finger and over D4 below its top; it lets go as the hand sets off faster
// than thumbLetGoMps, and keeps its key until then.
TEST(Motion, AThumbLetsGoAsTheHandFliesOff) {
  const auto [m, r] = planNotes(Hand::Right, {
      {68, 0.525, 0.773958, 1}, {80, 0.525, 0.773958, 4}, {64, 0.775, 1.023958, 1},
      {76, 0.775, 1.023958, 4}, {69, 1.025, 1.523958, 1}, {81, 1.025, 1.523958, 5},
      {71, 1.525, 1.648958, 5}, {69, 1.650, 1.773958, 4}, {68, 1.775, 1.898958, 3}});
  expectPlayedCleanly(r);
  EXPECT_GE(m.heldReleasedEarly, 1);
  // A4 is held most of its half second, until the hand sets off.
  const int a4 = framesPressed(m, Hand::Right, 1, 69, 0.5);
  EXPECT_GE(a4, static_cast<int>(0.35 * m.fps));
  EXPECT_LT(a4, static_cast<int>(0.49 * m.fps));
}

// Greensleeves (pianobooster), 100.8 to 104.6 s, right hand: the middle finger holds E4, and the
// thumb, passed under it, strikes E4 again. The held finger lets go before the thumb comes up
// onto its key, as it does for a neighbour; before, the two touched as the thumb arrived.
TEST(Motion, AFingerLetsGoBeforeTheThumbPassesUnderOntoItsKey) {
  const auto [m, r] = planNotes(Hand::Right, {
      {61, 0.895627, 1.417366, 1}, {63, 1.417366, 1.939105, 2}, {64, 1.939105, 3.504322, 3},
      {64, 3.504322, 5.069539, 1}});
  expectPlayedCleanly(r);
}

// The check's F1 bound: six keys held together in the right hand (five can be held) and two in
// the left three octaves apart (one can): at most 6 of 8 keys down in every frame, F1 at most
// 2 (3/4) / (1 + 3/4) = 6/7, and the motion's F1 no higher. A scale: 1. A key held while its hand
// plays beyond its span: not held from then on.
TEST(MotionCheck, TheF1BoundCountsTheKeysAHandCanHold) {
  Piece p;
  std::vector<int> fingers;
  int f = 1;
  for (int pitch : {60, 62, 64, 65, 67, 69}) {
    p.notes.push_back(note(pitch, Hand::Right, 0.5, 1.5));
    fingers.push_back(std::min(f++, 5));
  }
  p.notes.push_back(note(36, Hand::Left, 0.5, 1.5));
  fingers.push_back(5);
  p.notes.push_back(note(72, Hand::Left, 0.5, 1.5));
  fingers.push_back(1);
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_NEAR(r.f1Bound, 6.0 / 7.0, 1e-9);
  EXPECT_LE(r.f1, r.f1Bound + 1e-9);
  const auto [ms, rs] = planNotes(Hand::Right, {{60, 0.5, 0.75, 1}, {62, 0.75, 1.0, 2}, {64, 1.0, 1.25, 3},
                                                {65, 1.25, 1.5, 1}, {67, 1.5, 1.75, 2}});
  EXPECT_DOUBLE_EQ(rs.f1Bound, 1.0);
  EXPECT_LT(rs.f1, 1.0);
  // C2 held 2 s in the left hand, which strikes C5 (three octaves up) at 1.0 s: no hand holds C2
  // from then on. Frames: 0.5-1.0 s C2 (1), 1.0-1.5 s C2 and C5, one held (2/3), 1.5-2.5 s C2,
  // which no motion holds (0): (60 + 60 * 2/3) / 240 = 5/12.
  const auto [mp, rp] = planNotes(Hand::Left, {{36, 0.5, 2.5, 5}, {72, 1.0, 1.5, 1}});
  EXPECT_NEAR(rp.f1Bound, 5.0 / 12.0, 1e-9);
  EXPECT_LE(rp.f1, rp.f1Bound + 1e-9);
}

// Crossings: where a finger comes down over the held thumb, or the thumb passes under a held
// finger, the two pass within millimetres of each other on the way, wherever they end; the one
// holding lets go crossingLiftSec before. Before, both held on and touched as the other arrived.
// mozart_sonfacile.mxl (pianoplayer), 108.0 to 109.2 s, right hand: the scale down G5 to F5 with
// 2-1, then the middle finger over the thumb onto E5.
TEST(Motion, TheThumbLetsGoAsAFingerCrossesOverIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {81, 0.5625, 0.6875, 3}, {83, 0.6875, 0.8125, 4}, {84, 0.8125, 0.9375, 5},
      {83, 0.9375, 1.0625, 4}, {81, 1.0625, 1.1875, 3}, {79, 1.1875, 1.3125, 2},
      {77, 1.3125, 1.4375, 1}, {76, 1.4375, 1.5625, 3}, {77, 1.5625, 1.6875, 1},
      {79, 1.6875, 1.8125, 2}});
  expectPlayedCleanly(r);
  // F5 (struck twice, 0.125 s each time) is held but for crossingLiftSec before E5, and a frame or
  // two at its ends.
  const int f5 = framesPressed(m, Hand::Right, 1, 77, 0.5);
  EXPECT_GE(f5, static_cast<int>((0.25 - MotionConfig{}.crossingLiftSec) * m.fps) - 3);
}

// The menuet (piano-midi.de), 22.8 to 24.8 s, right hand: the middle finger holds C4 for a second
// while the thumb passes under it onto D4.
TEST(Motion, AHeldFingerLetsGoAsTheThumbPassesUnderIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {57, 0.997005, 1.072954, 1}, {59, 1.198810, 1.274323, 2}, {60, 1.399749, 2.403877, 3},
      {62, 1.599829, 1.674382, 1}, {64, 1.798637, 2.403877, 2}, {66, 1.997444, 2.071997, 3},
      {68, 2.195832, 2.273849, 4}, {62, 2.403877, 4.146911, 2}, {64, 2.403877, 4.359710, 3}});
  expectPlayedCleanly(r);
}

// prelude.mid (piano-midi.de), 138.9 to 139.9 s, right hand: the hand moves up as the index
// finger comes down onto D5 beside C#5. Eased from over its key to the key's top, the finger's
// pad bowed back under C#5's top on its way; it now goes down over its own point to just above
// the black keys first.
TEST(Motion, AFingerComingDownBesideABlackKeyStaysOutOfIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {70, 0.528955, 0.856824, 3}, {74, 0.528955, 0.856824, 5}, {65, 0.856824, 1.516245, 1},
      {72, 0.856824, 1.190158, 4}, {75, 0.856824, 1.190158, 5}, {74, 1.190158, 1.516245, 2},
      {77, 1.190158, 1.516245, 5}});
  expectPlayedCleanly(r);
}

// bach_846.mid (piano-midi.de), 197.0 to 201.5 s (shifted by 196.5 s), right hand: the little
// finger holds E5 while the hand stays still for a while, then leaps up for C5-F5 (1-3). Its hold
// keyframes were the last before the wrist set off and the one where it let go; eased between
// them, the joints moved toward the leaping wrist's posture while the wrist was still, and the
// pad slid off E5 into D5. A hold keyframe now marks where the wrist still was quiet.
TEST(Motion, AHeldFingerStaysOnItsKeyUntilTheWristSetsOff) {
  const auto [m, r] = planNotes(Hand::Right, {
      {67, 0.693681, 1.865982, 2}, {76, 0.931776, 1.169871, 5}, {74, 1.169871, 1.398879, 4},
      {65, 1.398879, 1.513383, 1}, {72, 1.398879, 1.627887, 3}, {71, 1.627887, 1.865982, 2},
      {69, 1.865982, 2.104077, 1}, {72, 1.865982, 2.104077, 3}, {67, 2.104077, 2.595881, 1},
      {70, 2.104077, 2.595881, 2}, {74, 2.104077, 2.349979, 4}, {76, 2.349979, 2.595881, 5},
      {72, 2.595881, 3.579488, 1}, {77, 2.595881, 2.841782, 3}, {79, 2.841782, 3.087684, 4},
      {81, 3.087684, 3.333586, 5}, {79, 3.333586, 3.579488, 4}, {74, 3.579488, 4.030307, 2},
      {77, 3.579488, 3.825389, 4}, {76, 3.825389, 4.071291, 3}, {67, 4.071291, 4.551291, 1},
      {74, 4.071291, 4.311291, 5}, {72, 4.311291, 4.551291, 4}, {62, 4.551291, 5.526901, 1},
      {67, 4.551291, 6.014706, 2}, {71, 4.551291, 5.526901, 3}});
  expectPlayedCleanly(r);
}

// A finger let go as the hand moves on, and carried onto the next key before it is up, is lifted
// off that key at once; before, its lift faded in over the moments after its release as it does
// near a press, and the pad stayed below the next key's top. Two passages:
// - the menuet (piano-midi.de), 150 to 152 s (shifted by 149.5 s), right hand: chords down the
//   keys, the middle finger carried onto Eb4;
// - prelude.mid (piano-midi.de), 171.5 to 174.5 s (shifted by 171 s), left hand: octaves leaping
//   up, the ring finger carried onto A1.
TEST(Motion, AFingerLetGoIsLiftedOffTheKeysTheHandCarriesItOnto) {
  {
    const auto [m, r] = planNotes(Hand::Right, {
        {60, 0.544175, 0.688702, 1}, {63, 0.544175, 0.688702, 3}, {67, 0.544175, 0.688702, 5},
        {62, 0.736878, 1.134493, 2}, {66, 0.736878, 1.134493, 4}, {60, 1.134493, 1.547830, 1},
        {63, 1.134493, 1.547830, 2}, {69, 1.134493, 1.547830, 5}, {59, 1.547830, 1.961167, 1},
        {62, 1.547830, 1.961167, 3}, {67, 1.547830, 1.961167, 5}, {57, 1.961167, 2.161247, 1},
        {62, 1.961167, 2.161247, 2}, {66, 1.961167, 2.161247, 4}, {67, 2.161247, 2.361327, 5},
        {55, 2.361327, 2.730266, 1}, {62, 2.361327, 2.730266, 2}, {64, 2.361327, 2.730266, 3}});
    expectPlayedCleanly(r);
  }
  {
    const auto [m, r] = planNotes(Hand::Left, {
        {62, 0.633995, 0.778698, 3}, {58, 0.778698, 1.376314, 5}, {62, 1.077414, 1.376314, 4},
        {31, 1.376314, 1.976772, 4}, {43, 1.376314, 1.976772, 1}, {36, 1.976772, 2.562151, 5},
        {48, 1.976772, 2.562151, 1}, {43, 2.562151, 3.157202, 5}, {55, 2.562151, 3.157202, 1},
        {48, 3.157202, 3.765014, 5}, {60, 3.157202, 3.765014, 1}});
    expectPlayedCleanly(r);
  }
}

// prelude.mid (piano-midi.de), 36 to 42 s (shifted by 35.5 s), right hand: the thumb lets go of
// D4 as the hand leaps down for Bb3, and the hand carries it over C4 before it is up. Lifted
// straight up off C4 it would rise into the index finger over it, so it was left there; it now
// turns away from the hand as it lifts.
TEST(Motion, ALetGoThumbUnderTheIndexTurnsAwayAsItLiftsOffAKey) {
  const auto [m, r] = planNotes(Hand::Right, {
      {82, 0.528618, 0.686513, 4}, {81, 0.686513, 0.844407, 3}, {79, 0.844407, 1.329160, 2},
      {77, 1.329160, 1.487054, 1}, {79, 1.487054, 1.641694, 3}, {81, 1.641694, 1.796333, 5},
      {70, 1.796333, 2.448584, 1}, {76, 1.796333, 2.118913, 3}, {74, 2.118913, 2.448584, 2},
      {65, 2.448584, 3.433317, 1}, {72, 2.791441, 3.117528, 5}, {70, 3.117528, 3.275423, 4},
      {69, 3.275423, 3.433317, 3}, {62, 3.433317, 4.073408, 1}, {67, 3.433317, 3.591212, 3},
      {65, 3.591212, 3.749107, 2}, {67, 3.749107, 3.902953, 3}, {69, 3.902953, 4.044998, 5},
      {58, 4.073408, 5.046437, 1}, {64, 4.073408, 4.367525, 4}, {62, 4.394263, 4.693176, 3},
      {65, 4.720350, 4.992089, 5}, {52, 5.372524, 5.545935, 1}, {57, 5.372524, 5.545935, 3},
      {60, 5.372524, 5.545935, 5}, {50, 5.719345, 5.892756, 1}, {53, 5.719345, 5.892756, 2},
      {57, 5.719345, 5.892756, 4}, {52, 6.066166, 6.239577, 1}, {55, 6.066166, 6.239577, 3},
      {60, 6.066166, 6.239577, 5}});
  expectPlayedCleanly(r);
}

// Contacts the eased corrections leave (one correction making another, or eased too thin) are
// cleared by a last small move of the free fingers. Two passages where they were left:
// - bach_846.mid (piano-midi.de), 138 to 142 s (shifted by 137.5 s), left hand: the index and
//   middle fingers touched as the thumb took E3 after the ring finger's F3;
// - bach_850.mid (piano-midi.de), 121.5 to 124.5 s (shifted by 121 s), right hand: the thumb,
//   let go of E5 and gliding back under the index finger, dipped into B4.
const std::vector<std::array<double, 4>> kBach850ThumbGlide = {
    {66, 0.747010, 3.747010, 1}, {69, 0.747010, 3.747010, 2}, {75, 1.497010, 1.747010, 4},
    {76, 1.747010, 2.497010, 1}, {78, 2.497010, 2.747010, 5}, {71, 2.747010, 3.497010, 1},
    {72, 3.497010, 3.622010, 5}};
TEST(Motion, ContactsTheEasedCorrectionsLeaveAreClearedByALastSmallMove) {
  {
    const auto [m, r] = planNotes(Hand::Left, {
        {50, 0.572495, 1.016043, 5}, {57, 0.814430, 1.056366, 2}, {55, 1.056366, 1.765027, 3},
        {59, 1.056366, 1.292586, 1}, {60, 1.292586, 1.528807, 2}, {62, 1.528807, 2.452376, 1},
        {57, 1.765027, 2.001248, 2}, {55, 2.001248, 2.226812, 3}, {53, 2.226812, 2.452376, 4},
        {52, 2.452376, 2.629541, 5}, {55, 2.452376, 3.397258, 3}, {53, 2.688596, 2.924817, 4},
        {52, 2.924817, 3.161037, 1}, {50, 3.161037, 3.397258, 2}, {48, 3.397258, 3.574423, 3},
        {50, 3.633478, 3.869699, 2}, {48, 3.869699, 4.111634, 3}, {55, 3.869699, 4.353570, 1},
        {47, 4.111634, 4.353570, 4}, {45, 4.353570, 4.786641, 5}, {57, 4.353570, 4.826011, 1}});
    expectPlayedCleanly(r);
  }
  {
    const auto [m, r] = planNotes(Hand::Right, kBach850ThumbGlide);
    EXPECT_EQ(r.notesAccurate, r.notes);
    EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
  }
}

// Chopin, Etude op. 10 no. 3 (the ASAP score at 29.8 s), right hand: A3-Eb4-F#4 with 1-3-5, Eb4
// and F#4 held on over the inner voice's B3 (2), A3 (1), B3, A3. With the thumb on A3 the hand
// cannot hold both: it keeps Eb4, the longer, where it reaches it with the new note, instead of
// keeping neither (the hand used to go where the new note alone put it, and both keys came up).
TEST(Motion, AHandThatCannotKeepEveryHeldKeyKeepsThoseItCan) {
  const auto [m, r] = planNotes(Hand::Right, {
      {57, 0.833240, 1.258240, 1}, {63, 0.833240, 3.401099, 3}, {66, 0.833240, 2.972527, 5},
      {59, 1.261811, 1.686812, 2}, {57, 1.690383, 2.115383, 1}, {59, 2.118955, 2.543955, 2},
      {57, 2.547527, 2.972527, 1}});
  expectPlayedCleanly(r);
  int frames = 0;
  for (double t : m.frameTimes) frames += t >= 1.70 && t < 2.97;
  EXPECT_GE(framesPressed(m, Hand::Right, 3, 63, 0.5, 1.70, 2.97), 0.95 * frames);
}

// Chopin, Etude op. 10 no. 3 (the ASAP score, 5.5 to 8.1 s, shifted by 5.0 s), right hand: B3-F#4
// with 1-4, then G#3-E4-G#4 with 1-3-5, the melody's G#4 held over the inner voice B3 (2), G#3
// (1), B3, G#3. The hand turns for the chord and back for the inner voice; it turns with the
// wrist's moves there, shortly before the notes, not across the whole time between: turning
// early, while the wrist still stood where the held keys were struck, took them from their
// fingers (G#4 was down 34 of 256 frames, E4 22 of 205).
const std::vector<std::array<double, 4>> kChopinMelodyOverInnerVoice = {
    {59, 0.571433, 0.996433, 1}, {66, 0.571433, 0.996433, 4}, {56, 1.000005, 1.425005, 1},
    {64, 1.000005, 2.710720, 3}, {68, 1.000005, 3.139292, 5}, {59, 1.428576, 1.853577, 2},
    {56, 1.857148, 2.282148, 1}, {59, 2.285720, 2.710720, 2}, {56, 2.714292, 3.139292, 1}};
TEST(Motion, TheHandTurnsWithTheWristsMoveNotAcrossAHeldChord) {
  const auto [m, r] = planNotes(Hand::Right, kChopinMelodyOverInnerVoice);
  expectPlayedCleanly(r);
  EXPECT_GE(shareHeldDown(m, Hand::Right, 5, 68, 1.0, 3.139), 0.33);
}

// The same passage: with the thumb on G#3 the hand holds the melody's G#4, an octave on black
// keys, only further in over the keys (the thumb at its key's front), as a chord of those two
// keys is played. The depth path goes there for the thumb's notes, and G#4 stays down to its end
// (before, 99 of 256 frames: it came up at the second G#3).
TEST(Motion, AHeldKeyTheHandReachesOnlyFurtherInKeepsTheHandThere) {
  const auto [m, r] = planNotes(Hand::Right, kChopinMelodyOverInnerVoice);
  expectPlayedCleanly(r);
  EXPECT_GE(shareHeldDown(m, Hand::Right, 5, 68, 1.0, 3.139), 0.95);
}

// menuet.mid (piano-midi.de), 85.8 to 88.2 s (shifted by 85.3 s), left hand: Bb3-D4 held with 4
// and 2 while the thumb plays G4, A4, A4 above. Level, or turned 8 degrees, the hand does not
// reach A4 with the thumb and hold Bb3 with the ring finger; turned 16 degrees and lowered, it
// does (Bb3 was down 42 of 274 frames), and the wrist stays as low as it was found there.
TEST(Motion, AHandTurnsFurtherToKeepAHeldKeyItReachesNoOtherWay) {
  const auto [m, r] = planNotes(Hand::Left, {
      {58, 0.533606, 2.819208, 4}, {62, 0.533606, 2.819208, 2}, {67, 0.533606, 0.914365, 1},
      {69, 0.914365, 1.279640, 1}, {69, 1.279640, 1.655815, 1}, {64, 1.655815, 2.043613, 2},
      {64, 2.043613, 2.819208, 2}, {34, 2.819208, 5.261408, 5}, {41, 2.819208, 5.261408, 2}});
  expectPlayedCleanly(r);
  EXPECT_GE(shareHeldDown(m, Hand::Left, 4, 58, 0.534, 2.819), 0.28);
}

// Children's Corner no. 1 (piano-midi.de), 65.7 to 71.5 s (shifted by 65 s), right hand:
// F#3, Bb3, C4 and Eb4 struck one after another with 2-3-4-5 and all held to the end. The hand
// holds all four only turned 16 degrees, about 40 mm further up the keys; the wrist stays over
// C4 until shortly before Eb4. Turned a tenth of a second early, over the wrist still there, the
// hand took Bb3 and C4 from their fingers (down 65 of 667 and 29 of 631 frames).
TEST(Motion, AHandTurnsOnlyAsItsWristMovesOn) {
  const auto [m, r] = planNotes(Hand::Right, {
      {54, 0.663879, 6.522265, 2}, {58, 0.963969, 6.522265, 3}, {60, 1.262566, 6.522265, 4},
      {63, 1.561162, 6.522265, 5}});
  expectPlayedCleanly(r);
  EXPECT_GE(shareHeldDown(m, Hand::Right, 3, 58, 0.964, 6.522), 0.95);
  EXPECT_GE(shareHeldDown(m, Hand::Right, 4, 60, 1.263, 6.522), 0.95);
}

// Chopin op. 10 no. 3 (ASAP score), 2.57 to 5.14 s (shifted by 1.9 s), right hand: A3-Eb4-F#4
// struck with 1-4-5, then B3, A3, B3, A3 with 2 and 1 under Eb4 and F#4 held on. The chord
// strikes F#4 at its black key's front; the thumb's A3 near its ideal, at the white key's front,
// would take the wrist 5 mm back and F#4 from the little finger (down 95 of 257 frames). The
// inner voice strikes where the wrist holds the chord instead.
TEST(Motion, NotesStruckUnderHeldKeysStrikeWhereTheWristHoldsThem) {
  const auto [m, r] = planNotes(Hand::Right, {
      {57, 0.671431, 1.096431, 1}, {63, 0.671431, 3.239290, 4}, {66, 0.671431, 2.810718, 5},
      {59, 1.100002, 1.525003, 2}, {57, 1.528574, 1.953574, 1}, {59, 1.957146, 2.382146, 2},
      {57, 2.385717, 2.810718, 1}, {59, 2.814289, 3.239290, 1}, {68, 2.814289, 3.239290, 5},
      {57, 3.242861, 3.667861, 1}, {63, 3.242861, 4.096433, 3}, {68, 3.242861, 3.667861, 5}});
  expectPlayedCleanly(r);
  EXPECT_GE(shareHeldDown(m, Hand::Right, 5, 66, 0.672, 2.810), 0.95);
}

// Prelude (piano-midi.de), 165 s, right hand: the middle finger lets go of Eb5 as the hand leaves
// for the line below and swings back toward the thumb across the ring finger coming down on Ab4.
// Turned away from the ring finger in full it meets the index, which is free too: the index is
// pushed and makes way, rather than the middle finger staying where it touches the ring.
TEST(Motion, AFreeFingerMakingWayPushesItsFreeNeighbour) {
  const auto [m, r] = planNotes(Hand::Right, {
      {68, 0.158103, 0.465795, 2}, {69, 0.465795, 0.770364, 3}, {71, 0.770364, 1.390327, 1},
      {72, 1.073394, 3.573891, 2}, {75, 1.073394, 3.573891, 3}, {69, 1.390327, 1.545157, 1},
      {68, 1.545157, 1.699988, 4}, {66, 1.699988, 2.017617, 3}, {68, 2.017617, 2.327278, 4},
      {69, 2.327278, 2.618438, 5}, {66, 2.644907, 2.954568, 3}, {68, 2.954568, 3.264230, 4},
      {69, 3.264230, 3.573891, 1}});
  expectPlayedCleanly(r);
}

// The same bach_850 passage: the thumb going back under the index finger glides low along the
// keys as its keyframes put it. Lifted as other let-go fingers are, by how free it is, it was
// raised at its base into the index finger over it.
TEST(Motion, AThumbGoingBackUnderAFingerIsNotRaisedIntoIt) {
  const auto [m, r] = planNotes(Hand::Right, kBach850ThumbGlide);
  expectPlayedCleanly(r);
}

// The largest change of finger f's (1..5) joints j0 and j1 from one frame to the next (degrees).
double largestJointStep(const Motion& m, Hand side, int f) {
  const HandMotion& hm = side == Hand::Right ? m.right : m.left;
  double most = 0.0;
  for (std::size_t fi = 1; fi < hm.frames.size(); ++fi) {
    for (int j = 0; j < 2; ++j) {
      const std::size_t c = 6 + 4 * static_cast<std::size_t>(f - 1) + static_cast<std::size_t>(j);
      most = std::max(most, std::abs(hm.frames[fi][c] - hm.frames[fi - 1][c]));
    }
  }
  return most;
}

// menuet.mid (piano-midi.de), 38.3 to 39.4 s (shifted by 37.4 s), right hand: E4-G4 with 1-3, then
// the index crosses over onto Eb4 as the hand moves down. The thumb, let go, goes back under the
// index, and it is the thumb that makes way where the two come close: the index is on its way down
// to its key. Shared by the two, the index was turned and raised in one frame (a flick of 30
// degrees) and still touched the thumb near the knuckles.
TEST(Motion, AThumbGoingBackUnderMakesWayForTheFingerComingDown) {
  const auto [m, r] = planNotes(Hand::Right, {
      {64, 0.877746, 1.302255, 1}, {67, 0.877746, 1.302255, 3}, {63, 1.302255, 1.715592, 2},
      {66, 1.302255, 1.715592, 4}, {68, 1.302255, 2.128929, 5}});
  expectPlayedCleanly(r);
  EXPECT_LT(largestJointStep(m, Hand::Right, 2), 22.0);
}

// prelude.mid (piano-midi.de), 11.0 to 14.2 s (shifted by 10.5 s), right hand: the thumb holds C5
// while 4 and 5 play above, the index crosses over onto Bb4, and the thumb goes on at once to A4,
// beyond the index on the thumb's side. It glides there under the index, low along the keys, as a
// thumb going back under does; lifted over C5 and brought down onto A4, it came up into the index
// as the index came down.
TEST(Motion, AThumbGoingOnUnderACrossingFingerGlidesThere) {
  const auto [m, r] = planNotes(Hand::Right, {
      {72, 0.652576, 2.911653, 1}, {79, 0.978663, 1.297812, 5}, {77, 1.297812, 1.610312, 4},
      {79, 1.610312, 2.090845, 5}, {77, 2.090845, 2.253007, 4}, {76, 2.253007, 2.410902, 3},
      {79, 2.410902, 2.568796, 5}, {77, 2.568796, 3.557761, 4}, {70, 2.911653, 3.072944, 2},
      {69, 3.072944, 3.231674, 1}, {70, 3.231674, 4.590386, 2}, {76, 3.557761, 3.896744, 5}});
  expectPlayedCleanly(r);
  EXPECT_LT(largestJointStep(m, Hand::Right, 2), 22.0);
}

// The score MIDI file of ASAP's BWV 846 prelude, 43.0 to 44.5 s (shifted by 42.5 s), left hand of
// the small adult hand: F#2-C3 held with 5-1, then Ab2-F3. The thumb, let go of C3 just beneath
// the index, makes way for it at once as it lifts; turned aside only as it grew free, it touched
// the index near the knuckles.
TEST(Motion, AThumbLetGoBeneathTheIndexMakesWayForItAtOnce) {
  const auto small = loadHandModel(test::sourceDir() / "config/hands/adult-small.toml");
  ASSERT_TRUE(small) << small.error().toString();
  Piece p;
  std::vector<int> fingers;
  for (const auto& n : std::vector<std::array<double, 4>>{{42, 0.500000, 1.498958, 5}, {48, 0.625000, 1.498958, 1},
                                                           {44, 1.500000, 2.498958, 5}, {53, 1.625000, 2.498958, 1}}) {
    p.notes.push_back(note(static_cast<int>(n[0]), Hand::Left, n[1], n[2]));
    fingers.push_back(static_cast<int>(n[3]));
  }
  const Keyboard kb;
  const Motion m = planMotion(p, fingers, kb, *small);
  expectPlayedCleanly(checkMotion(p, fingers, kb, *small, m));
}

// test_scales.xml, 9.0 to 11.3 s (shifted by 8.5 s), left hand: down from C4 with 1-2-3-4, then
// the thumb passes under the ring finger onto F3. Before the hand moves, the thumb does not reach
// across under it to F3: it takes its striking shape where the hand will carry it, and goes along
// low over the keys. Reaching for F3 itself, it swung up to 90 mm above them.
TEST(Motion, AThumbPassingUnderTheHandStaysLowOverTheKeys) {
  const auto [m, r] = planNotes(Hand::Left, {
      {57, 0.500000, 0.750000, 3}, {59, 0.750000, 1.000000, 2}, {60, 1.000000, 1.250000, 1},
      {59, 1.250000, 1.500000, 2}, {57, 1.500000, 1.750000, 3}, {55, 1.750000, 2.000000, 4},
      {53, 2.000000, 2.250000, 1}, {52, 2.250000, 2.500000, 2}, {50, 2.500000, 2.750000, 3},
      {48, 2.750000, 3.000000, 4}});
  expectPlayedCleanly(r);
  expectThumbLow(m, Hand::Left, 1.75, 2.0);
}

// menuet.mid (piano-midi.de), 8.0 to 12.0 s (shifted by 7.5 s), right hand: C5-E5 with 1-3, the
// index over the thumb onto Bb4 as the hand moves down, then the thumb on A4. The thumb, let go of
// C5 and carried by the hand over B4, lifts only as far as clears B4, below the index over it;
// lifted in full it met the index, and the larger movement that cleared both took it up 75 mm
// above the keys in one frame.
TEST(Motion, AThumbCarriedOverAKeyLiftsOnlyClearOfIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {66, 0.977588, 1.178957, 2}, {69, 0.977588, 1.178957, 4}, {68, 1.178957, 1.771250, 3},
      {71, 1.178957, 1.771250, 5}, {69, 1.805924, 2.006004, 3}, {72, 1.805924, 2.006004, 5},
      {64, 2.006004, 2.448460, 1}, {68, 2.006004, 2.448460, 4}, {69, 2.448460, 3.267138, 1},
      {76, 2.448460, 2.655129, 3}, {79, 2.448460, 2.655129, 5}, {74, 2.655129, 2.755814, 2},
      {77, 2.655129, 2.755814, 4}, {76, 2.755814, 2.856498, 3}, {79, 2.755814, 2.856498, 5},
      {74, 2.856498, 3.063167, 2}, {77, 2.856498, 3.063167, 4}, {72, 3.063167, 3.267138, 1},
      {76, 3.063167, 3.267138, 3}, {70, 3.267138, 3.473806, 2}, {74, 3.267138, 3.473806, 5},
      {69, 3.473806, 3.686060, 1}, {72, 3.473806, 3.686060, 3}, {70, 3.686060, 4.306066, 2},
      {74, 3.686060, 4.306066, 4}, {64, 4.099397, 4.920772, 1}, {69, 4.306066, 4.406750, 2},
      {72, 4.306066, 4.406750, 4}, {70, 4.406750, 4.507435, 3}, {74, 4.406750, 4.507435, 5}});
  expectPlayedCleanly(r);
  expectThumbLow(m, Hand::Right, 3.24, 3.47);
}

// Mozart's K. 331/3 (ASAP score), 192.0 to 193.0 s (shifted by 191.5 s), right hand: the octave
// C#5-C#6, then the rolled chord C#5-E5-A5-C#6 with 1-2-4-5, its keys struck 33 ms apart and held
// together. The hand takes the position that reaches the four from the first of them; taken
// note by note, it moved on toward each new key and let the thumb and the index go at once.
TEST(Motion, ARolledChordIsHeldAsOneChord) {
  const auto [m, r] = planNotes(Hand::Right, {
      {73, 0.500000, 0.998958, 1}, {85, 0.500000, 0.873958, 5}, {85, 0.875000, 0.998958, 5},
      {73, 1.000000, 1.498958, 1}, {76, 1.032292, 1.497917, 2}, {81, 1.065625, 1.497917, 4},
      {85, 1.100000, 1.998958, 5}});
  expectPlayedCleanly(r);
  const int want = static_cast<int>((1.45 - 1.12) * m.fps) - 1;  // every frame, all four keys
  EXPECT_GE(framesPressed(m, Hand::Right, 1, 73, 0.5, 1.12, 1.45), want);
  EXPECT_GE(framesPressed(m, Hand::Right, 2, 76, 0.5, 1.12, 1.45), want);
  EXPECT_GE(framesPressed(m, Hand::Right, 4, 81, 0.5, 1.12, 1.45), want);
  EXPECT_GE(framesPressed(m, Hand::Right, 5, 85, 0.5, 1.12, 1.45), want);
}

// bach_846.mid (piano-midi.de), the fugue's last bars from 205.0 s (shifted by 204.7 s), left
// hand: the pedal point C3 held 20 s (finger 3), the voice above it striking C3 again at once
// (finger 5) and going on up D3-E3-F3 with 4-3-2. The little finger holds the key it struck
// again on as the pedal point sounds, while it reaches, and that is no accidental press; before,
// the key came up with the repeated note's end.
TEST(Motion, AKeyStruckAgainUnderAHeldNoteStaysDown) {
  const auto [m, r] = planNotes(Hand::Left, {
      {48, 0.487411, 20.858424, 3}, {48, 1.013819, 1.540227, 5}, {50, 1.540227, 2.066635, 4},
      {52, 2.066635, 2.593043, 3}, {53, 2.593043, 3.369451, 2}, {55, 3.369451, 3.509637, 1},
      {53, 3.509637, 3.649824, 2}, {52, 3.649824, 4.132281, 3}, {57, 4.176140, 4.702456, 1}});
  expectPlayedCleanly(r);
  EXPECT_GE(framesPressed(m, Hand::Left, 5, 48, 0.5, 1.6, 4.7), static_cast<int>((4.7 - 1.6) * m.fps) - 1);
  Piece twice;
  twice.notes = {note(48, Hand::Left, 0.5, 20.0), note(48, Hand::Left, 1.0, 1.5)};
  const std::vector<double> until = keyHeldUntil(twice);
  EXPECT_NEAR(until[0], 1.0 - MotionConfig{}.repeatLiftSec, 1e-12);
  EXPECT_DOUBLE_EQ(until[1], 20.0);
}

// prelude.mid (piano-midi.de), 115.3 to 117.3 s (shifted by 115 s), left hand: two rolls of a
// tenth and more, A3-E4-C5 (5-2-1) and A2-E3-C#4 (5-3-2), their keys 35 ms apart. No hand holds
// either whole; the hand moves on through each roll as it strikes it. Holding each key as it
// struck the next, it stood over the first ones and then leapt 73 mm in a frame to the last
// (8.7 m/s); now 48 mm (5.8 m/s: each key's own range still holds the hand a little while).
TEST(Motion, AHandMovesOnThroughARollTooWideToHold) {
  const auto [m, r] = planNotes(Hand::Left, {
      {57, 0.409477, 2.099704, 5}, {64, 0.444477, 2.099704, 2}, {72, 0.479477, 2.099704, 1},
      {45, 2.099704, 3.763681, 5}, {52, 2.134704, 3.763681, 3}, {61, 2.169704, 3.763681, 2}});
  expectPlayedCleanly(r);
  // Frame to frame, from each roll's first key to its last (m/s).
  double most = 0.0;
  for (std::size_t fi = 1; fi < m.frameTimes.size(); ++fi) {
    const double t = m.frameTimes[fi];
    if ((t > 0.41 && t <= 0.48) || (t > 2.10 && t <= 2.17)) {
      most = std::max(most, std::abs(m.left.frames[fi][0] - m.left.frames[fi - 1][0]) * m.fps / 1000.0);
    }
  }
  EXPECT_LT(most, 7.0);
}

// The largest move of finger f's (1..5) pad from one frame to the next in the hand's frame (the
// wrist's own move taken away), mm.
double largestPadStepInHand(const Motion& m, Hand side, int f) {
  const HandModel& hand = defaultHandModel();
  const HandMotion& hm = side == Hand::Right ? m.right : m.left;
  double most = 0.0;
  for (std::size_t fi = 1; fi < hm.frames.size(); ++fi) {
    auto rel = [&](std::size_t k) {
      const glm::dvec3 wrist(hm.frames[k][0], hm.frames[k][1], hm.frames[k][2]);
      return padPosition(hand, side, HandPose::fromParams(hm.frames[k]), f - 1) - wrist;
    };
    most = std::max(most, glm::length(rel(fi) - rel(fi - 1)));
  }
  return most;
}

// prelude.mid (piano-midi.de), 75.0 to 75.8 s (shifted by 74.5 s), right hand: B3 with the thumb,
// held (as the file has it) while 2, 3 and 4 go up to F#4, and the thumb passes under onto A4. It
// lets go of B3 early enough to get to A4 (its pad moving at most 55 mm a frame in the hand, at
// 120 fps); held to the last moment it leapt 70 mm across under the hand in a frame (110 mm in the
// whole piece).
TEST(Motion, AFingerGoingOnToAFarKeyLetsGoInTimeToGetThere) {
  const auto [m, r] = planNotes(Hand::Right, {
      {59, 0.674543, 1.061930, 1}, {61, 0.674543, 0.801528, 2}, {63, 0.769681, 0.898096, 3},
      {66, 0.865838, 0.995923, 4}, {69, 0.963243, 1.092986, 1}, {73, 1.061930, 1.807272, 3}});
  expectPlayedCleanly(r);
  EXPECT_LT(largestPadStepInHand(m, Hand::Right, 1), 55.0);
}

// menuet.mid (piano-midi.de), 102.4 s (shifted by 101.9 s), left hand, at 60 frames a second: the
// rolled D2-A2-F#3, A2 and F#3 both with the index, 54 ms apart. Letting go of A2 in time to get to
// F#3, the index still holds it down into the first frame after its onset: a note that no frame
// shows pressed is not seen played.
TEST(Motion, AFingerLettingGoEarlyStillShowsItsKeyDownInAFrame) {
  Piece p;
  p.notes = {note(38, Hand::Left, 0.501, 0.660), note(45, Hand::Left, 0.555, 0.660), note(54, Hand::Left, 0.609, 0.660)};
  MotionConfig cfg;
  cfg.fps = 60.0;
  const auto [m, r] = planFingered(p, {5, 2, 2}, cfg);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
}

// prelude.mid (piano-midi.de), 79.5 to 80.3 s (shifted by 79 s), right hand, at 60 frames a
// second: Ab4-B4-C#5 with 1-2-3, Ab4 held on, then Eb5 with 4 and E5 with the thumb as the hand
// moves up. The hand soon carries the thumb beyond holding E5 (it lets go 10 ms after the strike),
// but not before the first frame after the onset shows the key down.
TEST(Motion, AKeyTheHandCannotHoldStillShowsDownInAFrame) {
  MotionConfig cfg;
  cfg.fps = 60.0;
  const auto [m, r] = planNotes(Hand::Right, {
      {75, 0.570230, 0.761313, 4}, {68, 0.761313, 2.390697, 1}, {71, 0.761313, 1.146214, 2},
      {73, 0.761313, 0.887497, 3}, {75, 0.855851, 0.983447, 4}, {76, 0.951395, 1.080640, 1},
      {78, 1.048172, 1.178472, 2}, {80, 1.146214, 1.729390, 3}}, cfg);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
}

// bach_846.mid (piano-midi.de), 184.5 to 185.6 s (shifted by 184 s), right hand, at 60 frames a
// second: a turn G5-A5-G5 with 3-4-3 over the held E5, each 62 ms. A frame comes up to 17 ms after
// an onset; between the strike and the next keyframe the pad sagged as the hand moved, and the
// frame after A5's onset showed the key 78 % down. A hold keyframe at that frame keeps it pressed.
TEST(Motion, TheFrameAfterAStrikeShowsTheKeyPressedAtAnyFrameRate) {
  for (const double fps : {60.0, 120.0}) {
    MotionConfig cfg;
    cfg.fps = fps;
    const auto [m, r] = planNotes(Hand::Right, {
        {74, 0.595944, 1.072134, 2}, {77, 0.595944, 0.834039, 4}, {79, 0.834039, 1.072134, 5},
        {76, 1.072134, 1.568002, 1}, {79, 1.072134, 1.134118, 3}, {81, 1.134118, 1.196101, 4},
        {79, 1.196101, 1.258085, 3}, {77, 1.320068, 1.444035, 2}, {79, 1.444035, 1.568002, 3},
        {69, 1.568002, 2.044193, 1}, {81, 1.568002, 1.746574, 5}}, cfg);
    EXPECT_EQ(r.notesAccurate, r.notes) << fps << " fps: " << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  }
}

// bach_invention4.xml, 27.5 to 30.0 s (shifted by 27 s), right hand: D4 with the thumb, 3 over it
// onto C4, and the thumb back onto D4 at once. The thumb does not glide under the middle finger
// toward the thumb's side there, since its next key lies the other way: it came up into the index.
TEST(Motion, AThumbGoingOnToTheOtherSideOfACrossingFingerDoesNotGlideUnderIt) {
  const auto [m, r] = planNotes(Hand::Right, {
      {72, 0.500000, 0.666667, 3}, {71, 0.666667, 0.833333, 2}, {69, 0.833333, 1.000000, 1},
      {68, 1.000000, 1.166667, 4}, {69, 1.166667, 1.333333, 5}, {68, 1.333333, 1.500000, 4},
      {66, 1.500000, 1.666667, 3}, {64, 1.666667, 1.833333, 2}, {62, 1.833333, 2.000000, 1},
      {60, 2.000000, 2.166667, 3}, {62, 2.166667, 2.333333, 1}, {64, 2.333333, 2.500000, 2},
      {66, 2.500000, 2.666667, 3}, {68, 2.666667, 2.833333, 4}, {69, 2.833333, 3.000000, 5},
      {62, 3.000000, 3.166667, 1}});
  expectPlayedCleanly(r);
}

// Mozart, K. 331, third movement, bars 25-27 (the score MIDI file of the ASAP performances, 63.0
// to 65.5 s), right hand: the thumb holds A5 while the hand sets off down the keyboard for 4 on
// G#5. Held on, the thumb would be turned under the hand past the middle finger's knuckle, and on
// its release it would swing back out through the index finger. It lets go first.
TEST(Motion, AThumbTheHandMovesOnFromLetsGoBeforeItIsTurnedUnderTheHand) {
  const auto [m, r] = planNotes(Hand::Right, {
      {68, 0.500, 0.749, 1}, {80, 0.500, 0.749, 4}, {64, 0.750, 0.999, 1}, {76, 0.750, 0.999, 4},
      {69, 1.000, 1.499, 1}, {81, 1.000, 1.499, 4}, {85, 1.500, 1.624, 4}, {86, 1.625, 1.749, 5},
      {85, 1.750, 1.874, 4}, {83, 1.875, 1.999, 2}, {81, 2.000, 2.124, 1}, {83, 2.125, 2.249, 2},
      {81, 2.250, 2.374, 1}, {80, 2.375, 2.499, 4}, {78, 2.500, 2.624, 3}, {81, 2.625, 2.749, 5},
      {80, 2.750, 2.874, 4}, {78, 2.875, 2.999, 3}, {77, 3.000, 3.124, 2}});
  expectPlayedCleanly(r);
  // While the thumb keeps a key down, its pad is never beyond the middle finger's knuckle.
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  int held = 0;
  for (const auto& frame : m.right.frames) {
    const HandGeometry g = forwardKinematics(hand, Hand::Right, HandPose::fromParams(frame));
    const glm::dvec3& pad = g.fingers[0].padMm;
    const int k = keyUnder(kb, pad.x, pad.y);
    if (k < 0 || kb.key(k).topZMm - pad.z < 0.5 * kb.key(k).travelMm) continue;
    ++held;
    EXPECT_LE(pad.x, g.fingers[2].jointMm[0].x) << "thumb pad " << pad.x << " mm, middle knuckle " << g.fingers[2].jointMm[0].x;
  }
  EXPECT_GT(held, 20);
}

// Clair de lune, bars 39-40 (75.23 to 76.77 s, shifted by 74.1 s), left hand: the thumb lets go of Bb2 as the hand
// sets off for Gb3-Bb3-Db4 (5-3-1). Let go, it comes up over its key at once; lingering there
// while the hand carries it, it would meet the index finger on the way.
TEST(Motion, AKeyTheHandTakesFromTheFingerIsLeftQuickly) {
  // (To the microsecond, on the file's frame grid: this single frame's contact depends on it.)
  const auto [m, r] = planNotes(Hand::Left, {
      {34, 1.128642, 3.181393, 5}, {46, 1.128642, 3.181393, 1}, {54, 1.656843, 2.163600, 5},
      {58, 1.656843, 2.667107, 3}, {61, 1.656843, 2.667107, 1}, {56, 2.163600, 2.667107, 4}});
  expectPlayedCleanly(r);
  EXPECT_GE(m.heldReleasedEarly, 1);  // the thumb's Bb2
}

// A finger crossing over the thumb onto the key beside it (two runs of the Mozart sonata K. 545,
// 3 over 1, as the plan fingers them): the thumb lets go as the finger comes down and slides
// back under the hand low along the keys, instead of rising into the finger over it; before,
// it touched the crossing finger as that finger pressed.
TEST(Motion, AThumbAFingerCrossesOverGoesBackUnderIt) {
  struct N {
    int pitch, finger;
    double on, off;
  };
  struct Run {
    Hand hand;
    std::vector<N> notes;
    std::size_t thumb, crossing;  // the thumb's note and the crossing finger's
  };
  const Run runs[] = {
      {Hand::Right,
       {{76, 1, 0.6875, 0.8125}, {83, 5, 0.8125, 0.9375}, {81, 3, 0.9375, 1.0625}, {80, 2, 1.0625, 1.1875},
        {77, 1, 1.1875, 1.3125}, {76, 3, 1.3125, 1.4375}, {74, 2, 1.4375, 1.5625}, {72, 1, 1.5625, 2.0625}},
       4, 5},
      {Hand::Left,
       {{53, 5, 0.5625, 0.8125}, {55, 4, 0.8125, 0.9375}, {57, 3, 0.9375, 1.0625}, {58, 2, 1.0625, 1.1875},
        {60, 1, 1.1875, 1.3125}, {62, 3, 1.3125, 1.4375}, {64, 2, 1.4375, 1.5625}, {65, 1, 1.5625, 1.6875},
        {64, 2, 1.6875, 1.8125}},
       4, 5}};
  for (const Run& run : runs) {
    Piece p;
    std::vector<int> fingers;
    for (const N& n : run.notes) {
      p.notes.push_back(note(n.pitch, run.hand, n.on, n.off));
      fingers.push_back(n.finger);
    }
    const auto [m, r] = planFingered(p, fingers);
    EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
    EXPECT_EQ(r.collisions, 0) << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
    EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
    // After its release, until it is past the crossing finger's key, the thumb's pad stays
    // within a few millimetres of the white tops.
    const HandModel& hand = defaultHandModel();
    const HandMotion& hm = run.hand == Hand::Right ? m.right : m.left;
    const double off = p.notes[run.thumb].offsetSec, crossX = m.strikes[run.crossing].targetMm.x;
    const double toThumb = run.hand == Hand::Right ? -1.0 : 1.0;
    double highest = -1e9;
    int frames = 0;
    for (std::size_t f = 0; f < m.frameTimes.size(); ++f) {
      if (m.frameTimes[f] < off + 0.01) continue;
      const glm::dvec3 pad = forwardKinematics(hand, run.hand, HandPose::fromParams(hm.frames[f])).fingers[0].padMm;
      if ((pad.x - crossX) * toThumb > 10.0) break;  // past it
      highest = std::max(highest, pad.z);
      ++frames;
    }
    EXPECT_GT(frames, 2) << handName(run.hand);  // it does not jump past
    EXPECT_LT(highest, 8.0) << handName(run.hand);
  }
}

// A chord wider than the hand: the note it cannot reach is reported, and the finger that
// does not reach it presses no other key on its way.
TEST(Motion, AKeyOutOfReachIsReportedAndNoOtherKeyPressed) {
  Piece p;
  p.notes = {note(41, Hand::Left, 0.5, 1.5), note(48, Hand::Left, 0.5, 1.5), note(57, Hand::Left, 0.5, 1.5)};
  const std::vector<int> fingers = {5, 3, 1};  // F2-C3-A3: a tenth, beyond the medium hand
  const auto [m, r] = planFingered(p, fingers);
  EXPECT_LT(r.notesAccurate, r.notes);
  EXPECT_FALSE(m.notesOfConcern.empty());
  EXPECT_EQ(r.accidentalPresses, 0) << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
}

// A chord wider than the hand (prelude.mid's left-hand tenths, F2-C3-A3 with 5-2-1, and its
// mirror in the right hand, C4-A4-E5 with 1-2-5) plays the notes it reaches together, the fewest
// left out, keeping the outer voice: in the left hand the bass (the thumb's top note is left
// out), in the right hand the top. Stretching toward every note instead reaches only one of them.
TEST(Motion, AChordWiderThanTheHandPlaysWhatItReachesKeepingTheOuterVoice) {
  struct Case {
    Hand hand;
    std::vector<int> pitches, fingers;
    const char* leftOut;
  };
  for (const Case& c : {Case{Hand::Left, {41, 48, 57}, {5, 2, 1}, "A3"}, Case{Hand::Right, {60, 69, 76}, {1, 2, 5}, "C4"}}) {
    Piece p;
    for (int pitch : c.pitches) p.notes.push_back(note(pitch, c.hand, 0.5, 1.5));
    const auto [m, r] = planFingered(p, c.fingers);
    const std::string hand = handName(c.hand);
    EXPECT_EQ(r.notesAccurate, 2) << hand << ": " << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
    ASSERT_EQ(r.inaccurate.size(), 1u) << hand;
    EXPECT_NE(r.inaccurate[0].find(std::string("(") + c.leftOut + " at"), std::string::npos) << hand << ": " << r.inaccurate[0];
    bool named = false;
    for (const std::string& s : m.notesOfConcern) {
      named = named || (s.find(std::string("(") + c.leftOut + " at") != std::string::npos && s.find("wider than the hand") != std::string::npos);
    }
    EXPECT_TRUE(named) << hand << ": " << (m.notesOfConcern.empty() ? "" : m.notesOfConcern[0]) << " | " << r.inaccurate[0];
    EXPECT_EQ(r.accidentalPresses, 0) << hand << ": " << (r.accidentalExamples.empty() ? "" : r.accidentalExamples[0]);
    EXPECT_EQ(r.collisions, 0) << hand << ": " << (r.collisionExamples.empty() ? "" : r.collisionExamples[0]);
  }
}

// Before a leap the hand leaves the held note early enough to travel at a comfortable speed,
// instead of flying across the keyboard in the last few milliseconds.
TEST(Motion, TheHandSetsOffBeforeALeap) {
  Piece p;
  p.notes = {note(48, Hand::Right, 0.5, 1.0), note(84, Hand::Right, 1.0, 1.5), note(48, Hand::Right, 1.5, 2.0)};
  const std::vector<int> fingers = {1, 5, 1};
  MotionConfig late;
  late.leapComfortMmPerSec = 0.0;  // only handLeavesSec
  const MotionCheckReport eager = planFingered(p, fingers).r;
  const MotionCheckReport rushed = planFingered(p, fingers, late).r;
  EXPECT_EQ(eager.notesAccurate, eager.notes);
  // The leap is 490 mm: at 1.5 m/s it takes a third of a second, half of each note at most.
  EXPECT_LT(eager.peakSpeedRightMps, 0.5 * rushed.peakSpeedRightMps);
  EXPECT_LT(eager.peakSpeedRightMps, 4.0);
  EXPECT_EQ(eager.accidentalPresses, 0) << (eager.accidentalExamples.empty() ? "" : eager.accidentalExamples[0]);
}

}  // namespace
}  // namespace kenban
