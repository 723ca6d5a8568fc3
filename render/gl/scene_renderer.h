// SceneRenderer: draws a render::Scene (keys, note bars, hands) with OpenGL 3.3 core, in at most
// six draw calls whatever the scene holds: the keys, the bars and each pass of the hands are one
// instanced draw each. It also projects the scene's labels to pixels for the caller to draw.
#pragma once

#include <glm/vec3.hpp>
#include <memory>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "render/gl/camera.h"
#include "render/gl/labels.h"
#include "render/model/scene.h"

namespace kenban::render {

// The colours the scene is drawn in (linear 0..1 RGB), for the picture and for the tests.
namespace colours {
inline constexpr glm::vec3 kBackground{0.115f, 0.125f, 0.145f};
inline constexpr glm::vec3 kWhiteKey{0.93f, 0.92f, 0.88f};
inline constexpr glm::vec3 kBlackKey{0.075f, 0.075f, 0.085f};
inline constexpr glm::vec3 kPlanTint{0.60f, 0.70f, 0.86f};   // a key the planned hand presses
inline constexpr glm::vec3 kCorrect{0.18f, 0.80f, 0.30f};
inline constexpr glm::vec3 kWrong{0.92f, 0.14f, 0.14f};
inline constexpr glm::vec3 kTiming{1.00f, 0.72f, 0.08f};
inline constexpr glm::vec3 kMissed{1.00f, 0.38f, 0.10f};
inline constexpr glm::vec3 kRightBar{0.25f, 0.52f, 0.97f};
inline constexpr glm::vec3 kLeftBar{0.95f, 0.50f, 0.30f};
inline constexpr glm::vec3 kSkin{0.91f, 0.71f, 0.59f};
glm::vec3 light(KeyLight l);  // the key colour of a light (kWhiteKey for None)
}  // namespace colours

class SceneRenderer {
 public:
  // Needs a current GL 3.3 context. Null plus `error` (naming the shader that failed to compile
  // or link, with the driver's log) on failure.
  static std::unique_ptr<SceneRenderer> create(const Keyboard& keyboard, const HandModel& hand, std::string& error);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Clears the bound framebuffer's fbWidthPx x fbHeightPx viewport (its lower left corner at
  // xPx, yPx, as glViewport takes it) and draws the scene in it.
  void draw(const Scene& scene, const Camera& camera, int fbWidthPx, int fbHeightPx, int xPx = 0, int yPx = 0);
  int lastDrawCalls() const { return drawCalls_; }
  // Late latching: over the frame drawn from `drawn` (same camera and viewport, its depth buffer
  // still there), repaints the keys whose colour differs in `now`, each where it was drawn, in its
  // new colour; the hands drawn in front stay in front. One draw call; returns the keys repainted.
  // A note that came in after the frame was drawn is then lit in it, a moment before the swap.
  // Nothing is repainted below clipBottomPx (framebuffer rows from the bottom), where the caller
  // has drawn something over the scene.
  int drawKeyColours(const Scene& drawn, const Scene& now, const Camera& camera, int fbWidthPx, int fbHeightPx,
                     int xPx = 0, int yPx = 0, int clipBottomPx = 0);

  // The text to draw over the frame, in pixels: fingertip numbers on each visible hand and each
  // bar's finger at its near end (when scene.fingerNumbers), then scene.labels. Points behind the
  // camera or off the image are left out.
  std::vector<ScreenLabel> labels(const Scene& scene, const Camera& camera, int widthPx, int heightPx) const;

  // Where a bar is drawn (keyboard frame, mm); false when it is not drawn (past the horizon, or
  // a pitch off the keyboard).
  bool barBox(const Scene& scene, const NoteBar& bar, glm::vec3& loMm, glm::vec3& hiMm) const;

  const Keyboard& keyboard() const { return keyboard_; }

 private:
  struct Gpu;
  SceneRenderer(const Keyboard& keyboard, const HandModel& hand);

  Keyboard keyboard_;
  HandModel hand_;
  std::unique_ptr<Gpu> gpu_;
  int drawCalls_ = 0;
};

}  // namespace kenban::render
