// The camera with no GL: every preset keeps the whole keyboard in view at any aspect ratio;
// orbit, zoom and reset.
#include <gtest/gtest.h>

#include "keyboard/keyboard.h"
#include "render/gl/camera.h"

namespace kenban::render {
namespace {

bool inside(glm::vec3 p, int w, int h) {
  return p.x >= 0 && p.y >= 0 && p.x <= static_cast<float>(w) && p.y <= static_cast<float>(h) && p.z > 0 && p.z < 1;
}

TEST(Camera, EveryPresetFramesTheWholeKeyboardAtAnyAspect) {
  const Keyboard kb;
  const float width = Camera::keyboardWidthMm(kb);
  EXPECT_NEAR(width, 52 * 23.5, 1.0);
  for (CameraPreset p : {CameraPreset::Player, CameraPreset::Top, CameraPreset::Side}) {
    const Camera cam = Camera::forKeyboard(kb, 480.0f, p);
    for (auto [w, h] : {std::pair{1280, 720}, {640, 720}, {400, 800}, {1920, 400}, {300, 1200}, {2400, 300}}) {
      float minX = 1e9f, maxX = -1e9f, minY = 1e9f, maxY = -1e9f;
      for (float x : {0.0f, width})
        for (float y : {0.0f, 150.0f})
          for (float z : {-10.0f, 11.0f}) {
            const glm::vec3 s = cam.project({x, y, z}, w, h);
            EXPECT_TRUE(inside(s, w, h)) << static_cast<int>(p) << " " << w << "x" << h << " corner " << x << "," << y;
            minX = std::min(minX, s.x);
            maxX = std::max(maxX, s.x);
            minY = std::min(minY, s.y);
            maxY = std::max(maxY, s.y);
          }
      // Framed, not lost in the middle: at ordinary shapes the keys span a good part of the width.
      const float aspect = static_cast<float>(w) / static_cast<float>(h);
      if (p != CameraPreset::Side && aspect > 0.5f && aspect < 2.5f) {
        EXPECT_GT(maxX - minX, 0.4f * static_cast<float>(w)) << static_cast<int>(p) << " " << w << "x" << h;
      }
    }
  }
}

TEST(Camera, TopLooksStraightDownAndPlayerFromTheFront) {
  const Camera top(1222.0f, 480.0f, CameraPreset::Top);
  // Straight down: a point and the same point raised project to the same place at the centre.
  const glm::vec3 c(611.0f, 200.0f, 0.0f);
  const glm::vec3 a = top.project(c, 1000, 1000), b = top.project(c + glm::vec3(0, 0, 50), 1000, 1000);
  EXPECT_NEAR(a.x, 500.0f, 1.0f);
  EXPECT_LT(b.z, a.z);  // nearer
  // y away from the player runs up the image; x to the right.
  EXPECT_LT(top.project({611, 300, 0}, 1000, 1000).y, a.y);
  EXPECT_GT(top.project({700, 200, 0}, 1000, 1000).x, a.x);
  const Camera player(1222.0f, 480.0f, CameraPreset::Player);
  const glm::vec3 eye = player.eye(16.0f / 9.0f);
  EXPECT_LT(eye.y, 0.0f);
  EXPECT_GT(eye.z, 200.0f);
  const Camera side(1222.0f, 480.0f, CameraPreset::Side);
  EXPECT_LT(side.eye(16.0f / 9.0f).x, 0.0f);
}

TEST(Camera, OrbitZoomAndReset) {
  Camera cam(1222.0f, 480.0f, CameraPreset::Player);
  const glm::vec3 p(100, 50, 0);
  const glm::vec3 start = cam.project(p, 800, 600);
  cam.orbit(40, 0);
  EXPECT_GT(glm::length(cam.project(p, 800, 600) - start), 5.0f);
  cam.reset();
  EXPECT_LT(glm::length(cam.project(p, 800, 600) - start), 1e-3f);
  // Zooming in moves the point away from the image centre.
  const glm::vec3 centre = cam.project({611, 0, 0}, 800, 600);
  cam.zoom(3);
  EXPECT_GT(std::abs(cam.project(p, 800, 600).x - centre.x), std::abs(start.x - centre.x));
  cam.setPreset(CameraPreset::Top);
  EXPECT_EQ(cam.preset(), CameraPreset::Top);
  cam.orbit(0, -1e6f);  // the elevation stays above the keyboard
  EXPECT_GT(cam.eye(1.5f).z, 0.0f);
}

}  // namespace
}  // namespace kenban::render
