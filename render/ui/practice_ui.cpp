// The practice screen. Sections: names, helpers, start screen, top bar, panels (input, piece,
// tempo, loop, hand, view, take), file dialog, help, errors, shortcuts, the frame.
//
// Layout at 1280x720 and scale 1: a top bar 44 px high, the settings in a column 360 px wide on the
// left, the take's statistics and the view 340 px wide on the right, the middle left to the 3D scene; dialogs and
// the help in the middle, errors at the bottom in the middle.
// Every size is multiplied by the scale (UiModel::dpiScale times io.FontGlobalScale).
#include "render/ui/practice_ui.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "imgui.h"

namespace kenban::ui {

// --- names ---------------------------------------------------------------------------------------
const char* startModeName(StartMode mode) {
  switch (mode) {
    case StartMode::Practice: return "Practice";
    case StartMode::PlayAlong: return "Play along";
    case StartMode::Follow: return "Follow";
    case StartMode::FreePlay: return "Free play";
    case StartMode::Demo: return "Demo";
  }
  return "?";
}

const char* cameraPresetName(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::Player: return "Player";
    case CameraPreset::Top: return "Top";
    case CameraPreset::Side: return "Side";
  }
  return "?";
}

bool UiActions::any() const {
  return start || stop || toggleRun || openPiece || openReplay || hands || otherHand || tempoPercent ||
         metronome || leadInBeats || loopSetA || loopSetB || loopClear || seekTo || seekBy ||
         handPreset || handFile || lookAheadSec || replayTake || selectInput || reconnect || camera ||
         dismissError || quit;
}

// --- helpers -------------------------------------------------------------------------------------
namespace {

constexpr StartMode kModes[] = {StartMode::Practice, StartMode::PlayAlong, StartMode::Follow,
                                StartMode::FreePlay, StartMode::Demo};
constexpr CameraPreset kCameras[] = {CameraPreset::Player, CameraPreset::Top, CameraPreset::Side};
constexpr ImGuiWindowFlags kFixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;
const ImVec4 kRed{0.95f, 0.35f, 0.3f, 1.0f};
const ImVec4 kAmber{1.0f, 0.75f, 0.2f, 1.0f};
const ImVec4 kGreen{0.4f, 0.85f, 0.4f, 1.0f};
const ImVec4 kDim{0.6f, 0.6f, 0.6f, 1.0f};

const char* modeHint(StartMode mode) {
  switch (mode) {
    case StartMode::Practice: return "Waits for each chord: take your time.";
    case StartMode::PlayAlong: return "Runs at the set tempo, with the metronome.";
    case StartMode::Follow: return "Follows you: play at your own tempo.";
    case StartMode::FreePlay: return "No piece: the hands show what you play.";
    case StartMode::Demo: return "Replays a take or a MIDI file, as if played.";
  }
  return "";
}

// One frame's drawing context.
struct Ctx {
  const UiModel& model;
  UiState& state;
  UiActions actions;
  float scale = 1.0f;  // for sizes
  float fontScale = 1.0f;
};

// Records the last item's rectangle under `id` (tests click it).
void keep(Ctx& c, const std::string& id) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  c.state.rects[id] = {a.x, a.y, b.x, b.y};
}

bool finite(double v) { return std::isfinite(v); }

// "93 %", or "--" where nothing was judged.
std::string percent(double share) {
  if (!finite(share)) return "--";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100.0 * std::clamp(share, 0.0, 1.0));
  return buf;
}

std::string fileName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Red (0) to amber (0.5) to green (1).
ImU32 accuracyColour(float share) {
  if (!std::isfinite(share)) return IM_COL32(90, 90, 90, 255);
  const float t = std::clamp(share, 0.0f, 1.0f);
  const float r = t < 0.5f ? 0.9f : 0.9f - (t - 0.5f) * 1.2f;
  const float g = t < 0.5f ? 0.3f + t * 1.0f : 0.8f;
  return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, 0.25f, 1.0f));
}

void openFileDialog(Ctx& c, FilePurpose purpose) {
  UiState& st = c.state;
  st.fileDialog = true;
  st.fileDialogFocus = true;
  st.filePurpose = purpose;
  const FileFilter filter = purpose == FilePurpose::HandFile ? FileFilter::HandFile : FileFilter::Music;
  st.files.setFilter(filter);
  if (!st.filesOpened) {
    // First time: where the model says, else beside the most recent file, else here.
    std::string from = c.model.browseFrom;
    if (from.empty() && !c.model.recentFiles.empty()) {
      from = std::filesystem::path(c.model.recentFiles.front()).parent_path().string();
    }
    if (st.files.open(from.empty() ? std::filesystem::path(".") : std::filesystem::path(from))) {
      st.files.open(".");
    }
    st.filesOpened = true;
  } else {
    st.files.refresh();  // with this purpose's filter; files may have come or gone since
  }
}

void toggleLoop(Ctx& c) {
  UiState& st = c.state;
  switch (st.loopStep) {
    case 0:
      c.actions.loopSetA = c.model.positionSec;
      st.loopStep = 1;
      break;
    case 1:
      c.actions.loopSetB = c.model.positionSec;
      st.loopStep = 2;
      break;
    default:
      c.actions.loopClear = true;
      st.loopStep = 0;
      break;
  }
}

void changeTempo(Ctx& c, double byPercent) {
  const double now = finite(c.model.tempoPercent) ? c.model.tempoPercent : 100.0;
  c.actions.tempoPercent = std::clamp(now + byPercent, 10.0, 300.0);
}

void backToStart(Ctx& c) {
  if (c.model.running) c.actions.stop = true;
  c.state.screen = Screen::Start;
}

// --- start screen --------------------------------------------------------------------------------
void drawStart(Ctx& c) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(io.DisplaySize, ImGuiCond_Always);
  ImGui::Begin("kenban##start", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::SetWindowFontScale(c.fontScale);
  const float s = c.scale;
  const float width = 420.0f * s, height = 58.0f * s;
  const float left = std::max(8.0f * s, (io.DisplaySize.x - width) / 2);
  ImGui::SetCursorPos(ImVec2(left, std::max(16.0f * s, io.DisplaySize.y * 0.12f)));
  ImGui::SetWindowFontScale(c.fontScale * 1.8f);
  ImGui::TextUnformatted("kenban");
  ImGui::SetWindowFontScale(c.fontScale);
  ImGui::SetCursorPosX(left);
  if (c.model.pieceName.empty()) {
    ImGui::TextColored(kDim, "No piece open: Practice, Play along and Follow use the built-in one.");
  } else {
    ImGui::Text("Piece: %s", c.model.pieceName.c_str());
  }
  ImGui::Dummy(ImVec2(0, 10.0f * s));
  for (const StartMode mode : kModes) {
    ImGui::SetCursorPosX(left);
    const std::string label = std::string(startModeName(mode)) + "##start";
    if (ImGui::Button(label.c_str(), ImVec2(width, height))) {
      if (mode == StartMode::Demo) {
        openFileDialog(c, FilePurpose::DemoReplay);
      } else {
        c.actions.start = mode;
        c.state.screen = Screen::Practice;
      }
    }
    keep(c, std::string("start.") + startModeName(mode));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", modeHint(mode));
    ImGui::SetCursorPosX(left + 12.0f * s);
    ImGui::TextColored(kDim, "%s", modeHint(mode));
    ImGui::Dummy(ImVec2(0, 2.0f * s));
  }
  ImGui::Dummy(ImVec2(0, 8.0f * s));
  ImGui::SetCursorPosX(left);
  if (ImGui::Button("Open a piece...", ImVec2(width / 2 - 4.0f * s, 0))) openFileDialog(c, FilePurpose::Piece);
  keep(c, "start.open");
  ImGui::SameLine();
  if (ImGui::Button("Quit", ImVec2(width / 2 - 4.0f * s, 0))) c.actions.quit = true;
  keep(c, "start.quit");
  ImGui::SetCursorPosX(left);
  ImGui::TextColored(kDim, "H or F1: help");
  ImGui::End();
}

// --- top bar -------------------------------------------------------------------------------------
void drawTopBar(Ctx& c) {
  const ImGuiIO& io = ImGui::GetIO();
  const UiModel& m = c.model;
  const float s = c.scale;
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, 44.0f * s), ImGuiCond_Always);
  ImGui::Begin("##bar", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  ImGui::SetWindowFontScale(c.fontScale);
  if (ImGui::Button("< Back")) backToStart(c);
  keep(c, "bar.back");
  ImGui::SameLine();
  if (ImGui::Button(m.running ? "Stop (Space)" : "Start (Space)", ImVec2(130.0f * s, 0))) c.actions.toggleRun = true;
  keep(c, "bar.run");
  ImGui::SameLine();
  ImGui::Text("%s", startModeName(m.mode));
  ImGui::SameLine();
  const double pos = finite(m.positionSec) ? m.positionSec : 0.0;
  if (m.durationSec > 0 && finite(m.durationSec)) {
    ImGui::Text("| %.1f / %.1f s | bar %d", pos, m.durationSec, m.bar);
  } else {
    ImGui::Text("| %.1f s | bar %d", pos, m.bar);
  }
  ImGui::SameLine();
  ImGui::Text("| %.0f %%", finite(m.tempoPercent) ? m.tempoPercent : 100.0);
  if (m.loopA || m.loopB) {
    const auto at = [](const std::optional<double>& v) { return v && std::isfinite(*v) ? *v : NAN; };
    ImGui::SameLine();
    ImGui::TextColored(kAmber, "| loop %.1f-%.1f s", at(m.loopA), at(m.loopB));
  }
  ImGui::SameLine();
  const float right = io.DisplaySize.x - 150.0f * s;
  {
    // The piece's name, shortened to the room left before Help and Quit.
    std::string name = "| " + (m.pieceName.empty() ? std::string("(built-in piece)") : m.pieceName);
    const float room = right - ImGui::GetCursorPosX() - 8.0f * s;
    if (ImGui::CalcTextSize(name.c_str()).x > room) {
      while (name.size() > 3 && ImGui::CalcTextSize((name + "...").c_str()).x > room) name.pop_back();
      name += "...";
    }
    if (room > 20.0f * s) ImGui::TextColored(kDim, "%s", name.c_str());
  }
  if (ImGui::GetCursorPosX() < right) ImGui::SameLine(right);
  else ImGui::SameLine();
  if (ImGui::Button("Help")) c.state.help = !c.state.help;
  keep(c, "bar.help");
  ImGui::SameLine();
  if (ImGui::Button("Quit")) c.actions.quit = true;
  keep(c, "bar.quit");
  ImGui::End();
}

// --- panels --------------------------------------------------------------------------------------
void panelInput(Ctx& c) {
  const UiModel& m = c.model;
  if (m.inputs.empty()) {
    ImGui::TextColored(kAmber, "No MIDI input found.");
  } else {
    const bool valid = m.connectedInput >= 0 && m.connectedInput < static_cast<int>(m.inputs.size());
    const char* current = valid ? m.inputs[static_cast<std::size_t>(m.connectedInput)].c_str() : "(none)";
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##input", current)) {
      for (int i = 0; i < static_cast<int>(m.inputs.size()); ++i) {
        ImGui::PushID(i);
        if (ImGui::Selectable(m.inputs[static_cast<std::size_t>(i)].c_str(), i == m.connectedInput)) {
          c.actions.selectInput = i;
        }
        ImGui::PopID();
      }
      ImGui::EndCombo();
    }
    keep(c, "input.select");
  }
  if (!m.inputStatus.empty()) {
    ImGui::TextColored(m.connectedInput >= 0 ? kGreen : kAmber, "%s", m.inputStatus.c_str());
  }
  ImGui::Text("%.0f events/s", finite(m.eventsPerSec) ? m.eventsPerSec : 0.0);
  if (m.overflows > 0) {
    ImGui::SameLine();
    ImGui::TextColored(kRed, "%ld lost", m.overflows);
  }
  if (ImGui::Button("Reconnect")) c.actions.reconnect = true;
  keep(c, "input.reconnect");
}

void panelPiece(Ctx& c) {
  const UiModel& m = c.model;
  // The file's name on a line of its own, its folder below in grey (wrapped), the whole path in
  // a tooltip: a long path wrapped as one text broke the name itself across lines.
  if (m.pieceName.empty()) {
    ImGui::TextUnformatted("(built-in piece)");
  } else {
    const std::string name = fileName(m.pieceName);
    ImGui::TextUnformatted(name.c_str());
    keep(c, "piece.name");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m.pieceName.c_str());
    if (name.size() < m.pieceName.size()) {
      const std::string folder = m.pieceName.substr(0, m.pieceName.size() - name.size());
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("%s", folder.c_str());
      ImGui::PopStyleColor();
      keep(c, "piece.folder");
    }
  }
  if (m.loadProgress) {
    const float p = std::isfinite(*m.loadProgress) ? std::clamp(*m.loadProgress, 0.0f, 1.0f) : 0.0f;
    ImGui::ProgressBar(p, ImVec2(-1, 0), "loading");
  }
  if (ImGui::Button("Open...")) openFileDialog(c, FilePurpose::Piece);
  keep(c, "piece.open");
  ImGui::SameLine();
  if (ImGui::Button("Replay a file...")) openFileDialog(c, FilePurpose::Replay);
  keep(c, "piece.replay");
  ImGui::SameLine();
  ImGui::BeginDisabled(m.recentFiles.empty());
  const bool recent = ImGui::BeginCombo("##recent", "Recent", ImGuiComboFlags_NoPreview);
  keep(c, "piece.recent");
  if (recent) {
    for (std::size_t i = 0; i < m.recentFiles.size() && i < RecentFiles::kMax; ++i) {
      ImGui::PushID(static_cast<int>(i));
      if (ImGui::Selectable(fileName(m.recentFiles[i]).c_str())) c.actions.openPiece = m.recentFiles[i];
      keep(c, "recent." + std::to_string(i));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m.recentFiles[i].c_str());
      ImGui::PopID();
    }
    ImGui::EndCombo();
  }
  ImGui::EndDisabled();
  ImGui::Separator();
  ImGui::TextUnformatted("Hands");
  const struct {
    follow::HandsToPlay hands;
    const char* label;
    const char* id;
  } hands[] = {{follow::HandsToPlay::Both, "Both", "hands.both"},
               {follow::HandsToPlay::Left, "Left", "hands.left"},
               {follow::HandsToPlay::Right, "Right", "hands.right"}};
  for (const auto& h : hands) {
    ImGui::SameLine();
    if (ImGui::RadioButton(h.label, m.hands == h.hands) && m.hands != h.hands) c.actions.hands = h.hands;
    keep(c, h.id);
  }
  ImGui::BeginDisabled(m.hands == follow::HandsToPlay::Both);
  ImGui::TextUnformatted("Other hand");
  ImGui::SameLine();
  if (ImGui::RadioButton("Auto", m.otherHand == OtherHand::Auto) && m.otherHand != OtherHand::Auto) {
    c.actions.otherHand = OtherHand::Auto;
  }
  keep(c, "other.auto");
  ImGui::SameLine();
  if (ImGui::RadioButton("Muted", m.otherHand == OtherHand::Muted) && m.otherHand != OtherHand::Muted) {
    c.actions.otherHand = OtherHand::Muted;
  }
  keep(c, "other.muted");
  ImGui::EndDisabled();
}

void panelTempo(Ctx& c) {
  const UiModel& m = c.model;
  float tempo = static_cast<float>(finite(m.tempoPercent) ? m.tempoPercent : 100.0);
  ImGui::SetNextItemWidth(-90.0f * c.scale);
  if (ImGui::SliderFloat("##tempo", &tempo, 10.0f, 200.0f, "%.0f %%")) c.actions.tempoPercent = tempo;
  keep(c, "tempo.slider");
  ImGui::SameLine();
  if (ImGui::Button("-5")) changeTempo(c, -5);
  keep(c, "tempo.down");
  ImGui::SameLine();
  if (ImGui::Button("+5")) changeTempo(c, +5);
  keep(c, "tempo.up");
  if (m.tempoBpm > 0 && finite(m.tempoBpm)) ImGui::Text("%.0f bpm", m.tempoBpm);
  else ImGui::TextColored(kDim, "bpm unknown");
  bool metronome = m.metronome;
  if (ImGui::Checkbox("Metronome", &metronome)) c.actions.metronome = metronome;
  keep(c, "tempo.metronome");
  int leadIn = std::clamp(m.leadInBeats, 0, 16);
  ImGui::SetNextItemWidth(-90.0f * c.scale);
  if (ImGui::SliderInt("Lead-in", &leadIn, 0, 16, leadIn == 0 ? "none" : "%d beats")) c.actions.leadInBeats = leadIn;
  keep(c, "tempo.leadin");
}

void panelLoop(Ctx& c) {
  const UiModel& m = c.model;
  const double pos = finite(m.positionSec) ? m.positionSec : 0.0;
  const auto at = [](const std::optional<double>& v) {
    if (!v || !std::isfinite(*v)) return std::string("--");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f s", *v);
    return std::string(buf);
  };
  ImGui::Text("A %s   B %s   now %.1f s", at(m.loopA).c_str(), at(m.loopB).c_str(), pos);
  if (ImGui::Button("Set A")) {
    c.actions.loopSetA = pos;
    c.state.loopStep = 1;
  }
  keep(c, "loop.setA");
  ImGui::SameLine();
  if (ImGui::Button("Set B")) {
    c.actions.loopSetB = pos;
    c.state.loopStep = 2;
  }
  keep(c, "loop.setB");
  ImGui::SameLine();
  if (ImGui::Button("Clear")) {
    c.actions.loopClear = true;
    c.state.loopStep = 0;
  }
  keep(c, "loop.clear");
  ImGui::SameLine();
  ImGui::TextColored(kDim, "(L)");
  char back[32], ahead[32];
  std::snprintf(back, sizeof back, "<< %.0f s", c.state.seekStepSec);
  std::snprintf(ahead, sizeof ahead, "%.0f s >>", c.state.seekStepSec);
  if (ImGui::Button(back)) c.actions.seekBy = -c.state.seekStepSec;
  keep(c, "seek.back");
  ImGui::SameLine();
  if (ImGui::Button(ahead)) c.actions.seekBy = c.state.seekStepSec;
  keep(c, "seek.ahead");
  ImGui::SameLine();
  if (ImGui::Button("To A") && m.loopA) c.actions.seekTo = *m.loopA;
  keep(c, "seek.toA");
  ImGui::SameLine();
  if (ImGui::Button("To start")) c.actions.seekTo = 0.0;
  keep(c, "seek.start");
}

void panelHand(Ctx& c) {
  const UiModel& m = c.model;
  const bool valid = m.handPreset >= 0 && m.handPreset < static_cast<int>(m.handPresets.size());
  const std::string current = valid ? m.handPresets[static_cast<std::size_t>(m.handPreset)]
                              : !m.customHandFile.empty() ? fileName(m.customHandFile)
                                                          : std::string("(default)");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##hand", current.c_str())) {
    for (int i = 0; i < static_cast<int>(m.handPresets.size()); ++i) {
      ImGui::PushID(i);
      if (ImGui::Selectable(m.handPresets[static_cast<std::size_t>(i)].c_str(), i == m.handPreset)) {
        c.actions.handPreset = i;
      }
      ImGui::PopID();
    }
    if (ImGui::Selectable("Custom file...")) openFileDialog(c, FilePurpose::HandFile);
    ImGui::EndCombo();
  }
  keep(c, "hand.preset");
  if (ImGui::Button("Hand file...")) openFileDialog(c, FilePurpose::HandFile);
  keep(c, "hand.file");
  float look = static_cast<float>(finite(m.lookAheadSec) ? m.lookAheadSec : 2.0);
  ImGui::SetNextItemWidth(-90.0f * c.scale);
  // The guide hand's lead: within the motion the session plans ahead (2.5 s).
  if (ImGui::SliderFloat("Look-ahead", &look, 0.1f, 2.0f, "%.1f s")) c.actions.lookAheadSec = look;
  keep(c, "hand.lookahead");
}

void panelView(Ctx& c) {
  UiState& st = c.state;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::BeginCombo("##camera", cameraPresetName(st.camera))) {
    for (const CameraPreset p : kCameras) {
      if (ImGui::Selectable(cameraPresetName(p), p == st.camera)) {
        st.camera = p;
        c.actions.camera = p;
      }
    }
    ImGui::EndCombo();
  }
  keep(c, "view.camera");
  // Choosing the preset again puts the view back where the preset has it.
  if (ImGui::Button("Reset view")) c.actions.camera = st.camera;
  keep(c, "view.reset");
  ImGui::Checkbox("Finger numbers", &st.fingerNumbers);
  keep(c, "view.fingers");
  ImGui::Checkbox("Guide hands", &st.showGuide);
  keep(c, "view.guide");
  ImGui::SameLine();
  ImGui::Checkbox("Hands now", &st.showNowHand);
  keep(c, "view.now");
}

void barStrip(Ctx& c, const TakeSummary& sum) {
  const int n = static_cast<int>(sum.barAccuracy.size());
  if (n == 0) {
    ImGui::TextColored(kDim, "No bars judged.");
    return;
  }
  const float s = c.scale;
  const float width = std::max(40.0f * s, ImGui::GetContentRegionAvail().x);
  const float cell = std::clamp(width / static_cast<float>(n), 3.0f * s, 18.0f * s);
  const int perRow = std::max(1, static_cast<int>(width / cell));
  const int rows = (n + perRow - 1) / perRow;
  const float rowH = 14.0f * s;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##strip", ImVec2(width, rowH * static_cast<float>(rows)));
  keep(c, "take.strip");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  for (int i = 0; i < n; ++i) {
    const float x = origin.x + cell * static_cast<float>(i % perRow);
    const float y = origin.y + rowH * static_cast<float>(i / perRow);
    dl->AddRectFilled(ImVec2(x, y), ImVec2(x + cell - 1.0f, y + rowH - 2.0f),
                      accuracyColour(sum.barAccuracy[static_cast<std::size_t>(i)]));
  }
  if (ImGui::IsItemHovered()) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const int col = static_cast<int>((mouse.x - origin.x) / cell);
    const int row = static_cast<int>((mouse.y - origin.y) / rowH);
    const int i = row * perRow + col;
    if (col >= 0 && col < perRow && i >= 0 && i < n) {
      ImGui::SetTooltip("bar %d: %s", sum.firstBar + i, percent(sum.barAccuracy[static_cast<std::size_t>(i)]).c_str());
    }
  }
}

void panelTake(Ctx& c) {
  const UiModel& m = c.model;
  const TakeCounts& t = m.live;
  ImGui::Text("Accuracy %s   right %s   left %s", percent(t.accuracy).c_str(), percent(t.rightAccuracy).c_str(),
              percent(t.leftAccuracy).c_str());
  ImGui::TextColored(kGreen, "%d correct", t.correct);
  ImGui::SameLine();
  ImGui::TextColored(kAmber, "%d early  %d late", t.early, t.late);
  ImGui::TextColored(kRed, "%d wrong  %d missed  %d extra", t.wrong, t.missed, t.extra);
  const TakeSummary& sum = m.summary;
  if (!sum.available) return;
  ImGui::Separator();
  ImGui::TextUnformatted("Last take, bar by bar");
  barStrip(c, sum);
  if (!sum.timing.empty()) {
    char overlay[48];
    if (std::isfinite(sum.meanAbsMs)) std::snprintf(overlay, sizeof overlay, "mean |error| %.0f ms", sum.meanAbsMs);
    else std::snprintf(overlay, sizeof overlay, "no timed notes");
    std::vector<float> counts(sum.timing.size());
    std::transform(sum.timing.begin(), sum.timing.end(), counts.begin(),
                   [](float v) { return std::isfinite(v) ? std::max(v, 0.0f) : 0.0f; });
    ImGui::PlotHistogram("##timing", counts.data(), static_cast<int>(counts.size()), 0, overlay, 0.0f, FLT_MAX,
                         ImVec2(-1, 70.0f * c.scale));
    keep(c, "take.timing");
    const float lo = sum.timingMinMs, hi = sum.timingMinMs + sum.timingBinMs * static_cast<float>(counts.size());
    ImGui::TextColored(kDim, "%+.0f ms  early  |  late  %+.0f ms", static_cast<double>(lo), static_cast<double>(hi));
  }
  if (!sum.takeFile.empty()) ImGui::TextColored(kDim, "Saved: %s", fileName(sum.takeFile).c_str());
  if (ImGui::Button("Replay the take")) c.actions.replayTake = true;
  keep(c, "take.replay");
}

void drawPanels(Ctx& c) {
  const ImGuiIO& io = ImGui::GetIO();
  const float s = c.scale;
  const float top = 44.0f * s;
  const float width = std::min(360.0f * s, io.DisplaySize.x);
  UiState& st = c.state;
  st.sceneArea = {width, top, io.DisplaySize.x, io.DisplaySize.y};
  // The settings on the left, in one column that scrolls where it does not fit.
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, std::max(100.0f, io.DisplaySize.y - top)), ImGuiCond_Always);
  ImGui::Begin("##panels", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar);
  ImGui::SetWindowFontScale(c.fontScale);
  const struct {
    const char* title;
    bool* open;
    void (*draw)(Ctx&);
  } panels[] = {{"Input", &st.showInput, panelInput}, {"Piece", &st.showPiece, panelPiece},
                {"Tempo", &st.showTempo, panelTempo}, {"Loop", &st.showLoop, panelLoop},
                {"Hand", &st.showHand, panelHand}};
  for (const auto& p : panels) {
    ImGui::SetNextItemOpen(*p.open, ImGuiCond_Always);
    *p.open = ImGui::CollapsingHeader(p.title);
    keep(c, std::string("panel.") + p.title);
    if (*p.open) {
      ImGui::PushID(p.title);
      p.draw(c);
      ImGui::PopID();
      ImGui::Spacing();
    }
  }
  ImGui::End();
  // The take and the view on the right, beside the scene: the statistics are watched while playing.
  const float takeWidth = std::min(340.0f * s, std::max(120.0f, io.DisplaySize.x - width));
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - takeWidth, top), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(takeWidth, 0), ImVec2(takeWidth, std::max(100.0f, io.DisplaySize.y - top)));
  ImGui::Begin("##take", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::SetWindowFontScale(c.fontScale);
  ImGui::SetNextItemOpen(st.showTake, ImGuiCond_Always);
  st.showTake = ImGui::CollapsingHeader("Take");
  keep(c, "panel.Take");
  if (st.showTake) {
    ImGui::PushID("Take");
    panelTake(c);
    ImGui::PopID();
  }
  ImGui::SetNextItemOpen(st.showView, ImGuiCond_Always);
  st.showView = ImGui::CollapsingHeader("View");
  keep(c, "panel.View");
  if (st.showView) {
    ImGui::PushID("View");
    panelView(c);
    ImGui::PopID();
  }
  ImGui::End();
}

// --- file dialog ---------------------------------------------------------------------------------
void drawFileDialog(Ctx& c) {
  UiState& st = c.state;
  const ImGuiIO& io = ImGui::GetIO();
  const float s = c.scale;
  const ImVec2 size(std::min(640.0f * s, io.DisplaySize.x - 20.0f), std::min(460.0f * s, io.DisplaySize.y - 20.0f));
  ImGui::SetNextWindowPos(ImVec2((io.DisplaySize.x - size.x) / 2, (io.DisplaySize.y - size.y) / 2), ImGuiCond_Always);
  ImGui::SetNextWindowSize(size, ImGuiCond_Always);
  // Focused when it opens, not every frame: focus taken each frame would cancel clicks elsewhere
  // (an error's dismiss button).
  if (st.fileDialogFocus) ImGui::SetNextWindowFocus();
  st.fileDialogFocus = false;
  const char* title = st.filePurpose == FilePurpose::HandFile ? "Choose a hand file###files"
                      : st.filePurpose == FilePurpose::Piece  ? "Open a piece###files"
                                                              : "Replay a take or a MIDI file###files";
  bool open = true;
  ImGui::Begin(title, &open, kFixed);
  ImGui::SetWindowFontScale(c.fontScale);
  ImGui::TextWrapped("%s", st.files.directory().string().c_str());
  if (!st.files.error().empty()) ImGui::TextColored(kRed, "%s", st.files.error().c_str());
  const float footer = ImGui::GetFrameHeightWithSpacing() + 4.0f * s;
  ImGui::BeginChild("##entries", ImVec2(0, -footer), true);
  int chosen = -1;
  const std::vector<FileEntry>& entries = st.files.entries();
  for (int i = 0; i < static_cast<int>(entries.size()); ++i) {
    const FileEntry& e = entries[static_cast<std::size_t>(i)];
    ImGui::PushID(i);
    if (e.directory) ImGui::PushStyleColor(ImGuiCol_Text, kAmber);
    if (ImGui::Selectable(e.name.c_str())) chosen = i;
    if (e.directory) ImGui::PopStyleColor();
    keep(c, "file:" + e.name);
    ImGui::PopID();
  }
  if (entries.size() <= 1) ImGui::TextColored(kDim, "No folders or files kenban reads here.");
  ImGui::EndChild();
  if (ImGui::Button("Cancel")) open = false;
  keep(c, "files.cancel");
  ImGui::SameLine();
  ImGui::TextColored(kDim, st.filePurpose == FilePurpose::HandFile ? "hand files: .toml"
                                                                   : "MIDI, PIG .txt, MusicXML");
  ImGui::End();
  if (chosen >= 0) {
    const FileEntry e = entries[static_cast<std::size_t>(chosen)];  // a copy: enter() refills the list
    if (e.directory) {
      st.files.enter(e);
    } else {
      const std::string path = e.path.string();
      switch (st.filePurpose) {
        case FilePurpose::Piece: c.actions.openPiece = path; break;
        case FilePurpose::Replay: c.actions.openReplay = path; break;
        case FilePurpose::DemoReplay:
          c.actions.openReplay = path;
          c.actions.start = StartMode::Demo;
          st.screen = Screen::Practice;
          break;
        case FilePurpose::HandFile: c.actions.handFile = path; break;
      }
      open = false;
    }
  }
  if (!open) st.fileDialog = false;
}

// --- help ----------------------------------------------------------------------------------------
void drawHelp(Ctx& c) {
  const ImGuiIO& io = ImGui::GetIO();
  const float s = c.scale;
  const ImVec2 size(std::min(460.0f * s, io.DisplaySize.x - 20.0f), 0);
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x / 2, io.DisplaySize.y / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(size, ImGuiCond_Always);
  ImGui::Begin("Keyboard shortcuts###help", &c.state.help, kFixed | ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::SetWindowFontScale(c.fontScale);
  const char* rows[][2] = {{"Space", "start / stop"},
                           {"L", "loop: set A here, then B, then clear"},
                           {"Left / Right", "seek back / ahead"},
                           {"Up / Down", "tempo +5 % / -5 %"},
                           {"H or F1", "this help"},
                           {"Esc", "close, or back to the start"},
                           {"Mouse drag", "turn the view (View: Reset view goes back)"},
                           {"Mouse wheel", "zoom"}};
  if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_RowBg)) {
    for (const auto& r : rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(kAmber, "%s", r[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r[1]);
    }
    ImGui::EndTable();
  }
  ImGui::TextColored(kDim, "Shortcuts are off while a text field is being edited.");
  if (ImGui::Button("Close")) c.state.help = false;
  keep(c, "help.close");
  ImGui::End();
}

// --- errors --------------------------------------------------------------------------------------
void drawErrors(Ctx& c) {
  const UiModel& m = c.model;
  if (m.errors.empty()) return;
  const ImGuiIO& io = ImGui::GetIO();
  const float s = c.scale;
  const float width = std::min(560.0f * s, io.DisplaySize.x - 20.0f);
  // At the bottom in the middle: clear of the panels, the centred dialogs and the bar.
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x / 2, io.DisplaySize.y - 10.0f * s), ImGuiCond_Always,
                          ImVec2(0.5f, 1.0f));
  ImGui::SetNextWindowSize(ImVec2(width, 0), ImGuiCond_Always);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.35f, 0.08f, 0.08f, 0.95f));
  ImGui::Begin("##errors", nullptr, kFixed | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::SetWindowFontScale(c.fontScale);
  for (std::size_t i = 0; i < m.errors.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::Button("Dismiss")) c.actions.dismissError = static_cast<int>(i);
    keep(c, "error." + std::to_string(i));
    ImGui::SameLine();
    ImGui::TextWrapped("%s", m.errors[i].c_str());
    ImGui::PopID();
  }
  ImGui::End();
  ImGui::PopStyleColor();
}

// --- shortcuts -----------------------------------------------------------------------------------
bool pressed(int index, bool repeat = false) {
  return index >= 0 && index < static_cast<int>(IM_ARRAYSIZE(ImGuiIO::KeysDown)) && ImGui::IsKeyPressed(index, repeat);
}
bool pressedKey(ImGuiKey key, bool repeat = false) { return pressed(ImGui::GetKeyIndex(key), repeat); }

void shortcuts(Ctx& c) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;  // typing in a field
  UiState& st = c.state;
  if (pressed(st.keys.h) || pressed(st.keys.f1)) st.help = !st.help;
  if (pressedKey(ImGuiKey_Escape)) {
    if (st.help) st.help = false;
    else if (st.fileDialog) st.fileDialog = false;
    else if (st.screen == Screen::Practice) backToStart(c);
    return;
  }
  if (st.screen != Screen::Practice || st.fileDialog) return;
  if (pressedKey(ImGuiKey_Space)) c.actions.toggleRun = true;
  if (pressed(st.keys.l)) toggleLoop(c);
  if (pressedKey(ImGuiKey_LeftArrow, true)) c.actions.seekBy = -st.seekStepSec;
  if (pressedKey(ImGuiKey_RightArrow, true)) c.actions.seekBy = st.seekStepSec;
  if (pressedKey(ImGuiKey_UpArrow, true)) changeTempo(c, +5);
  if (pressedKey(ImGuiKey_DownArrow, true)) changeTempo(c, -5);
}

}  // namespace

// --- the frame -----------------------------------------------------------------------------------
UiActions drawPracticeUi(const UiModel& model, UiState& state) {
  const ImGuiIO& io = ImGui::GetIO();
  const float dpi = std::isfinite(model.dpiScale) ? std::clamp(model.dpiScale, 0.5f, 4.0f) : 1.0f;
  Ctx c{model, state, {}, dpi * (io.FontGlobalScale > 0 ? io.FontGlobalScale : 1.0f), dpi};
  state.rects.clear();
  // The loop step follows the loop the app reports, where it reports one.
  if (model.loopB) state.loopStep = 2;
  else if (model.loopA) state.loopStep = 1;
  if (state.screen == Screen::Start) {
    state.sceneArea = {0, 0, io.DisplaySize.x, io.DisplaySize.y};
    drawStart(c);
  } else {
    drawTopBar(c);
    drawPanels(c);
  }
  if (state.fileDialog) drawFileDialog(c);
  if (state.help) drawHelp(c);
  drawErrors(c);
  shortcuts(c);
  return c.actions;
}

}  // namespace kenban::ui
