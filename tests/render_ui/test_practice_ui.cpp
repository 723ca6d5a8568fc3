// The practice screen, headless: Dear ImGui with no backend, fed simulated mouse clicks and key
// presses (the 1.86 input API), checked through the actions it returns and the state it keeps.
// Sections: the harness, modes and start/stop, the loop, shortcuts, the file dialog, robustness.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "imgui.h"
#include "render/ui/practice_ui.h"

namespace kenban::ui {
namespace {

namespace fs = std::filesystem;

// --- the harness ---------------------------------------------------------------------------------
// GLFW's key codes, as its backend fills io.KeysDown (UiKeys' defaults are the same).
constexpr int kSpace = 32, kEscape = 256, kRight = 262, kLeft = 263, kDown = 264, kUp = 265;
constexpr int kKeyL = 76, kKeyH = 72, kF1 = 290;

class PracticeUi : public ::testing::Test {
 protected:
  void SetUp() override {
    ctx_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(1280, 720);
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* px = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&px, &w, &h);
    const std::pair<int, int> map[] = {{ImGuiKey_Tab, 258},       {ImGuiKey_LeftArrow, kLeft},
                                       {ImGuiKey_RightArrow, kRight}, {ImGuiKey_UpArrow, kUp},
                                       {ImGuiKey_DownArrow, kDown}, {ImGuiKey_Backspace, 259},
                                       {ImGuiKey_Space, kSpace},    {ImGuiKey_Enter, 257},
                                       {ImGuiKey_Escape, kEscape},  {ImGuiKey_A, 65}};
    for (const auto& [key, code] : map) io.KeyMap[key] = code;
  }
  void TearDown() override { ImGui::DestroyContext(ctx_); }

  UiActions frame() {
    ImGui::NewFrame();
    const UiActions a = drawPracticeUi(model, state);
    ImGui::Render();
    return a;
  }
  // Settles the layout (windows sized to their content appear a frame late).
  void settle() {
    frame();
    frame();
  }
  // Mouse down on the widget's centre for a frame, up the next; the actions of either frame.
  UiActions click(const std::string& id) {
    settle();
    const auto it = state.rects.find(id);
    EXPECT_NE(it, state.rects.end()) << "no widget " << id;
    if (it == state.rects.end()) return {};
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(it->second.cx(), it->second.cy());
    io.MouseDown[0] = true;
    const UiActions down = frame();
    io.MouseDown[0] = false;
    const UiActions up = frame();
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
    return down.any() ? down : up;
  }
  // A key pressed for one frame and released the next.
  UiActions press(int code) {
    ImGuiIO& io = ImGui::GetIO();
    io.KeysDown[code] = true;
    const UiActions down = frame();
    io.KeysDown[code] = false;
    const UiActions up = frame();
    return down.any() ? down : up;
  }
  void toPractice() {
    state.screen = Screen::Practice;
    settle();
  }

  ImGuiContext* ctx_ = nullptr;
  UiModel model;
  UiState state;
};

// --- modes and start/stop ------------------------------------------------------------------------
TEST_F(PracticeUi, AClickOnFollowStartsFollowAndShowsThePracticeScreen) {
  ASSERT_EQ(state.screen, Screen::Start);
  const UiActions a = click("start.Follow");
  ASSERT_TRUE(a.start.has_value());
  EXPECT_EQ(*a.start, StartMode::Follow);
  EXPECT_EQ(state.screen, Screen::Practice);
  settle();
  EXPECT_TRUE(state.rects.count("bar.run")) << "the practice screen is drawn";
  EXPECT_FALSE(state.rects.count("start.Follow"));
  // Space: start/stop.
  EXPECT_TRUE(press(kSpace).toggleRun);
  EXPECT_TRUE(click("bar.run").toggleRun);
  // Esc: back to the start, stopping a running take.
  model.running = true;
  const UiActions back = press(kEscape);
  EXPECT_TRUE(back.stop);
  EXPECT_EQ(state.screen, Screen::Start);
}

TEST_F(PracticeUi, EachStartIsOneClick) {
  for (const StartMode mode : {StartMode::Practice, StartMode::PlayAlong, StartMode::Follow, StartMode::FreePlay}) {
    state.screen = Screen::Start;
    const UiActions a = click(std::string("start.") + startModeName(mode));
    ASSERT_TRUE(a.start) << startModeName(mode);
    EXPECT_EQ(*a.start, mode);
    EXPECT_EQ(state.screen, Screen::Practice);
  }
}

TEST_F(PracticeUi, DemoAsksForItsFileFirst) {
  const fs::path dir = fs::temp_directory_path() / ("kenban_ui_demo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "take.mid") << "x";
  model.browseFrom = dir.string();
  const UiActions a = click("start.Demo");
  EXPECT_FALSE(a.start) << "no demo without a file";
  EXPECT_TRUE(state.fileDialog);
  EXPECT_EQ(state.screen, Screen::Start);
  const UiActions chosen = click("file:take.mid");
  ASSERT_TRUE(chosen.start);
  EXPECT_EQ(*chosen.start, StartMode::Demo);
  ASSERT_TRUE(chosen.openReplay);
  EXPECT_EQ(fs::path(*chosen.openReplay), dir / "take.mid");
  EXPECT_FALSE(state.fileDialog);
  EXPECT_EQ(state.screen, Screen::Practice);
  fs::remove_all(dir);
}

// --- the loop ------------------------------------------------------------------------------------
TEST_F(PracticeUi, LSetsAThenBThenClears) {
  toPractice();
  model.positionSec = 3.0;
  const UiActions a = press(kKeyL);
  ASSERT_TRUE(a.loopSetA);
  EXPECT_DOUBLE_EQ(*a.loopSetA, 3.0);
  EXPECT_FALSE(a.loopSetB || a.loopClear);
  model.positionSec = 7.5;
  const UiActions b = press(kKeyL);
  ASSERT_TRUE(b.loopSetB);
  EXPECT_DOUBLE_EQ(*b.loopSetB, 7.5);
  EXPECT_FALSE(b.loopSetA || b.loopClear);
  const UiActions c = press(kKeyL);
  EXPECT_TRUE(c.loopClear);
  EXPECT_FALSE(c.loopSetA || c.loopSetB);
  EXPECT_TRUE(press(kKeyL).loopSetA) << "and round again";
}

TEST_F(PracticeUi, TheLoopPanelsButtons) {
  toPractice();
  model.positionSec = 3.0;
  const UiActions a = click("loop.setA");
  ASSERT_TRUE(a.loopSetA);
  EXPECT_DOUBLE_EQ(*a.loopSetA, 3.0);
  model.loopA = 3.0;  // the app reports the loop
  model.positionSec = 7.5;
  const UiActions b = click("loop.setB");
  ASSERT_TRUE(b.loopSetB);
  EXPECT_DOUBLE_EQ(*b.loopSetB, 7.5);
  model.loopB = 7.5;
  EXPECT_TRUE(press(kKeyL).loopClear) << "L after a loop set in the panel clears it";
  model.loopA.reset();
  model.loopB.reset();
  EXPECT_TRUE(click("loop.clear").loopClear);
  EXPECT_TRUE(press(kKeyL).loopSetA);
}

// --- shortcuts -----------------------------------------------------------------------------------
TEST_F(PracticeUi, SeekTempoAndHelp) {
  toPractice();
  model.tempoPercent = 100.0;
  const UiActions right = press(kRight);
  ASSERT_TRUE(right.seekBy);
  EXPECT_DOUBLE_EQ(*right.seekBy, 2.0);
  const UiActions left = press(kLeft);
  ASSERT_TRUE(left.seekBy);
  EXPECT_DOUBLE_EQ(*left.seekBy, -2.0);
  const UiActions up = press(kUp);
  ASSERT_TRUE(up.tempoPercent);
  EXPECT_DOUBLE_EQ(*up.tempoPercent, 105.0);
  const UiActions down = press(kDown);
  ASSERT_TRUE(down.tempoPercent);
  EXPECT_DOUBLE_EQ(*down.tempoPercent, 95.0);
  EXPECT_FALSE(state.help);
  press(kKeyH);
  EXPECT_TRUE(state.help);
  settle();
  EXPECT_TRUE(state.rects.count("help.close")) << "the overlay is drawn";
  press(kEscape);
  EXPECT_FALSE(state.help);
  EXPECT_EQ(state.screen, Screen::Practice) << "Esc closed the help only";
  press(kF1);
  EXPECT_TRUE(state.help);
  click("help.close");
  EXPECT_FALSE(state.help);
}

TEST_F(PracticeUi, NoShortcutsWhileTypingInAField) {
  toPractice();
  // Ctrl+click turns the tempo slider into a text field.
  ImGuiIO& io = ImGui::GetIO();
  io.KeyCtrl = true;
  click("tempo.slider");
  io.KeyCtrl = false;
  frame();
  ASSERT_TRUE(io.WantTextInput) << "the slider is being typed into";
  const UiActions a = press(kKeyL);
  EXPECT_FALSE(a.loopSetA);
  EXPECT_FALSE(press(kSpace).toggleRun);
}

TEST_F(PracticeUi, PanelsGiveTheirActions) {
  toPractice();
  model.inputs = {"Piano", "Synth"};
  model.connectedInput = 0;
  model.handPresets = {"adult-medium", "child"};
  EXPECT_TRUE(click("input.reconnect").reconnect);
  const UiActions right = click("hands.right");
  ASSERT_TRUE(right.hands);
  EXPECT_EQ(*right.hands, follow::HandsToPlay::Right);
  model.hands = follow::HandsToPlay::Right;
  const UiActions muted = click("other.muted");
  ASSERT_TRUE(muted.otherHand);
  EXPECT_EQ(*muted.otherHand, OtherHand::Muted);
  const UiActions metronome = click("tempo.metronome");
  ASSERT_TRUE(metronome.metronome);
  EXPECT_TRUE(*metronome.metronome);
  const UiActions faster = click("tempo.up");
  ASSERT_TRUE(faster.tempoPercent);
  EXPECT_DOUBLE_EQ(*faster.tempoPercent, 105.0);
  const UiActions ahead = click("seek.ahead");
  ASSERT_TRUE(ahead.seekBy);
  EXPECT_DOUBLE_EQ(*ahead.seekBy, 2.0);
  EXPECT_TRUE(state.fingerNumbers);
  click("view.fingers");
  EXPECT_FALSE(state.fingerNumbers);
  settle();
  EXPECT_FALSE(state.rects.count("take.replay")) << "no summary yet: no button";
  model.summary.available = true;
  model.summary.barAccuracy = {1.0f, 0.5f, NAN, 0.0f};
  model.summary.timing = {0, 1, 4, 9, 3, 1};
  EXPECT_TRUE(click("take.replay").replayTake);
  EXPECT_TRUE(state.rects.count("take.strip"));
  EXPECT_TRUE(state.rects.count("take.timing"));
}

// --- the file dialog -----------------------------------------------------------------------------
class FileDialog : public PracticeUi {
 protected:
  void SetUp() override {
    PracticeUi::SetUp();
    dir_ = fs::temp_directory_path() / ("kenban_ui_files_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "zeta");
    fs::create_directories(dir_ / "Alpha");
    fs::create_directories(dir_ / ".cache");
    for (const char* f : {"h.mxl", "a.mid", "B.MIDI", "c.kar", "d.smf", "e.txt", "f.musicxml", "G.XML",
                          "i.rmi", "skip.wav", "skip.pdf", "noext", ".hidden.mid", "hand.toml"}) {
      std::ofstream(dir_ / f) << "x";
    }
    std::ofstream(dir_ / "Alpha" / "inner.mid") << "x";
  }
  void TearDown() override {
    fs::remove_all(dir_);
    PracticeUi::TearDown();
  }
  fs::path dir_;
};

TEST_F(FileDialog, ListsFoldersFirstThenTheKindsReadSorted) {
  FileList list;
  ASSERT_FALSE(list.open(dir_));
  std::vector<std::string> names;
  for (const FileEntry& e : list.entries()) names.push_back(e.name);
  const std::vector<std::string> expected = {"..",    "Alpha/", "zeta/",      "a.mid", "B.MIDI",
                                             "c.kar", "d.smf",  "e.txt", "f.musicxml", "G.XML", "h.mxl",
                                             "i.rmi"};
  EXPECT_EQ(names, expected);
  EXPECT_TRUE(list.entries()[0].parent);
  EXPECT_EQ(list.entries()[0].path, dir_.parent_path());
  EXPECT_TRUE(list.entries()[1].directory);
  EXPECT_FALSE(list.entries()[3].directory);
  ASSERT_FALSE(list.enter(list.entries()[1]));
  EXPECT_EQ(list.directory(), dir_ / "Alpha");
  ASSERT_EQ(list.entries().size(), 2u);
  EXPECT_EQ(list.entries()[1].name, "inner.mid");
  ASSERT_FALSE(list.enter(list.entries()[0]));
  EXPECT_EQ(list.directory(), dir_);
  EXPECT_TRUE(list.enter(list.entries()[3]).has_value()) << "a file is not a folder";
  FileList hands(FileFilter::HandFile);
  ASSERT_FALSE(hands.open(dir_));
  ASSERT_EQ(hands.entries().size(), 4u);
  EXPECT_EQ(hands.entries()[3].name, "hand.toml");
}

TEST_F(FileDialog, AnUnreadableFolderIsAMessage) {
  FileList list;
  ASSERT_FALSE(list.open(dir_));
  const std::size_t before = list.entries().size();
  const auto missing = list.open(dir_ / "no such folder");
  ASSERT_TRUE(missing.has_value());
  EXPECT_NE(missing->find("no such folder"), std::string::npos) << *missing;
  EXPECT_EQ(list.error(), *missing);
  EXPECT_EQ(list.entries().size(), before) << "the listing stays";
  EXPECT_EQ(list.directory(), dir_);
  EXPECT_TRUE(list.open(dir_ / "a.mid").has_value()) << "a file";
  // Without read permission (root reads any folder, so this part needs another user).
  if (::geteuid() != 0) {
    fs::permissions(dir_ / "zeta", fs::perms::none);
    EXPECT_TRUE(list.open(dir_ / "zeta").has_value());
    fs::permissions(dir_ / "zeta", fs::perms::owner_all);
  }
}

TEST_F(FileDialog, AClickOnAFileOpensIt) {
  toPractice();
  model.browseFrom = dir_.string();
  click("piece.open");
  ASSERT_TRUE(state.fileDialog);
  settle();
  EXPECT_TRUE(state.rects.count("file:.."));
  EXPECT_FALSE(state.rects.count("file:skip.wav"));
  click("file:Alpha/");
  EXPECT_TRUE(state.fileDialog) << "a folder is entered, the dialog stays";
  EXPECT_EQ(state.files.directory(), dir_ / "Alpha");
  const UiActions a = click("file:inner.mid");
  ASSERT_TRUE(a.openPiece);
  EXPECT_EQ(fs::path(*a.openPiece), dir_ / "Alpha" / "inner.mid");
  EXPECT_FALSE(state.fileDialog);
  // Opened again: where it was left; Esc closes it.
  click("piece.open");
  EXPECT_EQ(state.files.directory(), dir_ / "Alpha");
  press(kEscape);
  EXPECT_FALSE(state.fileDialog);
  EXPECT_EQ(state.screen, Screen::Practice);
  // A hand file: only .toml files.
  state.files.open(dir_);
  click("hand.file");
  settle();
  EXPECT_TRUE(state.rects.count("file:hand.toml"));
  EXPECT_FALSE(state.rects.count("file:a.mid"));
  const UiActions hand = click("file:hand.toml");
  ASSERT_TRUE(hand.handFile);
  EXPECT_EQ(fs::path(*hand.handFile), dir_ / "hand.toml");
}

TEST_F(FileDialog, RecentFilesDedupeOrderLimitAndSurviveSaving) {
  RecentFiles r;
  for (int i = 0; i < 12; ++i) r.add("/music/piece" + std::to_string(i) + ".mid");
  ASSERT_EQ(r.paths().size(), RecentFiles::kMax);
  EXPECT_EQ(r.paths().front(), "/music/piece11.mid");
  EXPECT_EQ(r.paths().back(), "/music/piece2.mid");
  r.add("/music/piece5.mid");
  EXPECT_EQ(r.paths().front(), "/music/piece5.mid");
  EXPECT_EQ(r.paths().size(), RecentFiles::kMax);
  EXPECT_EQ(std::count(r.paths().begin(), r.paths().end(), "/music/piece5.mid"), 1);
  const fs::path file = dir_ / "config" / "recent.txt";
  ASSERT_FALSE(r.save(file));
  EXPECT_FALSE(fs::exists(fs::path(file.string() + ".tmp")));
  RecentFiles back;
  ASSERT_FALSE(back.load(file));
  EXPECT_EQ(back.paths(), r.paths());
  // A missing file is an empty list; a garbled one keeps what can be paths.
  EXPECT_FALSE(back.load(dir_ / "none.txt"));
  EXPECT_TRUE(back.paths().empty());
  {
    std::ofstream g(dir_ / "garbled.txt", std::ios::binary);
    g << "\x01\x02\xff\xfe binary\n\n/ok/one.mid\r\n/ok/one.mid\n" << std::string(10000, 'x') << "\n";
    g.write("\0\0\0", 3);
    g << "\n/ok/two.mid";
  }
  ASSERT_FALSE(back.load(dir_ / "garbled.txt"));
  EXPECT_EQ(back.paths(), (std::vector<std::string>{"/ok/one.mid", "/ok/two.mid"}));
  ASSERT_FALSE(back.load(dir_ / "a.mid"));  // any file at all: no failure
}

TEST_F(FileDialog, ARecentFileIsTwoClicks) {
  toPractice();
  model.recentFiles = {"/music/b.mid", "/music/a.mid"};
  EXPECT_FALSE(click("piece.recent").any()) << "the list opens";
  const UiActions a = click("recent.1");
  ASSERT_TRUE(a.openPiece);
  EXPECT_EQ(*a.openPiece, "/music/a.mid");
}

// --- robustness ----------------------------------------------------------------------------------
TEST_F(PracticeUi, AnyModelIsDrawnAndErrorsCanBeDismissed) {
  model.live.accuracy = NAN;
  model.live.rightAccuracy = INFINITY;
  model.tempoPercent = NAN;
  model.positionSec = NAN;
  model.connectedInput = 7;  // out of range
  model.handPreset = 9;
  model.loadProgress = NAN;
  model.lookAheadSec = NAN;
  model.loopA = NAN;
  model.summary.available = true;
  model.summary.meanAbsMs = NAN;
  model.summary.timing = {NAN, 1, -3};
  model.summary.barAccuracy.assign(500, NAN);
  model.errors = {"MIDI device lost: Piano", "cannot read /x.mid: no such file"};
  settle();
  state.help = true;
  state.fileDialog = true;
  settle();
  toPractice();
  const UiActions a = click("error.1");
  ASSERT_TRUE(a.dismissError);
  EXPECT_EQ(*a.dismissError, 1);
  model.errors.clear();
  settle();
  EXPECT_FALSE(state.rects.count("error.0"));
  EXPECT_FALSE(press(kUp).tempoPercent) << "no shortcuts but Esc and help while the dialog is open";
  state.fileDialog = false;
  const UiActions up = press(kUp);
  ASSERT_TRUE(up.tempoPercent);
  EXPECT_TRUE(std::isfinite(*up.tempoPercent));
}

TEST_F(PracticeUi, AtTheUsualSizeEveryPanelFits) {
  model.inputs = {"Piano"};
  model.recentFiles.assign(RecentFiles::kMax, "/music/a rather long name of a piece.mid");
  model.handPresets = {"adult-medium"};
  model.summary.available = true;
  model.summary.barAccuracy.assign(120, 0.8f);
  model.summary.timing.assign(20, 2.0f);
  model.summary.takeFile = "/takes/take.mid";
  toPractice();
  for (const char* id : {"view.now", "take.replay", "seek.start", "hand.lookahead"}) {
    ASSERT_TRUE(state.rects.count(id)) << id;
    EXPECT_LT(state.rects.at(id).y1, 720.0f) << id << " is below the screen";
  }
  EXPECT_LT(state.rects.at("hand.lookahead").x1, state.rects.at("take.strip").x0) << "the columns do not overlap";
}

// The piece's file name stands on one line, whole; its folder goes below it.
TEST_F(PracticeUi, ThePieceIsNamedByItsFileWithItsFolderBelow) {
  model.pieceName = "/work/shared/corpus/scores/piano-midi.de/a rather long name of a prelude.mid";
  toPractice();
  ASSERT_TRUE(state.rects.count("piece.name"));
  ASSERT_TRUE(state.rects.count("piece.folder"));
  const auto& name = state.rects.at("piece.name");
  const auto& folder = state.rects.at("piece.folder");
  EXPECT_LT(name.y1 - name.y0, 1.5f * ImGui::GetTextLineHeight()) << "the name is broken across lines";
  EXPECT_GE(folder.y0, name.y1 - 0.5f) << "the folder is below the name";
  model.pieceName = "prelude.mid";
  state.rects.clear();
  settle();
  EXPECT_TRUE(state.rects.count("piece.name"));
  EXPECT_FALSE(state.rects.count("piece.folder")) << "no folder to show";
}

TEST_F(PracticeUi, SizesFollowTheScale) {
  settle();
  const float w1 = state.rects.at("start.Follow").x1 - state.rects.at("start.Follow").x0;
  model.dpiScale = 1.5f;
  settle();
  const float w2 = state.rects.at("start.Follow").x1 - state.rects.at("start.Follow").x0;
  EXPECT_NEAR(w2 / w1, 1.5f, 0.01f);
  // At 1280x720 the five starts fit on the screen.
  for (const StartMode m : {StartMode::Practice, StartMode::Demo}) {
    model.dpiScale = 1.0f;
    settle();
    EXPECT_LT(state.rects.at(std::string("start.") + startModeName(m)).y1, 720.0f);
  }
}

}  // namespace
}  // namespace kenban::ui
