// The window (see window_cmd.h). Sections: arguments, the UI's model, carrying out the UI's
// actions, the loop.
//
// Frame pacing: with a display that paces the swap (vsync), the swap waits; where it returns at
// once (Xvfb, some drivers), the loop sleeps to the frame interval itself, before it drains the
// input, so that a note waits as little as possible between its arrival and the frame showing it.
// Screenshots run on a stepped clock (1/60 s a frame), so that the frame at --at is the same on
// any machine.
#include "app/window_cmd.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>  // the error banner's place (ImGui::FindWindowByName)
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <backends/imgui_impl_opengl3.h>

#include "app/common.h"
#include "app/companion.h"
#include "midi_io/live_input.h"
#include "midi_io/user_dirs.h"
#include "render/gl/camera.h"
#include "render/gl/gl.h"
#include "render/gl/gl_context.h"
#include "render/gl/image.h"
#include "render/gl/labels.h"
#include "render/gl/scene_renderer.h"
#include "render/model/scene_model.h"
#include "render/ui/practice_ui.h"

namespace kenban::app {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The clock the MIDI input stamps its events with.
std::int64_t steadyNs() { return midi::LiveInput::nowNs(); }

// --- arguments -------------------------------------------------------------------------------------
struct Checked {
  int width = 1280, height = 720;
  midi::MidiApi api = midi::MidiApi::Default;
  std::optional<follow::FollowMode> mode;
  follow::HandsToPlay hands = follow::HandsToPlay::Both;
  std::optional<fs::path> screenshot;
  render::CameraPreset camera = render::CameraPreset::Player;
};

Checked check(const WindowArgs& a) {
  Checked c;
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 320 ||
      h < 240 || w > 7680 || h > 4320) {
    throw InputError("--size " + a.size + ": give WIDTHxHEIGHT in pixels, from 320x240 to 7680x4320");
  }
  c.width = w;
  c.height = h;
  const std::optional<midi::MidiApi> api = midi::parseMidiApi(a.api);
  if (!api) throw InputError("--api " + a.api + ": must be default, alsa or jack");
  c.api = *api;
  if (a.camera == "player") c.camera = render::CameraPreset::Player;
  else if (a.camera == "top") c.camera = render::CameraPreset::Top;
  else if (a.camera == "side") c.camera = render::CameraPreset::Side;
  else throw InputError("--camera " + a.camera + ": must be player, top or side");
  if (!a.mode.empty()) {
    if (a.mode == "wait") c.mode = follow::FollowMode::Wait;
    else if (a.mode == "follow") c.mode = follow::FollowMode::Follow;
    else if (a.mode == "play-along") c.mode = follow::FollowMode::PlayAlong;
    else if (a.mode == "free") c.mode = follow::FollowMode::FreePlay;
    else throw InputError("--mode " + a.mode + ": must be wait, follow, play-along or free");
  }
  if (a.hands == "both") c.hands = follow::HandsToPlay::Both;
  else if (a.hands == "right") c.hands = follow::HandsToPlay::Right;
  else if (a.hands == "left") c.hands = follow::HandsToPlay::Left;
  else throw InputError("--hands " + a.hands + ": must be both, right or left");
  if (!(std::isfinite(a.speed) && a.speed > 0.0 && a.speed <= 100.0)) {
    throw InputError("--speed " + num("%g", a.speed) + ": must be above 0 and at most 100");
  }
  if (!(std::isfinite(a.atSec) && a.atSec >= 0.0 && a.atSec <= 86400.0)) {
    throw InputError("--at " + num("%g", a.atSec) + ": must be between 0 and 86400 seconds");
  }
  if (!(std::isfinite(a.quitAfterSec) && a.quitAfterSec >= 0.0)) throw InputError("--quit-after: must be 0 or more seconds");
  std::error_code ec;
  if (!a.replay.empty() && !fs::is_regular_file(a.replay, ec)) throw InputError("--replay " + a.replay + ": no such file");
  if (!a.piece.empty() && !fs::is_regular_file(a.piece, ec)) throw InputError("--piece " + a.piece + ": no such file");
  if (!a.screenshot.empty()) {
    const fs::path p(a.screenshot);
    const fs::path dir = fs::absolute(p).parent_path();
    if (fs::is_directory(p, ec)) throw InputError("--screenshot " + a.screenshot + ": is a folder, not a file");
    if (!fs::is_directory(dir, ec)) throw InputError("--screenshot " + a.screenshot + ": the folder " + dir.string() + " does not exist");
    c.screenshot = p;
  }
  return c;
}

follow::FollowMode followModeOf(ui::StartMode m) {
  switch (m) {
    case ui::StartMode::Practice: return follow::FollowMode::Wait;
    case ui::StartMode::PlayAlong: return follow::FollowMode::PlayAlong;
    case ui::StartMode::Follow: return follow::FollowMode::Follow;
    case ui::StartMode::FreePlay: return follow::FollowMode::FreePlay;
    case ui::StartMode::Demo: return follow::FollowMode::Follow;
  }
  return follow::FollowMode::Follow;
}

ui::StartMode startModeOf(follow::FollowMode m, bool replay) {
  if (replay) return ui::StartMode::Demo;
  switch (m) {
    case follow::FollowMode::Wait: return ui::StartMode::Practice;
    case follow::FollowMode::PlayAlong: return ui::StartMode::PlayAlong;
    case follow::FollowMode::Follow: return ui::StartMode::Follow;
    case follow::FollowMode::FreePlay: return ui::StartMode::FreePlay;
  }
  return ui::StartMode::Follow;
}

render::CameraPreset cameraOf(ui::CameraPreset p) {
  switch (p) {
    case ui::CameraPreset::Player: return render::CameraPreset::Player;
    case ui::CameraPreset::Top: return render::CameraPreset::Top;
    case ui::CameraPreset::Side: return render::CameraPreset::Side;
  }
  return render::CameraPreset::Player;
}

const std::vector<std::string>& handPresets() {
  static const std::vector<std::string> kPresets{"adult-medium", "adult-large", "adult-small", "child-8"};
  return kPresets;
}

// --- the window's state ----------------------------------------------------------------------------
struct App {
  const WindowArgs& args;
  Checked checked;
  CompanionConfig config;
  std::unique_ptr<Companion> companion;
  std::unique_ptr<render::SceneModel> model;
  std::unique_ptr<render::SceneRenderer> renderer;
  render::Camera camera;
  render::SceneOptions sceneOptions;
  ui::UiState ui;
  TakeSettings next;                    // the settings of the next take
  std::string demoReplay;               // the file a Demo replays
  std::optional<TakeSettings> pendingStart;  // started once the piece is planned
  std::vector<std::string> errors;      // shown until dismissed
  std::vector<std::string> messages;    // the latest, in the status line
  ui::RecentFiles recent;
  fs::path recentFile;
  int handPreset = 0;
  std::string customHand;
  double pieceDurationSec = 0.0;

  explicit App(const WindowArgs& a) : args(a) {}

  void addError(const std::string& e) {
    errors.push_back(e);
    if (errors.size() > 8) errors.erase(errors.begin());
  }
};

// --- the UI's model --------------------------------------------------------------------------------
ui::UiModel uiModel(App& app, const session::SessionSnapshot& snap, std::int64_t nowNs, float dpi) {
  ui::UiModel m;
  Companion& c = *app.companion;
  m.dpiScale = dpi;
  const InputStatus in = c.inputStatus();
  m.inputs = in.ports;
  for (std::size_t i = 0; i < in.ports.size(); ++i) {
    if (!in.connected.empty() && in.ports[i] == in.connected) m.connectedInput = static_cast<int>(i);
  }
  m.inputStatus = in.state;
  m.eventsPerSec = in.eventsPerSecond;
  m.overflows = static_cast<long>(in.overflow);
  m.pieceName = c.pieceName();
  if (c.state() == CompanionState::Loading || c.state() == CompanionState::Starting) {
    m.loadProgress = static_cast<float>(c.progress(nowNs));
  }
  m.recentFiles = app.recent.paths();
  m.mode = startModeOf(app.next.mode, !app.next.replay.empty());
  m.running = c.state() == CompanionState::Running;
  m.positionSec = snap.positionSec;
  m.durationSec = app.pieceDurationSec;
  m.bar = snap.bar;
  m.hands = app.next.hands;
  m.otherHand = app.next.otherHandMuted ? ui::OtherHand::Muted : ui::OtherHand::Auto;
  m.tempoPercent = m.running ? snap.tempoPercent : app.next.tempoPercent;
  if (const session::Session* s = c.session(); s && !s->freePlay()) {
    const double beat = s->follower().score().beatLengthAt(snap.positionSec);
    if (beat > 0.0) m.tempoBpm = 60.0 / beat * m.tempoPercent / 100.0;
  }
  m.metronome = app.next.metronome;
  m.leadInBeats = static_cast<int>(std::lround(app.next.leadInBeats));
  if (app.next.loop) {
    m.loopA = app.next.loop->aSec;
    m.loopB = app.next.loop->bSec;
  } else if (app.ui.loopStep == 1) {
    m.loopA = app.next.startScoreSec;
  }
  m.handPresets = handPresets();
  m.handPreset = app.customHand.empty() ? app.handPreset : -1;
  m.customHandFile = app.customHand;
  m.lookAheadSec = app.sceneOptions.guideLeadSec;
  const auto acc = [](const follow::AccuracyCounts& k) { return k.accuracy(); };
  m.live.accuracy = acc(snap.overall.counts);
  m.live.rightAccuracy = acc(snap.rightCounts.counts);
  m.live.leftAccuracy = acc(snap.leftCounts.counts);
  m.live.correct = snap.overall.counts.correct;
  m.live.wrong = snap.overall.counts.wrongPitch;
  m.live.missed = snap.overall.counts.missed;
  m.live.early = snap.overall.counts.early;
  m.live.late = snap.overall.counts.late;
  m.live.extra = snap.overall.counts.extra;
  if (const std::optional<TakeSummary>& t = c.lastTake(); t && !m.running) {
    m.summary.available = true;
    if (!t->stats.bars.empty()) {
      const int first = t->stats.bars.front().bar, last = t->stats.bars.back().bar;
      m.summary.firstBar = first;
      m.summary.barAccuracy.assign(static_cast<std::size_t>(last - first + 1), NAN);
      for (const follow::BarStats& b : t->stats.bars) {
        m.summary.barAccuracy[static_cast<std::size_t>(b.bar - first)] = static_cast<float>(b.stats.counts.accuracy());
      }
    }
    const follow::TimingHistogram& h = t->stats.overall.timing;
    m.summary.timing.assign(h.counts.begin(), h.counts.end());
    m.summary.timingMinMs = static_cast<float>(h.minMs);
    m.summary.timingBinMs = static_cast<float>(h.binMs);
    m.summary.meanAbsMs = h.n > 0 ? h.meanAbsMs : NAN;
    m.summary.takeFile = t->midi.string();
  }
  m.errors = app.errors;
  return m;
}

// --- carrying out the UI's actions -----------------------------------------------------------------
void reloadHand(App& app, const std::string& presetOrFile) {
  try {
    app.config.hand = loadHand(presetOrFile);
  } catch (const std::exception& e) {
    app.addError(std::string("hand: ") + e.what());
    return;
  }
  // A new hand: a new plan, model and renderer (the capsules' sizes).
  CompanionConfig cfg = app.config;
  cfg.openInput = app.companion->config().openInput;
  app.companion = std::make_unique<Companion>(cfg);
  app.companion->openPiece(app.companion->piecePath());
  app.model = std::make_unique<render::SceneModel>(cfg.keyboard, cfg.hand);
  std::string error;
  app.renderer = render::SceneRenderer::create(cfg.keyboard, cfg.hand, error);
  if (!app.renderer) app.addError("cannot draw the scene: " + error);
}

void startTake(App& app, std::int64_t nowNs) {
  TakeSettings s = app.next;
  if (app.companion->state() == CompanionState::Loading) {
    app.pendingStart = s;
    return;
  }
  app.companion->start(s, nowNs);
  app.model->clear();
}

void apply(App& app, const ui::UiActions& a, std::int64_t nowNs, GLFWwindow* window) {
  Companion& c = *app.companion;
  const bool running = c.state() == CompanionState::Running || c.state() == CompanionState::Starting;
  if (a.openReplay) app.demoReplay = *a.openReplay;
  if (a.openPiece) {
    app.recent.add(*a.openPiece);
    if (auto e = app.recent.save(app.recentFile)) app.messages.push_back(*e);
    c.openPiece(fs::path(*a.openPiece));
  }
  if (a.hands) app.next.hands = *a.hands;
  if (a.otherHand) app.next.otherHandMuted = *a.otherHand == ui::OtherHand::Muted;
  if (a.tempoPercent) app.next.tempoPercent = std::clamp(*a.tempoPercent, 10.0, 400.0);
  if (a.metronome) app.next.metronome = *a.metronome;
  if (a.leadInBeats) app.next.leadInBeats = std::clamp(*a.leadInBeats, 0, 64);
  if (a.loopSetA) {
    app.next.startScoreSec = std::max(0.0, *a.loopSetA);
    app.next.loop.reset();
  }
  if (a.loopSetB) {
    const double from = app.next.startScoreSec;
    if (*a.loopSetB > from + 0.05) {
      app.next.loop = follow::LoopRange{from, *a.loopSetB};
    } else {
      app.addError("loop: B must come after A (" + num("%.1f", from) + " s)");
    }
  }
  if (a.loopClear) app.next.loop.reset();
  if (a.seekTo || a.seekBy) {
    const double pos = app.companion->snapshot(nowNs).positionSec;
    double to = a.seekTo ? *a.seekTo : pos + *a.seekBy;
    to = std::clamp(to, 0.0, std::max(0.0, app.pieceDurationSec));
    app.next.startScoreSec = to;
    if (running) startTake(app, nowNs);  // a take jumps: it is saved and a new one begins there
  }
  if (a.handPreset && *a.handPreset >= 0 && *a.handPreset < static_cast<int>(handPresets().size())) {
    app.handPreset = *a.handPreset;
    app.customHand.clear();
    reloadHand(app, handPresets()[static_cast<std::size_t>(*a.handPreset)]);
  }
  if (a.handFile) {
    app.customHand = *a.handFile;
    reloadHand(app, *a.handFile);
  }
  if (a.lookAheadSec) app.sceneOptions.guideLeadSec = std::clamp(*a.lookAheadSec, 0.1, 2.0);
  if (a.selectInput && *a.selectInput >= 0) {
    const InputStatus in = app.companion->inputStatus();
    if (*a.selectInput < static_cast<int>(in.ports.size())) {
      app.companion->selectInput(in.ports[static_cast<std::size_t>(*a.selectInput)], nowNs);
    }
  }
  if (a.reconnect) {
    app.companion->refreshPorts();
    app.companion->selectInput(app.companion->config().input, nowNs);
  }
  if (a.camera) app.camera.setPreset(cameraOf(*a.camera));
  if (a.dismissError && *a.dismissError >= 0 && *a.dismissError < static_cast<int>(app.errors.size())) {
    app.errors.erase(app.errors.begin() + *a.dismissError);
  }
  if (a.replayTake) {
    if (const std::optional<TakeSummary> t = app.companion->lastTake(); t && !t->midi.empty()) {
      app.next.replay = t->midi.string();
      app.next.mode = t->mode == follow::FollowMode::FreePlay ? follow::FollowMode::FreePlay : follow::FollowMode::Follow;
      startTake(app, nowNs);
    } else {
      app.addError("no take to replay yet");
    }
  }
  const auto startMode = [&](ui::StartMode m) {
    app.next.mode = followModeOf(m);
    if (m == ui::StartMode::Demo) {
      if (app.demoReplay.empty()) {
        app.addError("Demo: choose a take or a MIDI file to replay");
        return;
      }
      app.next.replay = app.demoReplay;
    } else {
      app.next.replay.clear();
    }
    startTake(app, nowNs);
  };
  if (a.start) startMode(*a.start);
  if (a.stop) {
    c.stop(nowNs);
    app.pendingStart.reset();
  }
  if (a.toggleRun && !a.start && !a.stop) {
    if (running || app.pendingStart) {
      app.companion->stop(nowNs);
      app.pendingStart.reset();
    } else {
      startMode(startModeOf(app.next.mode, !app.next.replay.empty()));
    }
  }
  if (a.quit) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

// The camera follows the mouse where the UI does not want it: drag to orbit, wheel to zoom.
void cameraInput(App& app) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse) return;
  if (io.MouseDown[0] || io.MouseDown[1]) app.camera.orbit(io.MouseDelta.x, io.MouseDelta.y);
  if (io.MouseWheel != 0.0f) app.camera.zoom(io.MouseWheel);
}

// The frame drawn so far (the read buffer), rows top-down, opaque.
render::Image readFrame(int w, int h) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  render::Image img{w, h, std::vector<std::uint8_t>(px.size())};
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    std::copy_n(px.data() + static_cast<std::size_t>(h - 1 - y) * row, row, img.rgba.data() + y * row);
  }
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  return img;
}

// Where the window opens but OpenGL 3.3 does not (an old driver, a remote desktop): a plain
// window with whatever OpenGL there is, drawn by ImGui's OpenGL 2 backend, says so, and offers
// what still works. False when not even that window opens.
bool showNoGl33(const WindowArgs& a, const Checked& c, const std::string& why) {
  if (glfwInit() != GLFW_TRUE) return false;
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_VISIBLE, a.hidden ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(c.width, c.height, "kenban", nullptr, nullptr);
  if (!window) return false;
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string found = std::string(version ? version : "?") + " (" + (renderer ? renderer : "?") + ")";
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL2_Init();
  const auto start = Clock::now();
  bool saved = false;
  while (!glfwWindowShouldClose(window)) {
    glfwPollEvents();
    ImGui_ImplOpenGL2_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x / 2, io.DisplaySize.y / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(640.0f, io.DisplaySize.x - 20), 0), ImGuiCond_Always);
    ImGui::Begin("kenban needs OpenGL 3.3", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::TextWrapped("The 3D window needs OpenGL 3.3, and this display offers OpenGL %s.", found.c_str());
    ImGui::TextWrapped("%s", why.c_str());
    ImGui::Spacing();
    ImGui::TextWrapped("Everything else works without it: `kenban follow` follows you at the keyboard and records "
                       "your takes, `kenban plan` plans fingerings, and `kenban render` draws this window's "
                       "picture into a video with no display.");
    if (ImGui::Button("Quit")) glfwSetWindowShouldClose(window, GLFW_TRUE);
    ImGui::End();
    ImGui::Render();
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(window, &fbw, &fbh);
    glViewport(0, 0, fbw, fbh);
    glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (c.screenshot && elapsed >= 0.3 && !saved) {
      (void)render::writePng(*c.screenshot, readFrame(fbw, fbh));
      saved = true;
      glfwSetWindowShouldClose(window, GLFW_TRUE);
    }
    if (a.quitAfterSec > 0.0 && elapsed >= a.quitAfterSec) glfwSetWindowShouldClose(window, GLFW_TRUE);
    glfwSwapBuffers(window);
  }
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  return true;
}

}  // namespace

void addWindowOptions(CLI::App& app, WindowArgs& a) {
  app.add_option("--piece", a.piece, "The window: the piece to open (MIDI, MusicXML or PIG file); default the built-in piece");
  app.add_option("--replay", a.replay, "The window: replay this take or MIDI file as if played live, at once (Demo)");
  app.add_option("--mode", a.mode, "The window: start at once in this mode: wait, follow, play-along or free");
  app.add_option("--speed", a.speed, "The window: the replay's speed factor; default 1");
  app.add_option("--hands", a.hands, "The window: hands practised: both, right or left; default both");
  app.add_option("--screenshot", a.screenshot, "The window: save the frame at --at seconds as a PNG, then exit");
  app.add_option("--at", a.atSec, "With --screenshot: seconds after the start (default 2)");
  app.add_option("--size", a.size, "The window's size in pixels, WIDTHxHEIGHT; default 1280x720");
  app.add_option("--camera", a.camera, "The window: the view, player (default), top or side");
  app.add_option("--hand", a.hand, "The window: hand model, a preset or a file; default adult-medium");
  app.add_option("--keyboard", a.keyboard, "The window: the keyboard, a preset (88, 76, 61) or a file; default 88");
  app.add_option("--input", a.input, "The window: MIDI input port (number, name or part); default the last used");
  app.add_option("--api", a.api, "The window: MIDI system: default (ALSA, else JACK), alsa or jack");
  app.add_option("--sound", a.sound, "The window: a MIDI output for the metronome and the other hand's part");
  app.add_flag("--hidden", a.hidden, "The window: draw it without showing it (with --screenshot or --quit-after)");
  app.add_option("--quit-after", a.quitAfterSec, "The window: close after this many seconds");
}

// --- the loop --------------------------------------------------------------------------------------
int runWindow(const WindowArgs& a, const WindowHooks& hooks) {
  App app(a);
  app.checked = check(a);
  const Checked& c = app.checked;
  const bool stepped = c.screenshot.has_value();
  app.config.keyboard = loadKeyboard(a.keyboard);
  app.config.hand = loadHand(a.hand);
  if (!a.hand.empty()) {
    const auto& presets = handPresets();
    const auto it = std::find(presets.begin(), presets.end(), a.hand);
    if (it != presets.end()) app.handPreset = static_cast<int>(it - presets.begin());
    else app.customHand = a.hand;
  }
  app.config.api = c.api;
  app.config.input = a.input;
  app.config.sound = a.sound;
  app.config.steppedClock = stepped;
  app.config.openInput = !stepped;  // a screenshot shows what is replayed, never a keyboard

  std::string error;
  std::unique_ptr<render::GlContext> context =
      render::GlContext::createWindow(c.width, c.height, "kenban", !a.hidden, error);
  if (!context && error.rfind("OpenGL 3.3 is not available", 0) == 0 && showNoGl33(a, c, error)) {
    std::cerr << "kenban: " << error << "\n";
    return kExitInternal;
  }
  if (!context) {
    std::cerr << "kenban: cannot open the window: " << error
              << "\n(`kenban plan` plans with no window; `kenban render` draws frames with no display)\n";
    return kExitInternal;
  }
  GLFWwindow* window = context->window();
  if (!window) {
    std::cerr << "kenban: cannot open the window: no window system\n";
    return kExitInternal;
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is the program's, not a file's
  // High-DPI: the UI scales its fonts and sizes by the model's dpiScale; the style's sizes here.
  const float dpi = std::max(1.0f, context->contentScale());
  ImGui::StyleColorsDark();
  ImGui::GetStyle().ScaleAllSizes(dpi);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330");

  app.companion = std::make_unique<Companion>(app.config);
  app.model = std::make_unique<render::SceneModel>(app.config.keyboard, app.config.hand);
  app.renderer = render::SceneRenderer::create(app.config.keyboard, app.config.hand, error);
  if (!app.renderer) app.addError("cannot draw the scene: " + error);
  if (hooks.barHorizonSec > 0.0f) app.sceneOptions.barHorizonSec = hooks.barHorizonSec;
  if (hooks.barMmPerSec > 0.0f) app.sceneOptions.barMmPerSec = hooks.barMmPerSec;
  app.camera = render::Camera::forKeyboard(app.config.keyboard, app.sceneOptions.barHorizonSec * app.sceneOptions.barMmPerSec,
                                           c.camera);
  app.ui.camera = c.camera == render::CameraPreset::Top    ? ui::CameraPreset::Top
                  : c.camera == render::CameraPreset::Side ? ui::CameraPreset::Side
                                                           : ui::CameraPreset::Player;
  const midi::UserDirs dirs = midi::userDirs();
  app.recentFile = dirs.config / "recent.txt";
  if (auto e = app.recent.load(app.recentFile)) app.addError(*e);
  app.next.hands = c.hands;
  app.next.replaySpeed = a.speed;
  app.companion->openPiece(a.piece.empty() ? std::nullopt : std::optional<fs::path>(a.piece));
  if (!a.piece.empty()) {
    app.recent.add(fs::absolute(a.piece).string());
    (void)app.recent.save(app.recentFile);
  }
  if (!a.replay.empty() || c.mode) {
    app.next.mode = c.mode.value_or(follow::FollowMode::Follow);
    app.next.replay = a.replay;
    app.demoReplay = a.replay;
    app.pendingStart = app.next;
    app.ui.screen = ui::Screen::Practice;
  }

  const std::int64_t t0 = steadyNs();
  const double intervalSec = 1.0 / 60.0;
  long frame = 0;
  std::int64_t lastEndNs = t0, nextDeadlineNs = t0;
  double workEmaSec = 0.004, swapEmaSec = 0.0;
  bool latchedLast = false;
  // The late drain's lead on the frame's end: the repaint of the keys and the swap fit in it.
  constexpr std::int64_t kLateMarginNs = 1'500'000;
  struct Pending {
    int pitch;
    std::int64_t stampNs;
  };
  std::vector<Pending> unseen;  // notes played, not yet shown lit (hooks only)
  int exitCode = kExitOk;
  while (!glfwWindowShouldClose(window)) {
    // Pace to the frame interval where the swap does not (late: the input is drained after).
    // A frame that latched its keys late has waited already, before its late drain.
    if (!stepped && swapEmaSec < 0.002 && !latchedLast) {
      const std::int64_t wakeNs = nextDeadlineNs - static_cast<std::int64_t>((workEmaSec + 0.001) * 1e9);
      const std::int64_t sleepNs = wakeNs - steadyNs();
      if (sleepNs > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(sleepNs));
    }
    const std::int64_t frameStartNs = steadyNs();
    const std::int64_t nowNs = stepped ? t0 + static_cast<std::int64_t>(std::llround(frame * intervalSec * 1e9)) : frameStartNs;
    glfwPollEvents();
    Companion& comp = *app.companion;
    // On the stepped clock the take's time stands still while the piece is being planned, so that
    // the frame at --at is the same however long the planning took.
    while (stepped && comp.state() == CompanionState::Loading) {
      comp.frame(nowNs);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (app.pendingStart && comp.state() == CompanionState::Ready) {
      comp.start(*app.pendingStart, nowNs);
      app.model->clear();
      app.pendingStart.reset();
    }
    const FrameEvents ev = comp.frame(nowNs);
    if (ev.takeStarted) app.model->clear();
    for (const KeyEvent& k : ev.keys) {
      app.model->playerKey(k.pitch, k.down, k.perfSec);
      if (hooks.onFrame && k.down) unseen.push_back({k.pitch, k.stampNs});
    }
    for (const session::NoteReport& r : ev.reports) app.model->report(r);
    for (std::string& e : comp.takeErrors()) app.addError(e);
    for (std::string& m : comp.takeMessages()) {
      // A device back: its "disconnected" banner goes (the reconnection is in the status line).
      if (m.find(" reconnected") != std::string::npos) {
        std::erase_if(app.errors, [](const std::string& e) { return e.find(" disconnected;") != std::string::npos; });
      }
      app.messages.push_back(std::move(m));
    }
    if (app.messages.size() > 4) app.messages.erase(app.messages.begin(), app.messages.end() - 4);
    {
      const session::Session* s = comp.session();
      app.pieceDurationSec = s && !s->freePlay() ? comp.pieceLengthSec() : 0.0;
    }

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const session::SessionSnapshot snap = comp.snapshot(nowNs);
    const ui::UiModel model = uiModel(app, snap, nowNs, dpi);
    const ui::UiActions actions = ui::drawPracticeUi(model, app.ui);
    // (The status line: the latest message, bottom left.)
    if (!app.messages.empty()) {
      ImGui::GetForegroundDrawList()->AddText(ImVec2(app.ui.sceneArea.x0 + 10.0f * dpi, io.DisplaySize.y - 22.0f * dpi),
                                              IM_COL32(200, 200, 200, 220), app.messages.back().c_str());
    }
    cameraInput(app);
    app.sceneOptions.fingerNumbers = app.ui.fingerNumbers;
    app.sceneOptions.showGuide = app.ui.showGuide;
    app.sceneOptions.showNowHand = app.ui.showNowHand;

    int fbw = 0, fbh = 0;
    context->framebufferSize(fbw, fbh);
    render::Scene scene;
    if (const session::Session* s = comp.session()) scene = app.model->build(snap, *s, app.sceneOptions);
    else scene = app.model->build(snap, Piece{}, {}, app.sceneOptions, follow::HandsToPlay::Both, true);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, std::max(1, fbw), std::max(1, fbh));
    glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    int sceneCalls = 1;
    // The scene's area (display coordinates, from the UI) in framebuffer pixels.
    const float sx = static_cast<float>(fbw) / std::max(1.0f, io.DisplaySize.x);
    const float sy = static_cast<float>(fbh) / std::max(1.0f, io.DisplaySize.y);
    const ui::UiRect area = app.ui.sceneArea;
    const int ax = std::clamp(static_cast<int>(std::lround(area.x0 * sx)), 0, fbw);
    const int ayTop = std::clamp(static_cast<int>(std::lround(area.y0 * sy)), 0, fbh);
    const int aw = std::clamp(static_cast<int>(std::lround((area.x1 - area.x0) * sx)), 0, fbw - ax);
    const int ah = std::clamp(static_cast<int>(std::lround((area.y1 - area.y0) * sy)), 0, fbh - ayTop);
    if (app.renderer && aw > 16 && ah > 16) {
      app.renderer->draw(scene, app.camera, aw, ah, ax, fbh - ayTop - ah);
      sceneCalls += app.renderer->lastDrawCalls();
      // Labels come in the area's pixels; ImGui works in display coordinates.
      std::vector<render::ScreenLabel> labels = app.renderer->labels(scene, app.camera, aw, ah);
      for (render::ScreenLabel& l : labels) {
        l.xPx = (l.xPx + static_cast<float>(ax)) / sx;
        l.yPx = (l.yPx + static_cast<float>(ayTop)) / sy;
      }
      render::drawLabels(ImGui::GetBackgroundDrawList(), labels);
    }
    ImGui::Render();
    ImDrawData* dd = ImGui::GetDrawData();
    ImGui_ImplOpenGL3_RenderDrawData(dd);
    int imguiCalls = 0;
    for (int i = 0; i < dd->CmdListsCount; ++i) imguiCalls += dd->CmdLists[i]->CmdBuffer.Size;
    // Late latching: once the frame is drawn, the input is drained again, and the keys that notes
    // played meanwhile light are repainted before the swap, so that a note waits for the next
    // frame only when it comes during this one's last moment. Not on the stepped clock (nothing
    // comes late there), nor under the help, the file list or an error banner, which may lie over
    // the keys.
    std::int64_t waitedNs = 0;  // the late drain's wait for the frame to be due (not work)
    const bool late = !stepped && app.renderer && aw > 16 && ah > 16 && !app.ui.help && !app.ui.fileDialog;
    latchedLast = late;
    if (late) {
      // The error banner lies over the bottom of the scene: nothing is repainted below its top.
      int clipBottom = 0;
      if (const ImGuiWindow* banner = ImGui::FindWindowByName("##errors"); banner && banner->Active) {
        clipBottom = fbh - static_cast<int>(std::floor(banner->Pos.y * sy));
      }
      glFinish();
      // Where the swap does not pace the frames, the late drain waits until just before the
      // frame is due, so that the drains come one frame interval apart.
      if (swapEmaSec < 0.002) {
        const std::int64_t wakeNs = nextDeadlineNs - kLateMarginNs;
        const std::int64_t sleepNs = wakeNs - steadyNs();
        if (sleepNs > 0) {
          const std::int64_t before = steadyNs();
          std::this_thread::sleep_for(std::chrono::nanoseconds(sleepNs));
          waitedNs = steadyNs() - before;
        }
      }
      const FrameEvents lateEv = comp.frame(steadyNs());
      for (const KeyEvent& k : lateEv.keys) {
        app.model->playerKey(k.pitch, k.down, k.perfSec);
        if (hooks.onFrame && k.down) unseen.push_back({k.pitch, k.stampNs});
      }
      for (const session::NoteReport& r : lateEv.reports) app.model->report(r);
      if (!lateEv.keys.empty() || !lateEv.reports.empty()) {
        render::Scene fresh;
        if (const session::Session* s = comp.session()) fresh = app.model->build(snap, *s, app.sceneOptions);
        else fresh = app.model->build(snap, Piece{}, {}, app.sceneOptions, follow::HandsToPlay::Both, true);
        if (app.renderer->drawKeyColours(scene, fresh, app.camera, aw, ah, ax, fbh - ayTop - ah, clipBottom) > 0) {
          ++sceneCalls;
        }
        scene.keys = std::move(fresh.keys);
      }
    }
    // Carried out after the frame is drawn, so that what the user clicked is what they saw.
    apply(app, actions, nowNs, window);

    if (stepped && static_cast<double>(nowNs - t0) * 1e-9 >= a.atSec - 1e-9) {
      glReadBuffer(GL_BACK);
      if (std::string e = render::writePng(*c.screenshot, readFrame(fbw, fbh)); !e.empty()) {
        std::cerr << "kenban: --screenshot: " << e << "\n";
        exitCode = kExitInternal;
      } else {
        std::cout << "kenban: screenshot at " << num("%.2f", a.atSec) << " s: " << c.screenshot->string() << "\n";
      }
      break;
    }
    if (hooks.finishEachFrame) glFinish();
    const std::int64_t drawnNs = steadyNs();
    context->swapBuffers();
    const std::int64_t endNs = steadyNs();
    swapEmaSec = 0.9 * swapEmaSec + 0.1 * (static_cast<double>(endNs - drawnNs) * 1e-9);
    workEmaSec = 0.9 * workEmaSec + 0.1 * (static_cast<double>(drawnNs - frameStartNs - waitedNs) * 1e-9);
    if (hooks.onFrame) {
      FrameReport r;
      r.workMs = static_cast<double>(drawnNs - frameStartNs - waitedNs) * 1e-6;
      r.intervalMs = static_cast<double>(endNs - lastEndNs) * 1e-6;
      r.drawCalls = sceneCalls + imguiCalls;
      r.bars = static_cast<int>(scene.bars.size());
      // Notes whose keys this frame showed lit (or down): the frame is done at endNs.
      std::erase_if(unseen, [&](const Pending& p) {
        if (p.pitch < scene.lowestPitch || p.pitch > scene.highestPitch) return true;
        const render::KeyState& k = scene.keys[static_cast<std::size_t>(p.pitch - scene.lowestPitch)];
        if (k.playerDown || k.light != render::KeyLight::None) {
          r.inputToPixelsMs.push_back(static_cast<double>(endNs - p.stampNs) * 1e-6);
          return true;
        }
        return false;
      });
      hooks.onFrame(r);
    }
    lastEndNs = endNs;
    nextDeadlineNs = std::max(nextDeadlineNs + static_cast<std::int64_t>(intervalSec * 1e9), endNs);
    ++frame;
    if (a.quitAfterSec > 0.0 && static_cast<double>(nowNs - t0) * 1e-9 >= a.quitAfterSec) break;
  }
  // A take still running is saved; where it went is said on the terminal too.
  app.companion->stop(stepped ? t0 + static_cast<std::int64_t>(std::llround(frame * intervalSec * 1e9)) : steadyNs());
  for (const std::string& m : app.companion->takeMessages()) {
    if (m.rfind("take saved", 0) == 0) std::cout << "kenban: " << m << "\n";
  }
  for (const std::string& e : app.companion->takeErrors()) std::cerr << "kenban: " << e << "\n";
  app.companion.reset();
  app.renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return exitCode;
}

}  // namespace kenban::app
