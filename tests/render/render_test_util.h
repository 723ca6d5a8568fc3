// Shared by the render tests: scenes built in code from a real motion plan, the offscreen
// renderer (or a skip), and pixel classes.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "hand/kinematics.h"
#include "keyboard/keyboard.h"
#include "motion/motion.h"
#include "render/gl/offscreen.h"
#include "render/model/scene.h"

namespace kenban::render::test {

// A line of notes in one hand, each played by the given finger, and its planned motion.
struct PlayedLine {
  Piece piece;
  std::vector<int> fingers;
  Motion motion;
};

inline PlayedLine playLine(const Keyboard& kb, const std::vector<int>& pitches, const std::vector<int>& fingers,
                           Hand hand, double dt = 0.5, double t0 = 0.5) {
  PlayedLine l;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    Note n;
    n.onsetSec = t0 + static_cast<double>(i) * dt;
    n.offsetSec = n.onsetSec + dt * 0.9;
    n.pitch = pitches[i];
    n.hand = hand;
    n.finger = fingers[i];
    l.piece.notes.push_back(n);
  }
  l.fingers = fingers;
  l.motion = planMotion(l.piece, l.fingers, kb, defaultHandModel());
  return l;
}

// The pose of a hand at time t (the nearest frame).
inline HandPose poseAt(const Motion& m, Hand hand, double tSec) {
  const HandMotion& hm = hand == Hand::Left ? m.left : m.right;
  std::size_t i = 0;
  while (i + 1 < m.frameTimes.size() && std::abs(m.frameTimes[i + 1] - tSec) <= std::abs(m.frameTimes[i] - tSec)) ++i;
  return HandPose::fromParams(hm.frames[std::min(i, hm.frames.size() - 1)]);
}

inline HandDraw handAt(const Motion& m, Hand hand, double tSec, float alpha = 1.0f) {
  HandDraw d;
  d.visible = true;
  d.side = hand;
  d.alpha = alpha;
  d.geometry = forwardKinematics(defaultHandModel(), hand, poseAt(m, hand, tSec));
  return d;
}

// A scene with every key up and unlit, no bars, no hands.
inline Scene emptyScene(const Keyboard& kb) {
  Scene s;
  s.lowestPitch = kb.lowest();
  s.highestPitch = kb.highest();
  for (int p = kb.lowest(); p <= kb.highest(); ++p) {
    KeyState k;
    k.pitch = p;
    s.keys.push_back(k);
  }
  return s;
}

inline KeyState& keyOf(Scene& s, int pitch) { return s.keys[static_cast<std::size_t>(pitch - s.lowestPitch)]; }

// The renderer, or null with the reason (the test then skips).
inline std::unique_ptr<OffscreenRenderer> makeRenderer(const Keyboard& kb, int w, int h, std::string& why) {
  return OffscreenRenderer::create(kb, defaultHandModel(), w, h, why);
}

#define KENBAN_REQUIRE_RENDERER(var, kb, w, h)                                          \
  std::string var##_why;                                                                \
  auto var = ::kenban::render::test::makeRenderer(kb, w, h, var##_why);                 \
  if (!var) GTEST_SKIP() << "no offscreen OpenGL 3.3 context: " << var##_why

// --- pixel classes --------------------------------------------------------------------------

struct Rgb {
  int r, g, b;
};
inline Rgb pixel(const Image& img, float x, float y) {
  const int xi = std::clamp(static_cast<int>(std::floor(x)), 0, img.width - 1);
  const int yi = std::clamp(static_cast<int>(std::floor(y)), 0, img.height - 1);
  const std::uint8_t* p = img.at(xi, yi);
  return {p[0], p[1], p[2]};
}
inline int luma(Rgb c) { return (c.r * 3 + c.g * 6 + c.b) / 10; }
inline bool isLight(Rgb c) { return luma(c) > 150 && std::abs(c.r - c.b) < 40; }
inline bool isDark(Rgb c) { return luma(c) < 70; }
inline bool isGreen(Rgb c) { return c.g > c.r + 50 && c.g > c.b + 50; }
inline bool isRed(Rgb c) { return c.r > c.g + 80 && c.r > c.b + 80; }
inline bool isSkin(Rgb c) {
  if (c.r < 90) return false;
  const double g = static_cast<double>(c.g) / c.r, b = static_cast<double>(c.b) / c.r;
  return g > 0.66 && g < 0.9 && b > 0.5 && b < 0.8;
}
inline bool isRightBar(Rgb c) { return c.b > c.r + 60 && c.b > c.g + 25; }
inline std::string str(Rgb c) {
  return "(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

}  // namespace kenban::render::test
