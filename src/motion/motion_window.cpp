// Sections: the window's notes; merging a new plan into the frames; reading frames.
#include "motion/motion_window.h"

#include <algorithm>
#include <cmath>

namespace kenban {

namespace {

// 3u^2 - 2u^3 on [0, 1]: the blend weight, C1 at both ends.
double ease(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

}  // namespace

MotionWindow::MotionWindow(const Keyboard& keyboard, const HandModel& hand, MotionConfig config,
                           MotionWindowConfig window)
    : keyboard_(keyboard), hand_(hand), config_(config), window_(window) {}

// --- the window's notes -------------------------------------------------------------------------
void MotionWindow::update(const Piece& piece, std::span<const int> fingers, double fromSec,
                          double toSec, double seamSec) {
  if (toSec < fromSec) return;
  // The notes around the window (held notes that reach into it included), at their own times,
  // so that the frames fall on the same grid as every other plan.
  Piece sub;
  std::vector<int> subFingers;
  const double lo = fromSec - window_.contextBeforeSec, hi = toSec + window_.contextAfterSec;
  for (std::size_t i = 0; i < piece.notes.size() && i < fingers.size(); ++i) {
    const Note& n = piece.notes[i];
    if (n.onsetSec > hi || (n.onsetSec < lo && n.offsetSec < lo)) continue;
    sub.notes.push_back(n);
    subFingers.push_back(fingers[i]);
  }
  MotionConfig cfg = config_;
  cfg.framesFromSec = std::max(0.0, fromSec);
  cfg.framesToSec = toSec;
  const Motion m = planMotion(sub, subFingers, keyboard_, hand_, cfg);

  // --- merging a new plan into the frames ---
  const double fps = config_.fps;
  // The window's grid range; the plan has frames for part of it (none past the last note), and
  // the hands rest in their last pose beyond.
  const long winFirst = static_cast<long>(std::ceil(std::max(0.0, fromSec) * fps - 1e-9));
  const long winLast = static_cast<long>(std::floor(toSec * fps + 1e-9));
  if (winLast < winFirst) return;
  const long newFirst = m.frameTimes.empty() ? winFirst : std::lround(m.frameTimes.front() * fps);
  const long newLast = newFirst + static_cast<long>(m.frameTimes.size()) - 1;
  // In place: the frames stay where they are; the window's frames are replaced (blended at its
  // seam and end), and the store grows at either end as needed, the hands resting there.
  if (right_.empty() && m.frameTimes.empty()) return;  // nothing planned yet, nothing to rest on
  const long first0 = right_.empty() ? winFirst : std::min(firstFrame_, winFirst);
  const long hiNeeded = std::max(newLast, winLast);
  const bool hadFrames = !right_.empty();
  const long oldLast = hadFrames ? firstFrame_ + static_cast<long>(right_.size()) - 1 : winFirst - 1;
  for (int h = 0; h < 2; ++h) {
    std::deque<std::array<double, kPoseParams>>& st = h == 0 ? right_ : left_;
    const HandMotion& nm = h == 0 ? m.right : m.left;
    const bool oldUsed = h == 0 ? rightUsed_ : leftUsed_;
    // Grow: before the first frame the hand is where it first is, after the last where it last is.
    const std::array<double, kPoseParams> first = hadFrames ? st.front() : (nm.used ? nm.frames.front() : std::array<double, kPoseParams>{});
    const std::array<double, kPoseParams> last = hadFrames ? st.back() : (nm.used ? nm.frames.back() : std::array<double, kPoseParams>{});
    for (long k = (hadFrames ? firstFrame_ : winFirst); k > first0; --k) st.push_front(first);
    while (static_cast<long>(st.size()) < hiNeeded - first0 + 1) st.push_back(last);
    if (!nm.used) continue;  // no notes of this hand in the window: it keeps its frames
    for (long k = std::max(winFirst, newFirst); k <= std::min(winLast, newLast); ++k) {
      const double t = static_cast<double>(k) / fps;
      std::array<double, kPoseParams>& dst = st[static_cast<std::size_t>(k - first0)];
      const std::array<double, kPoseParams>& n = nm.frames[static_cast<std::size_t>(k - newFirst)];
      const bool hadOld = oldUsed && hadFrames && k >= firstFrame_ && k <= oldLast;
      if (!hadOld) {
        dst = n;
        continue;
      }
      // The new plan's weight: it rises over blendSec after the seam, and where earlier frames go
      // on after the window, it falls back to them over blendSec before the window's end.
      double u = t < seamSec ? 0.0 : ease((t - seamSec) / window_.blendSec);
      if (oldLast > winLast) u *= ease((toSec - t) / window_.blendSec);
      if (u >= 1.0) {
        dst = n;
      } else if (u > 0.0) {
        for (int c = 0; c < kPoseParams; ++c) dst[c] = (1.0 - u) * dst[c] + u * n[c];
      }
    }
    // After its plan, where no plan has gone before (the store grown to the window's end with the
    // pose it had then), the hand rests where this plan leaves it; a hand planned for the first
    // time also waits before its plan where the plan finds it.
    const long storeLast = first0 + static_cast<long>(st.size()) - 1;
    const long planEnd = std::min(winLast, newLast);
    if (planEnd >= plannedLast_[h] && planEnd >= first0) {
      const std::array<double, kPoseParams> rest = st[static_cast<std::size_t>(planEnd - first0)];
      for (long k = planEnd + 1; k <= storeLast; ++k) st[static_cast<std::size_t>(k - first0)] = rest;
    }
    plannedLast_[h] = std::max(plannedLast_[h], planEnd);
    if (!oldUsed) {
      for (long k = first0; k < newFirst; ++k) st[static_cast<std::size_t>(k - first0)] = nm.frames.front();
    }
  }
  firstFrame_ = first0;
  rightUsed_ = rightUsed_ || m.right.used;
  leftUsed_ = leftUsed_ || m.left.used;
}

void MotionWindow::forget(double beforeSec) {
  const long k = static_cast<long>(std::floor(beforeSec * config_.fps));
  if (right_.empty() || k <= firstFrame_) return;
  const long drop = std::min(k - firstFrame_, static_cast<long>(right_.size()) - 1);
  right_.erase(right_.begin(), right_.begin() + drop);
  left_.erase(left_.begin(), left_.begin() + drop);
  firstFrame_ += drop;
}

// --- reading frames -------------------------------------------------------------------------------
MotionSnapshot MotionWindow::snapshot(double fromSec, double toSec) const {
  MotionSnapshot s;
  s.fps = config_.fps;
  s.rightUsed = rightUsed_;
  s.leftUsed = leftUsed_;
  if (right_.empty()) return s;
  const long a = std::max(firstFrame_, static_cast<long>(std::ceil(fromSec * config_.fps - 1e-9)));
  const long b = std::min(firstFrame_ + static_cast<long>(right_.size()) - 1,
                          static_cast<long>(std::floor(toSec * config_.fps + 1e-9)));
  for (long k = a; k <= b; ++k) {
    s.frameTimes.push_back(static_cast<double>(k) / config_.fps);
    s.right.push_back(right_[static_cast<std::size_t>(k - firstFrame_)]);
    s.left.push_back(left_[static_cast<std::size_t>(k - firstFrame_)]);
  }
  return s;
}

bool MotionWindow::poseAt(Hand hand, double t, std::array<double, kPoseParams>& out) const {
  const bool used = hand == Hand::Left ? leftUsed_ : rightUsed_;
  if (!used || right_.empty()) return false;
  const long k = std::clamp(std::lround(t * config_.fps), firstFrame_,
                            firstFrame_ + static_cast<long>(right_.size()) - 1);
  out = (hand == Hand::Left ? left_ : right_)[static_cast<std::size_t>(k - firstFrame_)];
  return true;
}

double MotionWindow::plannedFromSec() const {
  return right_.empty() ? 0.0 : static_cast<double>(firstFrame_) / config_.fps;
}

double MotionWindow::plannedToSec() const {
  return right_.empty() ? 0.0
                        : static_cast<double>(firstFrame_ + static_cast<long>(right_.size()) - 1) / config_.fps;
}

}  // namespace kenban
