// OffscreenRenderer: frames of a Scene without a window (tests, stills, video): an offscreen
// context, a framebuffer, the scene renderer, and a Dear ImGui context of its own (the OpenGL3
// backend only, no platform backend) for the labels.
#pragma once

#include <memory>
#include <string>

#include "render/gl/camera.h"
#include "render/gl/framebuffer.h"
#include "render/gl/gl_context.h"
#include "render/gl/image.h"
#include "render/gl/scene_renderer.h"

struct ImGuiContext;

namespace kenban::render {

class OffscreenRenderer {
 public:
  // Null plus `error` when no offscreen context, framebuffer, shader or ImGui backend can be made.
  static std::unique_ptr<OffscreenRenderer> create(const Keyboard& keyboard, const HandModel& hand, int widthPx,
                                                   int heightPx, std::string& error);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Draws the scene and its labels and reads the frame back (rows top-down).
  // With `lateKeys`, the keys are then latched late as the window does (SceneRenderer::
  // drawKeyColours): those whose colour differs there are repainted over the frame.
  Image render(const Scene& scene, const Camera& camera, const Scene* lateKeys = nullptr);
  // Empty = resized, else the error.
  std::string resize(int widthPx, int heightPx);
  int width() const { return framebuffer_->width(); }
  int height() const { return framebuffer_->height(); }
  // The last frame's draw calls: the scene's and ImGui's (one per command of its draw lists).
  int lastDrawCalls() const { return drawCalls_; }
  SceneRenderer& scene() { return *scene_; }
  GlContext& context() { return *context_; }

 private:
  OffscreenRenderer() = default;

  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Framebuffer> framebuffer_;
  std::unique_ptr<SceneRenderer> scene_;
  ImGuiContext* imgui_ = nullptr;
  bool imguiBackend_ = false;
  int drawCalls_ = 0;
};

}  // namespace kenban::render
