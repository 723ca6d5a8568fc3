// GlContext: EGL (surfaceless, device) and GLFW contexts, each checked for OpenGL 3.3 core.
// Sections: version check, EGL, GLFW, GlContext.
#include "render/gl/gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "render/gl/gl.h"

namespace kenban::render {
namespace {

// --- version check ------------------------------------------------------------------------

// Empty when the current context is at least 3.3, else the reason.
std::string checkVersion() {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor >= 33) return {};
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return "OpenGL 3.3 is not available: the context reports " + std::string(v ? v : "no version") +
         " (" + std::to_string(major) + "." + std::to_string(minor) + ")";
}

// --- EGL ------------------------------------------------------------------------------------

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

std::string eglErrorText(const char* what) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " failed (EGL error 0x%04x)", static_cast<unsigned>(eglGetError()));
  return std::string(what) + buf;
}

struct EglResult {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface surface = EGL_NO_SURFACE;
};

// Makes a 3.3 core context on an initialised display: without a config and surface where the
// display allows it, else on a small pbuffer.
std::string makeEglContext(EGLDisplay d, EglResult& out) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor)) return eglErrorText("eglInitialize");
  if (!eglBindAPI(EGL_OPENGL_API)) return eglErrorText("eglBindAPI(EGL_OPENGL_API)");
  const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  const char* ext = eglQueryString(d, EGL_EXTENSIONS);
  out.display = d;
  if (hasExtension(ext, "EGL_KHR_no_config_context") && hasExtension(ext, "EGL_KHR_surfaceless_context")) {
    EGLContext c = eglCreateContext(d, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, ctxAttribs);
    if (c != EGL_NO_CONTEXT) {
      if (eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
        out.context = c;
        return {};
      }
      eglDestroyContext(d, c);
    }
  }
  const EGLint cfgAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                               EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig cfg = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(d, cfgAttribs, &cfg, 1, &n) || n < 1) return eglErrorText("eglChooseConfig (pbuffer, OpenGL)");
  const EGLint pbAttribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
  EGLSurface s = eglCreatePbufferSurface(d, cfg, pbAttribs);
  if (s == EGL_NO_SURFACE) return eglErrorText("eglCreatePbufferSurface");
  EGLContext c = eglCreateContext(d, cfg, EGL_NO_CONTEXT, ctxAttribs);
  if (c == EGL_NO_CONTEXT) {
    eglDestroySurface(d, s);
    return eglErrorText("eglCreateContext (3.3 core)");
  }
  if (!eglMakeCurrent(d, s, s, c)) {
    eglDestroyContext(d, c);
    eglDestroySurface(d, s);
    return eglErrorText("eglMakeCurrent");
  }
  out.context = c;
  out.surface = s;
  return {};
}

void releaseEgl(EglResult& r) {
  if (r.display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (r.context != EGL_NO_CONTEXT) eglDestroyContext(r.display, r.context);
  if (r.surface != EGL_NO_SURFACE) eglDestroySurface(r.display, r.surface);
  r = {};
}

std::string eglSurfaceless(EglResult& out) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_MESA_platform_surfaceless")) return "EGL has no surfaceless platform";
  auto getDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getDisplay) return "eglGetPlatformDisplayEXT is missing";
  EGLDisplay d = getDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) return eglErrorText("eglGetPlatformDisplayEXT(surfaceless)");
  return makeEglContext(d, out);
}

std::string eglDevice(EglResult& out) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_EXT_platform_device") ||
      !(hasExtension(client, "EGL_EXT_device_enumeration") || hasExtension(client, "EGL_EXT_device_base")))
    return "EGL has no device platform";
  auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto getDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!queryDevices || !getDisplay) return "eglQueryDevicesEXT or eglGetPlatformDisplayEXT is missing";
  EGLint count = 0;
  if (!queryDevices(0, nullptr, &count) || count < 1) return "EGL lists no devices";
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  queryDevices(count, devices.data(), &count);
  std::string why;
  for (EGLint i = 0; i < count; ++i) {
    EGLDisplay d = getDisplay(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(i)], nullptr);
    if (d == EGL_NO_DISPLAY) continue;
    why = makeEglContext(d, out);
    if (why.empty()) return {};
    releaseEgl(out);
  }
  return why.empty() ? "no EGL device gave a display" : why;
}

// --- GLFW -----------------------------------------------------------------------------------

std::string glfwLastError(const char* what) {
  const char* desc = nullptr;
  glfwGetError(&desc);
  return std::string(what) + " failed" + (desc ? std::string(": ") + desc : std::string());
}

// Initialises GLFW quietly: no error callback, so a missing display is an error value (read with
// glfwGetError), never output or a crash.
bool initGlfw(std::string& error) {
  glfwSetErrorCallback(nullptr);
  if (glfwInit() == GLFW_TRUE) return true;
  error = glfwLastError("glfwInit");
  return false;
}

GLFWwindow* makeGlfwWindow(int w, int h, const char* title, bool visible, std::string& error) {
  if (!initGlfw(error)) return nullptr;
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  GLFWwindow* win = glfwCreateWindow(w, h, title, nullptr, nullptr);
  if (!win) {
    error = "OpenGL 3.3 is not available: " + glfwLastError("glfwCreateWindow (3.3 core)");
    return nullptr;
  }
  glfwMakeContextCurrent(win);
  return win;
}

}  // namespace

// --- GlContext ------------------------------------------------------------------------------

std::unique_ptr<GlContext> GlContext::createOffscreen(std::string& error) {
  std::string why;
  for (int attempt = 0; attempt < 2; ++attempt) {
    EglResult r;
    const std::string e = attempt == 0 ? eglSurfaceless(r) : eglDevice(r);
    if (e.empty()) {
      if (std::string v = checkVersion(); !v.empty()) {
        why += (attempt == 0 ? "surfaceless: " : "device: ") + v + "; ";
        releaseEgl(r);
        continue;
      }
      std::unique_ptr<GlContext> c(new GlContext());
      c->eglDisplay_ = r.display;
      c->eglContext_ = r.context;
      c->eglSurface_ = r.surface;
      c->kind_ = attempt == 0 ? "egl-surfaceless" : "egl-device";
      return c;
    }
    releaseEgl(r);
    why += (attempt == 0 ? "EGL surfaceless: " : "EGL device: ") + e + "; ";
  }
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display && *display) || (wayland && *wayland)) {
    std::string e;
    if (GLFWwindow* w = makeGlfwWindow(64, 64, "kenban offscreen", false, e)) {
      if (std::string v = checkVersion(); !v.empty()) {
        glfwDestroyWindow(w);
        error = why + "hidden window: " + v;
        return nullptr;
      }
      std::unique_ptr<GlContext> c(new GlContext());
      c->window_ = w;
      c->hiddenOffscreen_ = true;
      c->kind_ = "glfw-hidden";
      return c;
    }
    why += "hidden window: " + e;
  } else {
    why += "no $DISPLAY for a hidden window";
  }
  error = "no offscreen OpenGL context: " + why;
  return nullptr;
}

std::unique_ptr<GlContext> GlContext::createWindow(int widthPx, int heightPx, const char* title, bool visible,
                                                   std::string& error) {
  GLFWwindow* w = makeGlfwWindow(widthPx, heightPx, title, visible, error);
  if (!w) return nullptr;
  if (std::string v = checkVersion(); !v.empty()) {
    glfwDestroyWindow(w);
    error = v;
    return nullptr;
  }
  glfwSwapInterval(1);
  std::unique_ptr<GlContext> c(new GlContext());
  c->window_ = w;
  c->kind_ = "glfw";
  return c;
}

// The EGL display is not terminated: it is one per process, shared by every context made on it,
// and terminating it would break the others; the driver releases it at exit. GLFW likewise stays
// initialised for other windows (the application may call glfwTerminate at exit).
GlContext::~GlContext() {
  if (window_) {
    glfwDestroyWindow(window_);
    return;
  }
  EglResult r{eglDisplay_, eglContext_, eglSurface_};
  releaseEgl(r);
}

void GlContext::makeCurrent() {
  if (window_) {
    glfwMakeContextCurrent(window_);
  } else if (eglDisplay_) {
    eglBindAPI(EGL_OPENGL_API);
    eglMakeCurrent(eglDisplay_, eglSurface_, eglSurface_, eglContext_);
  }
}

std::string GlContext::renderer() const {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "unknown renderer") + " (OpenGL " + (v ? v : "?") + ", " + kind_ + ")";
}

void GlContext::framebufferSize(int& widthPx, int& heightPx) const {
  widthPx = heightPx = 0;
  if (window_) glfwGetFramebufferSize(window_, &widthPx, &heightPx);
}

float GlContext::contentScale() const {
  float sx = 1.0f, sy = 1.0f;
  if (window_) glfwGetWindowContentScale(window_, &sx, &sy);
  return sx > sy ? sx : sy;
}

void GlContext::swapBuffers() {
  if (window_ && !hiddenOffscreen_) glfwSwapBuffers(window_);
}

}  // namespace kenban::render
