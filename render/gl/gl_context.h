// GlContext: an OpenGL 3.3 core context, either offscreen (EGL surfaceless, the EGL device
// platform, or a hidden GLFW window) or a GLFW window on screen. The window system stays behind
// this class.
#pragma once

#include <memory>
#include <string>

struct GLFWwindow;

namespace kenban::render {

class GlContext {
 public:
  // An offscreen context: EGL surfaceless (Mesa), else the EGL device platform (headless GPUs),
  // else a hidden GLFW window when $DISPLAY or $WAYLAND_DISPLAY is set. Null plus `error` (every
  // attempt's reason) when none works. The context is current on return.
  static std::unique_ptr<GlContext> createOffscreen(std::string& error);
  // A GLFW window (OpenGL 3.3 core, forward-compatible, vsync on, scaled to the monitor's content
  // scale). Null plus `error` when it cannot be made. The context is current on return.
  static std::unique_ptr<GlContext> createWindow(int widthPx, int heightPx, const char* title,
                                                 bool visible, std::string& error);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void makeCurrent();
  bool isWindow() const { return window_ != nullptr && !hiddenOffscreen_; }
  GLFWwindow* window() const { return isWindow() ? window_ : nullptr; }
  std::string renderer() const;  // GL_RENDERER (with GL_VERSION), for logs and skip messages
  const std::string& kind() const { return kind_; }  // "egl-surfaceless", "egl-device", "glfw"

  // Window only (offscreen: 0 / 1 / no-op).
  void framebufferSize(int& widthPx, int& heightPx) const;
  float contentScale() const;
  void swapBuffers();

 private:
  GlContext() = default;

  void* eglDisplay_ = nullptr;  // EGLDisplay
  void* eglContext_ = nullptr;  // EGLContext
  void* eglSurface_ = nullptr;  // EGLSurface (a 16x16 pbuffer where no-surface contexts are not supported)
  GLFWwindow* window_ = nullptr;
  bool hiddenOffscreen_ = false;  // a hidden GLFW window used as an offscreen context
  std::string kind_;
};

}  // namespace kenban::render
