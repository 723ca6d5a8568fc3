// OffscreenRenderer: the context, framebuffer and ImGui context it owns, and one frame.
#include "render/gl/offscreen.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include "render/gl/gl.h"
#include "render/gl/labels.h"

namespace kenban::render {
namespace {

// Makes `ctx` ImGui's current context for the scope and puts the caller's back after, so that
// this renderer can live beside the application's own ImGui context.
class ImGuiScope {
 public:
  explicit ImGuiScope(ImGuiContext* ctx) : previous_(ImGui::GetCurrentContext()) { ImGui::SetCurrentContext(ctx); }
  ~ImGuiScope() { ImGui::SetCurrentContext(previous_); }
  ImGuiScope(const ImGuiScope&) = delete;
  ImGuiScope& operator=(const ImGuiScope&) = delete;

 private:
  ImGuiContext* previous_;
};

}  // namespace

std::unique_ptr<OffscreenRenderer> OffscreenRenderer::create(const Keyboard& keyboard, const HandModel& hand,
                                                             int widthPx, int heightPx, std::string& error) {
  std::unique_ptr<OffscreenRenderer> r(new OffscreenRenderer());
  r->context_ = GlContext::createOffscreen(error);
  if (!r->context_) return nullptr;
  r->framebuffer_ = std::make_unique<Framebuffer>(widthPx, heightPx, error);
  if (!r->framebuffer_->valid()) {
    error = "offscreen framebuffer: " + error;
    return nullptr;
  }
  error.clear();
  r->scene_ = SceneRenderer::create(keyboard, hand, error);
  if (!r->scene_) return nullptr;

  ImGuiContext* previous = ImGui::GetCurrentContext();
  r->imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(previous);
  ImGuiScope scope(r->imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  // The backend's own loader finds the GL functions through libGL.so.1's glXGetProcAddress;
  // under GLVND those are the dispatch stubs shared with libEGL, so they reach an EGL context too.
  if (!ImGui_ImplOpenGL3_Init("#version 330")) {
    error = "Dear ImGui's OpenGL3 backend does not start on this context (" + r->context_->renderer() + ")";
    return nullptr;
  }
  r->imguiBackend_ = true;
  return r;
}

OffscreenRenderer::~OffscreenRenderer() {
  if (context_) context_->makeCurrent();
  if (imgui_) {
    ImGuiContext* previous = ImGui::GetCurrentContext();
    ImGui::SetCurrentContext(imgui_);
    if (imguiBackend_) ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(imgui_);
    ImGui::SetCurrentContext(previous == imgui_ ? nullptr : previous);
  }
  scene_.reset();
  framebuffer_.reset();
}

std::string OffscreenRenderer::resize(int widthPx, int heightPx) {
  context_->makeCurrent();
  return framebuffer_->resize(widthPx, heightPx);
}

Image OffscreenRenderer::render(const Scene& scene, const Camera& camera, const Scene* lateKeys) {
  context_->makeCurrent();
  const int w = framebuffer_->width(), h = framebuffer_->height();
  framebuffer_->bind();
  scene_->draw(scene, camera, w, h);
  drawCalls_ = scene_->lastDrawCalls();

  ImGuiScope scope(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = 1.0f / 60.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  const std::vector<ScreenLabel> labels = scene_->labels(scene, camera, w, h);
  drawLabels(ImGui::GetForegroundDrawList(), labels);
  ImGui::Render();
  ImDrawData* data = ImGui::GetDrawData();
  ImGui_ImplOpenGL3_RenderDrawData(data);
  for (int i = 0; data && i < data->CmdListsCount; ++i) drawCalls_ += data->CmdLists[i]->CmdBuffer.Size;
  if (lateKeys) {
    framebuffer_->bind();
    if (scene_->drawKeyColours(scene, *lateKeys, camera, w, h) > 0) ++drawCalls_;
  }
  return framebuffer_->read();
}

}  // namespace kenban::render
