// The live motion window: a whole-piece window is the offline plan; a window stepping through a
// piece as a player would keeps every frame before its seam, has no jump at the seam, and still
// plays every key.
#include <gtest/gtest.h>

#include <cmath>

#include "fingering/planner.h"
#include "motion/check.h"
#include "motion/motion_window.h"

namespace kenban {
namespace {

Piece scaleUpAndDown(Hand hand, double dt) {
  const std::vector<int> up = {60, 62, 64, 65, 67, 69, 71, 72, 74, 76, 77, 79};
  std::vector<int> ps = up;
  for (auto it = up.rbegin() + 1; it != up.rend(); ++it) ps.push_back(*it);
  Piece p;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    Note n;
    n.onsetSec = 0.5 + i * dt;
    n.offsetSec = n.onsetSec + dt;
    n.pitch = hand == Hand::Left ? ps[i] - 24 : ps[i];
    n.hand = hand;
    p.notes.push_back(n);
  }
  return p;
}

// Both hands: the scale in the right, the same a little later in the left.
Piece twoHands() {
  Piece p = scaleUpAndDown(Hand::Right, 0.25);
  for (Note n : scaleUpAndDown(Hand::Left, 0.3).notes) p.notes.push_back(n);
  return p;
}

// The motion stored in a window turned into a Motion for the check.
Motion asMotion(const MotionSnapshot& s) {
  Motion m;
  m.fps = s.fps;
  m.frameTimes = s.frameTimes;
  m.right.side = Hand::Right;
  m.left.side = Hand::Left;
  m.right.used = s.rightUsed;
  m.left.used = s.leftUsed;
  m.right.frames = s.right;
  m.left.frames = s.left;
  return m;
}

TEST(MotionWindow, AWholePieceWindowIsTheOfflinePlan) {
  const Piece p = twoHands();
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult plan = planFingering(p, kb, hand);
  const Motion offline = planMotion(p, plan.finger, kb, hand);
  MotionWindow w(kb, hand);
  w.update(p, plan.finger, 0.0, offline.frameTimes.back(), 0.0);
  const MotionSnapshot s = w.snapshot(0.0, 1e9);
  ASSERT_EQ(s.frameTimes.size(), offline.frameTimes.size());
  for (std::size_t f = 0; f < s.frameTimes.size(); ++f) {
    ASSERT_DOUBLE_EQ(s.frameTimes[f], offline.frameTimes[f]);
    for (int c = 0; c < kPoseParams; ++c) {
      ASSERT_DOUBLE_EQ(s.right[f][c], offline.right.frames[f][c]) << "frame " << f << " param " << c;
      ASSERT_DOUBLE_EQ(s.left[f][c], offline.left.frames[f][c]) << "frame " << f << " param " << c;
    }
  }
}

// A window reaching past the piece's end: after the last plan's last frame the hands rest where
// that plan leaves them, not in a pose left over from an earlier, shorter window.
TEST(MotionWindow, PastThePiecesEndTheHandsRestWhereTheLastPlanLeftThem) {
  const Piece p = twoHands();
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult plan = planFingering(p, kb, hand);
  MotionWindow w(kb, hand);
  w.update(p, plan.finger, 0.0, 3.0, 0.0);
  w.update(p, plan.finger, 2.6, 12.0, 2.6);
  double end = 0.0;
  for (const Note& n : p.notes) end = std::max(end, n.offsetSec);
  const MotionSnapshot s = w.snapshot(end + 0.5, 12.0);  // well after the last release
  ASSERT_GT(s.frameTimes.size(), 100u);
  const Motion offline = planMotion(p, plan.finger, kb, hand);
  for (std::size_t i = 0; i < s.frameTimes.size(); ++i) {
    for (int c = 0; c < kPoseParams; ++c) {
      ASSERT_NEAR(s.right[i][c], offline.right.frames.back()[c], 1e-9) << "right, t " << s.frameTimes[i] << ", parameter " << c;
      ASSERT_NEAR(s.left[i][c], offline.left.frames.back()[c], 1e-9) << "left, t " << s.frameTimes[i] << ", parameter " << c;
    }
  }
}

TEST(MotionWindow, SteppingThroughAPieceKeepsTheShownFramesAndHasNoJumpAtTheSeam) {
  const Piece p = twoHands();
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult plan = planFingering(p, kb, hand);
  const Motion offline = planMotion(p, plan.finger, kb, hand);
  // The largest frame-to-frame step of any parameter in the offline plan: what "no jump" means.
  double offlineStep = 0.0;
  for (const HandMotion* h : {&offline.right, &offline.left}) {
    for (std::size_t f = 1; f < h->frames.size(); ++f) {
      for (int c = 0; c < kPoseParams; ++c) {
        offlineStep = std::max(offlineStep, std::abs(h->frames[f][c] - h->frames[f - 1][c]));
      }
    }
  }
  MotionWindow w(kb, hand);
  const double end = offline.frameTimes.back();
  // What a viewer saw: each frame as it was when it fell behind the seam.
  MotionSnapshot shown;
  double prev = 0.0;
  int updates = 0;
  auto take = [&](double from, double to) {
    const MotionSnapshot part = w.snapshot(from, to);
    for (std::size_t i = 0; i < part.frameTimes.size(); ++i) {
      if (part.frameTimes[i] >= to && to < 1e9) break;
      if (!shown.frameTimes.empty() && part.frameTimes[i] <= shown.frameTimes.back() + 1e-9) continue;
      shown.frameTimes.push_back(part.frameTimes[i]);
      shown.right.push_back(part.right[i]);
      shown.left.push_back(part.left[i]);
    }
    shown.fps = part.fps;
    shown.rightUsed = part.rightUsed;
    shown.leftUsed = part.leftUsed;
  };
  for (double now = 0.0; now <= end; now += 0.4) {
    // Frames before the seam are final: an update may change only what lies after it.
    const MotionSnapshot before = w.snapshot(now - 0.5, now - 1e-6);
    w.update(p, plan.finger, now, now + 2.0, now);
    ++updates;
    const MotionSnapshot after = w.snapshot(now - 0.5, now - 1e-6);
    ASSERT_EQ(after.frameTimes.size(), before.frameTimes.size());
    for (std::size_t i = 0; i < after.frameTimes.size(); ++i) {
      if (after.frameTimes[i] >= now) continue;
      for (int c = 0; c < kPoseParams; ++c) {
        ASSERT_EQ(after.right[i][c], before.right[i][c]) << "t " << after.frameTimes[i];
        ASSERT_EQ(after.left[i][c], before.left[i][c]) << "t " << after.frameTimes[i];
      }
    }
    if (now > 0.0) take(prev, now);
    prev = now;
  }
  take(prev, 1e9);
  EXPECT_GT(updates, 10);
  const MotionSnapshot& s = shown;
  ASSERT_FALSE(s.frameTimes.empty());
  for (std::size_t f = 1; f < s.frameTimes.size(); ++f) {
    ASSERT_NEAR(s.frameTimes[f] - s.frameTimes[f - 1], 1.0 / s.fps, 1e-9);
  }
  double windowStep = 0.0;
  for (const auto* v : {&s.right, &s.left}) {
    for (std::size_t f = 1; f < v->size(); ++f) {
      for (int c = 0; c < kPoseParams; ++c) windowStep = std::max(windowStep, std::abs((*v)[f][c] - (*v)[f - 1][c]));
    }
  }
  std::printf("[ measured ] largest frame-to-frame step: offline %.2f, stepped window %.2f\n", offlineStep, windowStep);
  EXPECT_LE(windowStep, 1.25 * offlineStep + 0.5);
  // And the stepped window still plays every key, as the check measures it.
  const MotionCheckReport r = checkMotion(p, plan.finger, kb, hand, asMotion(s));
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
  EXPECT_EQ(r.jointViolations, 0);
}

TEST(MotionWindow, AHandWithNoNotesAheadRestsWhereItWas) {
  const Piece p = scaleUpAndDown(Hand::Right, 0.25);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult plan = planFingering(p, kb, hand);
  MotionWindow w(kb, hand);
  w.update(p, plan.finger, 0.0, 3.0, 0.0);
  std::array<double, kPoseParams> lastBefore{};
  ASSERT_TRUE(w.poseAt(Hand::Right, w.plannedToSec(), lastBefore));
  // Far beyond the last note: nothing to plan there, the hand holds its last pose.
  w.update(p, plan.finger, 30.0, 32.0, 30.0);
  std::array<double, kPoseParams> at31{};
  ASSERT_TRUE(w.poseAt(Hand::Right, 31.0, at31));
  for (int c = 0; c < kPoseParams; ++c) EXPECT_EQ(at31[c], lastBefore[c]) << c;
  EXPECT_GE(w.plannedToSec(), 31.9);
  EXPECT_FALSE(w.poseAt(Hand::Left, 1.0, at31));
}

// A change of fingers in the middle of a planned piece re-plans that stretch only: the frames
// before its seam and after its end stay, and it blends into both without a jump.
TEST(MotionWindow, AChangeInTheMiddleBlendsInAndOutOfTheFramesAround) {
  const Piece p = scaleUpAndDown(Hand::Right, 0.25);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  const PlanResult plan = planFingering(p, kb, hand);
  const Motion offline = planMotion(p, plan.finger, kb, hand);
  MotionWindow w(kb, hand);
  const double end = offline.frameTimes.back();
  w.update(p, plan.finger, 0.0, end, 0.0);
  const MotionSnapshot before = w.snapshot(0.0, end);
  // Another finger on two notes in the middle (the planner's second choice there).
  std::vector<int> other = plan.finger;
  other[8] = other[8] == 3 ? 2 : 3;
  other[9] = other[9] == 4 ? 3 : 4;
  const double from = p.notes[8].onsetSec - 0.2, to = p.notes[9].offsetSec + 0.2;
  w.update(p, other, from, to, from);
  const MotionSnapshot after = w.snapshot(0.0, end);
  ASSERT_EQ(after.frameTimes.size(), before.frameTimes.size());
  double step = 0.0, stepBefore = 0.0;
  int changed = 0;
  for (std::size_t f = 0; f < after.frameTimes.size(); ++f) {
    const double t = after.frameTimes[f];
    for (int c = 0; c < kPoseParams; ++c) {
      if (t < from || t > to) {
        ASSERT_EQ(after.right[f][c], before.right[f][c]) << "t " << t;
      }
      changed += after.right[f][c] != before.right[f][c];
      if (f > 0) {
        step = std::max(step, std::abs(after.right[f][c] - after.right[f - 1][c]));
        stepBefore = std::max(stepBefore, std::abs(before.right[f][c] - before.right[f - 1][c]));
      }
    }
  }
  // No frame steps much further than the offline motions of either fingering do.
  const Motion offlineOther = planMotion(p, other, kb, hand);
  double stepOther = 0.0;
  for (std::size_t f = 1; f < offlineOther.right.frames.size(); ++f) {
    for (int c = 0; c < kPoseParams; ++c) {
      stepOther = std::max(stepOther, std::abs(offlineOther.right.frames[f][c] - offlineOther.right.frames[f - 1][c]));
    }
  }
  EXPECT_GT(changed, 0);
  EXPECT_LE(step, 1.25 * std::max(stepBefore, stepOther) + 0.5);
}

}  // namespace
}  // namespace kenban
