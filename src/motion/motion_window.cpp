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

// Frames kept behind the window's start (the renderer may still draw the hand "now").
constexpr double kKeepBehindSec = 1.0;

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
  // Keep what lies behind the window (up to kKeepBehindSec) and what lies ahead of it.
  const long keepFrom = std::max(firstFrame_, static_cast<long>(std::floor((fromSec - kKeepBehindSec) * fps)));
  const long oldLast = firstFrame_ + static_cast<long>(right_.size()) - 1;
  const bool hadFrames = !right_.empty();
  if (!hadFrames && m.frameTimes.empty()) return;  // nothing planned yet, nothing to rest on
  const long outFirst = hadFrames ? std::min(keepFrom, winFirst) : winFirst;
  const long outLast = hadFrames ? std::max({oldLast, newLast, winLast}) : std::max(newLast, winLast);
  std::vector<std::array<double, kPoseParams>> outR(outLast - outFirst + 1), outL(outLast - outFirst + 1);
  auto oldAt = [&](const std::vector<std::array<double, kPoseParams>>& v, long k) -> const std::array<double, kPoseParams>* {
    if (!hadFrames || k < firstFrame_ || k > oldLast) return nullptr;
    return &v[static_cast<std::size_t>(k - firstFrame_)];
  };
  for (int h = 0; h < 2; ++h) {
    const std::vector<std::array<double, kPoseParams>>& old = h == 0 ? right_ : left_;
    const HandMotion& nm = h == 0 ? m.right : m.left;
    const bool oldUsed = h == 0 ? rightUsed_ : leftUsed_;
    std::vector<std::array<double, kPoseParams>>& out = h == 0 ? outR : outL;
    for (long k = outFirst; k <= outLast; ++k) {
      const double t = static_cast<double>(k) / fps;
      const auto* o = oldUsed ? oldAt(old, k) : nullptr;
      const bool inNew = k >= newFirst && k <= newLast && nm.used;
      std::array<double, kPoseParams>& dst = out[static_cast<std::size_t>(k - outFirst)];
      if (!inNew) {
        // Outside the new plan, or the hand has no notes in it: the earlier frames stand, and a
        // hand with no notes ahead rests where it last was.
        if (o) {
          dst = *o;
        } else if (oldUsed && hadFrames && k > oldLast) {
          dst = old.back();
        } else if (nm.used && k > newLast) {
          dst = nm.frames.back();
        } else if (nm.used && k < newFirst) {
          dst = nm.frames.front();
        } else {
          dst = {};
        }
        continue;
      }
      const std::array<double, kPoseParams>& n = nm.frames[static_cast<std::size_t>(k - newFirst)];
      if (!o || t >= seamSec + window_.blendSec) {
        dst = n;
      } else if (t < seamSec) {
        dst = *o;
      } else {
        const double u = ease((t - seamSec) / window_.blendSec);
        for (int c = 0; c < kPoseParams; ++c) dst[c] = (1.0 - u) * (*o)[c] + u * n[c];
      }
    }
  }
  right_ = std::move(outR);
  left_ = std::move(outL);
  firstFrame_ = outFirst;
  rightUsed_ = rightUsed_ || m.right.used;
  leftUsed_ = leftUsed_ || m.left.used;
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
