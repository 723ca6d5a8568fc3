// SceneModel: keys (held, pressed by the plan, lit), hands (now and guide), bars, labels.
// Sections: helpers, input, keys, hands, bars, build.
#include "render/model/scene_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "hand/kinematics.h"
#include "motion/check.h"

namespace kenban::render {

// --- helpers -------------------------------------------------------------------------------------
namespace {

constexpr double kPi = 3.14159265358979323846;

// A held note (free play) has no end yet: offsetSec < 0.
double noteEnd(const Note& n, double positionSec) {
  return n.offsetSec < 0.0 ? std::max(positionSec, n.onsetSec) + 1e-3 : n.offsetSec;
}

HandPose poseOfFrame(const MotionSnapshot& m, Hand side, int frame) {
  const auto& frames = side == Hand::Right ? m.right : m.left;
  return HandPose::fromParams(frames[static_cast<std::size_t>(frame)]);
}

std::uint32_t rgba(int r, int g, int b, int a = 255) {
  return static_cast<std::uint32_t>(r) | static_cast<std::uint32_t>(g) << 8 |
         static_cast<std::uint32_t>(b) << 16 | static_cast<std::uint32_t>(a) << 24;
}

}  // namespace

int nearestFrame(const MotionSnapshot& motion, double t) {
  const auto& times = motion.frameTimes;
  if (times.empty()) return -1;
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return static_cast<int>(times.size()) - 1;
  const auto before = it - 1;
  return static_cast<int>((t - *before <= *it - t ? before : it) - times.begin());
}

// --- input ---------------------------------------------------------------------------------------
SceneModel::SceneModel(const Keyboard& keyboard, const HandModel& hand)
    : keyboard_(keyboard), hand_(hand) {
  clear();
}

void SceneModel::clear() {
  const auto n = static_cast<std::size_t>(keyboard_.highest() - keyboard_.lowest() + 1);
  down_.assign(n, false);
  lights_.assign(n, Light{});
}

void SceneModel::playerKey(int pitch, bool down, double /*nowSec*/) {
  if (!keyboard_.contains(pitch)) return;
  down_[static_cast<std::size_t>(pitch - keyboard_.lowest())] = down;
}

void SceneModel::report(const session::NoteReport& r) {
  if (!keyboard_.contains(r.pitch)) return;
  KeyLight light = KeyLight::None;
  switch (r.verdict) {
    case session::Verdict::Correct: light = KeyLight::Correct; break;
    case session::Verdict::Early:
    case session::Verdict::Late: light = KeyLight::Timing; break;
    case session::Verdict::Wrong:
    case session::Verdict::Extra: light = KeyLight::Wrong; break;
    case session::Verdict::Missed: light = KeyLight::Missed; break;
    case session::Verdict::Played: return;  // free play judges nothing
  }
  lights_[static_cast<std::size_t>(r.pitch - keyboard_.lowest())] = {
      light, r.timeSec, static_cast<float>(r.errorMs)};
}

// --- keys ----------------------------------------------------------------------------------------
void SceneModel::fillKeys(Scene& scene, const session::SessionSnapshot& snap, double pos,
                          const SceneOptions& o) const {
  const int lo = keyboard_.lowest();
  scene.keys.resize(down_.size());
  for (std::size_t i = 0; i < down_.size(); ++i) {
    KeyState& k = scene.keys[i];
    k.pitch = lo + static_cast<int>(i);
    k.playerDown = down_[i];
    const Light& l = lights_[i];
    if (l.light == KeyLight::None) continue;
    const double age = snap.nowSec - l.timeSec;
    if (age < 0.0) {  // reported ahead of the snapshot's clock: shown full
      k.light = l.light;
      k.lightAlpha = 1.0f;
    } else if (l.light == KeyLight::Missed) {
      if (age < o.missedFlashSec) {
        k.light = KeyLight::Missed;
        k.lightAlpha = static_cast<float>(0.55 + 0.45 * std::cos(2.0 * kPi * o.missedFlashHz * age));
      }
    } else if (age < o.lightHoldSec + o.lightFadeSec) {
      k.light = l.light;
      k.lightAlpha = age < o.lightHoldSec || o.lightFadeSec <= 0.0
                         ? 1.0f
                         : static_cast<float>(1.0 - (age - o.lightHoldSec) / o.lightFadeSec);
    }
    if (l.light == KeyLight::Timing && age < o.errorShowSec) {
      k.errorMs = l.errorMs;
      k.showError = true;
      // The ms floats above the key, at its front, so the hand over the key does not hide it.
      const KeyGeometry& g = keyboard_.key(k.pitch);
      Label3d label;
      label.xMm = static_cast<float>(g.lateralMm);
      label.yMm = static_cast<float>(g.depthFrontMm);
      label.zMm = static_cast<float>(g.topZMm + 25.0);
      char text[32];
      std::snprintf(text, sizeof text, "%+.0f ms", static_cast<double>(l.errorMs));
      label.text = text;
      label.rgba = rgba(255, 191, 0);
      scene.labels.push_back(std::move(label));
    }
  }
  // The planned hand's presses, from the motion at the position: each pad against the key under it.
  const int f = nearestFrame(snap.motion, pos);
  if (f < 0) return;
  for (const Hand side : {Hand::Right, Hand::Left}) {
    const bool used = side == Hand::Right ? snap.motion.rightUsed : snap.motion.leftUsed;
    const auto& frames = side == Hand::Right ? snap.motion.right : snap.motion.left;
    if (!used || static_cast<std::size_t>(f) >= frames.size()) continue;
    const HandGeometry g = forwardKinematics(hand_, side, poseOfFrame(snap.motion, side, f));
    for (const FingerGeometry& finger : g.fingers) {
      const int pitch = keyUnder(keyboard_, finger.padMm.x, finger.padMm.y);
      if (pitch < 0 || !keyboard_.contains(pitch)) continue;
      const KeyGeometry& key = keyboard_.key(pitch);
      const double depth = std::clamp(key.topZMm - finger.padMm.z, 0.0, key.travelMm);
      KeyState& k = scene.keys[static_cast<std::size_t>(pitch - lo)];
      k.planDownMm = std::max(k.planDownMm, static_cast<float>(depth));
    }
  }
}

// --- hands ---------------------------------------------------------------------------------------
void SceneModel::fillHands(Scene& scene, const session::SessionSnapshot& snap, double pos,
                           const SceneOptions& o, bool freePlay) const {
  const MotionSnapshot& m = snap.motion;
  // [0] the guide (ahead; past the last frame, the last frame), [1] now. Free play plans nothing
  // ahead, so it has no guide.
  const std::array<double, 2> at = {pos + o.guideLeadSec, pos};
  const std::array<bool, 2> show = {o.showGuide && !freePlay, o.showNowHand};
  const std::array<float, 2> alpha = {o.guideAlpha, 1.0f};
  for (std::size_t kind = 0; kind < 2; ++kind) {
    if (!show[kind]) continue;
    const int f = nearestFrame(m, at[kind]);
    if (f < 0) continue;
    for (const Hand side : {Hand::Right, Hand::Left}) {
      const bool used = side == Hand::Right ? m.rightUsed : m.leftUsed;
      const auto& frames = side == Hand::Right ? m.right : m.left;
      if (!used || static_cast<std::size_t>(f) >= frames.size()) continue;
      HandDraw& d = scene.hands[kind][side == Hand::Right ? 0 : 1];
      d.visible = true;
      d.side = side;
      d.alpha = alpha[kind];
      d.geometry = forwardKinematics(hand_, side, poseOfFrame(m, side, f));
    }
  }
}

// --- bars ----------------------------------------------------------------------------------------
void SceneModel::indexPiece(const Piece& piece) {
  const auto sameAsIndexed = [&] {
    if (indexed_ != &piece || indexedCount_ != piece.notes.size()) return false;
    if (byOnset_.empty()) return true;
    // A different piece at the same address with as many notes is caught by its ends.
    const Note& first = piece.notes[static_cast<std::size_t>(byOnset_.front())];
    const Note& last = piece.notes[static_cast<std::size_t>(byOnset_.back())];
    return first.onsetSec == onsets_.front() && last.onsetSec == onsets_.back();
  };
  // Free play: a held note's end changes without the count changing; recompute what depends on it.
  if (sameAsIndexed()) {
    if (anyHeld_) {
      anyHeld_ = false;
      longestSec_ = 0.0;
      for (const Note& n : piece.notes) {
        if (n.offsetSec < 0.0) anyHeld_ = true;
        else longestSec_ = std::max(longestSec_, n.offsetSec - n.onsetSec);
      }
    }
    return;
  }
  indexed_ = &piece;
  indexedCount_ = piece.notes.size();
  byOnset_.resize(piece.notes.size());
  std::iota(byOnset_.begin(), byOnset_.end(), 0);
  std::stable_sort(byOnset_.begin(), byOnset_.end(), [&](int a, int b) {
    return piece.notes[static_cast<std::size_t>(a)].onsetSec <
           piece.notes[static_cast<std::size_t>(b)].onsetSec;
  });
  onsets_.resize(byOnset_.size());
  longestSec_ = 0.0;
  anyHeld_ = false;
  for (std::size_t i = 0; i < byOnset_.size(); ++i) {
    const Note& n = piece.notes[static_cast<std::size_t>(byOnset_[i])];
    onsets_[i] = n.onsetSec;
    if (n.offsetSec < 0.0) anyHeld_ = true;
    else longestSec_ = std::max(longestSec_, n.offsetSec - n.onsetSec);
  }
}

void SceneModel::fillBars(Scene& scene, double pos, const Piece& piece,
                          std::span<const int> fingers, const SceneOptions& o,
                          follow::HandsToPlay practised, bool freePlay) const {
  // Free play: the piece is what was played, so nothing lies ahead; only what sounds is shown.
  const double until = freePlay ? pos : pos + static_cast<double>(o.barHorizonSec);
  // Notes that may still sound began at most the longest note's length ago (held ones: any time).
  const double from = anyHeld_ ? -1e300 : pos - longestSec_ - 1e-9;
  auto it = std::lower_bound(onsets_.begin(), onsets_.end(), from);
  const auto end = freePlay ? std::upper_bound(onsets_.begin(), onsets_.end(), until)
                            : std::lower_bound(onsets_.begin(), onsets_.end(), until);
  for (; it != end; ++it) {
    const int index = byOnset_[static_cast<std::size_t>(it - onsets_.begin())];
    const Note& n = piece.notes[static_cast<std::size_t>(index)];
    const double stop = noteEnd(n, pos);
    if (stop <= pos) continue;
    NoteBar bar;
    bar.pitch = n.pitch;
    bar.onsetInSec = static_cast<float>(n.onsetSec - pos);
    bar.durationSec = static_cast<float>(stop - n.onsetSec);
    bar.hand = n.hand;
    bar.note = index;
    bar.finger = static_cast<std::size_t>(index) < fingers.size()
                     ? fingers[static_cast<std::size_t>(index)]
                     : 0;
    bar.expected = practised == follow::HandsToPlay::Both || n.hand == Hand::Unknown ||
                   (practised == follow::HandsToPlay::Right) == (n.hand == Hand::Right);
    scene.bars.push_back(bar);
  }
}

// --- build ---------------------------------------------------------------------------------------
Scene SceneModel::build(const session::SessionSnapshot& snapshot, const Piece& piece,
                        std::span<const int> fingers, const SceneOptions& options,
                        follow::HandsToPlay practised, bool freePlay) {
  Scene scene;
  // Free play's piece and motion are in performance seconds (the session's snapshot says so in
  // positionSec too; nowSec is the same there).
  const double pos = freePlay ? snapshot.nowSec : snapshot.positionSec;
  scene.positionSec = pos;
  scene.lowestPitch = keyboard_.lowest();
  scene.highestPitch = keyboard_.highest();
  scene.barMmPerSec = options.barMmPerSec;
  scene.barHorizonSec = options.barHorizonSec;
  scene.fingerNumbers = options.fingerNumbers;
  fillKeys(scene, snapshot, pos, options);
  fillHands(scene, snapshot, pos, options, freePlay);
  indexPiece(piece);
  fillBars(scene, pos, piece, fingers, options, practised, freePlay);
  return scene;
}

Scene SceneModel::build(const session::SessionSnapshot& snapshot, const session::Session& session,
                        const SceneOptions& options) {
  return build(snapshot, session.piece(), session.fingers(), options,
               session.settings().follow.hands, session.freePlay());
}

}  // namespace kenban::render
