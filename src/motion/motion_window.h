// MotionWindow: the live motion, planned over a window ahead of the player and kept continuous
// with what was already shown. Times are timeline seconds (the piece's own time, which the
// session maps to the player's). Frames lie on one grid, k / fps, so that successive plans line
// up frame for frame.
//
// Each update plans the notes around [fromSec, toSec] (with a little context on either side, so
// that the trajectories are the ones a whole-piece plan would give there) and replaces the
// frames from the seam on: up to the seam the frames already planned stay; over blendSec after
// it the old and new frames are blended with a C1 weight; after that the new plan stands, up to
// blendSec before the window's end, where it blends back into frames planned beyond the window.
// Frames stay until forget() drops them.
#pragma once

#include <deque>
#include <limits>
#include <span>
#include <vector>

#include "motion/motion.h"

namespace kenban {

struct MotionWindowConfig {
  double contextBeforeSec = 2.0;  // notes planned before the window, for the trajectories
  double contextAfterSec = 1.0;   // and after it
  double blendSec = 0.15;         // old and new plans are blended over this after the seam
};

// Plain data for the renderer: the frames of [fromSec, toSec] on the grid.
struct MotionSnapshot {
  double fps = 120.0;
  std::vector<double> frameTimes;
  std::vector<std::array<double, kPoseParams>> right, left;  // one per frame time
  bool rightUsed = false, leftUsed = false;
};

class MotionWindow {
 public:
  MotionWindow(const Keyboard& keyboard, const HandModel& hand, MotionConfig config = {},
               MotionWindowConfig window = {});

  // Plans the notes of `piece` (fingers per note, 0 = not played) for [fromSec, toSec]; frames
  // before seamSec (clamped to the planned range) keep their earlier values. The piece may grow
  // between calls (free play), and the fingers may change ahead of the seam.
  void update(const Piece& piece, std::span<const int> fingers, double fromSec, double toSec,
              double seamSec);

  // Drops the frames before beforeSec (behind the player), keeping at least the last one.
  void forget(double beforeSec);

  // The frames of [fromSec, toSec] that have been planned (empty where none).
  MotionSnapshot snapshot(double fromSec, double toSec) const;

  // The pose parameters of one hand at timeline time t (the nearest planned frame), false where
  // nothing is planned.
  bool poseAt(Hand hand, double t, std::array<double, kPoseParams>& out) const;

  double plannedFromSec() const;
  double plannedToSec() const;

 private:
  Keyboard keyboard_;
  HandModel hand_;
  MotionConfig config_;
  MotionWindowConfig window_;
  long firstFrame_ = 0;  // grid index of frames_[0]
  std::deque<std::array<double, kPoseParams>> right_, left_;  // O(1) to forget the oldest
  bool rightUsed_ = false, leftUsed_ = false;
  // Per hand (right, left), the grid index of the latest frame a plan has written; the frames
  // after it only rest where the hand was left.
  std::array<long, 2> plannedLast_{std::numeric_limits<long>::min(), std::numeric_limits<long>::min()};
};

}  // namespace kenban
