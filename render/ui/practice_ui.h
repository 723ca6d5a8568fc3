// The practice screen in Dear ImGui: plain data in (UiModel, filled by the app each frame), the
// screen's own state kept between frames (UiState), and what the user asked for this frame out
// (UiActions, carried out by the app). ImGui calls only: no backend, no GL, so the same code runs
// headless in tests. Sections: choices, the model, the actions, the state, drawing.
//
// Screens: Start (five big buttons, one per way to begin) and Practice (a top bar and the panels:
// input, piece, tempo, loop, hand, view, take; errors as a banner; a help overlay; a file dialog).
// Keyboard shortcuts (when no text field has focus): Space start/stop, L loop A / B / clear,
// Left/Right seek -/+ seekStepSec, Up/Down tempo +/- 5 %, H or F1 help, Esc back or close.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "follow/expected_score.h"
#include "render/ui/file_list.h"

namespace kenban::ui {

// --- choices -------------------------------------------------------------------------------------
enum class StartMode : std::uint8_t {
  Practice,   // wait: the timeline waits for each chord
  PlayAlong,  // the timeline runs at the set tempo
  Follow,     // the timeline follows the player
  FreePlay,   // no piece
  Demo,       // a take or a MIDI file replayed as if played (needs a file)
};
const char* startModeName(StartMode mode);  // "Practice", "Play along", "Follow", "Free play", "Demo"

enum class OtherHand : std::uint8_t { Auto, Muted };  // one hand practised: the other is played or not
// The camera presets of the scene (render/gl/camera.h): the player's view, from above, from the side.
enum class CameraPreset : std::uint8_t { Player, Top, Side };
const char* cameraPresetName(CameraPreset preset);

// What the file dialog was opened for.
enum class FilePurpose : std::uint8_t { Piece, Replay, DemoReplay, HandFile };

// --- the model -----------------------------------------------------------------------------------
struct TakeCounts {
  double accuracy = 0.0, rightAccuracy = 0.0, leftAccuracy = 0.0;  // 0..1; NaN where nothing judged
  int correct = 0, wrong = 0, missed = 0, early = 0, late = 0, extra = 0;
};

struct TakeSummary {
  bool available = false;          // a take has ended and its statistics are there
  std::vector<float> barAccuracy;  // per bar, 0..1 (NaN: no judged note in the bar)
  int firstBar = 1;                // the number of barAccuracy[0]
  std::vector<float> timing;       // histogram counts of played minus due
  float timingMinMs = -200.0f;
  float timingBinMs = 20.0f;
  double meanAbsMs = 0.0;          // NaN when nothing timed
  std::string takeFile;            // where the take was saved ("" if not)
};

struct UiModel {
  float dpiScale = 1.0f;  // sizes and fonts scale by this (times io.FontGlobalScale)
  // Input.
  std::vector<std::string> inputs;  // MIDI input names
  int connectedInput = -1;          // index into inputs, -1 when none
  std::string inputStatus;          // "connected", "device lost", ...
  double eventsPerSec = 0.0;
  long overflows = 0;               // events lost to a full queue
  // Piece.
  std::string pieceName;            // "" when none
  std::optional<float> loadProgress;  // 0..1 while a file loads
  std::vector<std::string> recentFiles;
  std::string browseFrom;           // where the file dialog opens first ("" = current folder)
  // Take.
  StartMode mode = StartMode::Follow;
  bool running = false;
  double positionSec = 0.0;         // the timeline (score seconds)
  double durationSec = 0.0;         // the piece's length
  int bar = 0;
  follow::HandsToPlay hands = follow::HandsToPlay::Both;
  OtherHand otherHand = OtherHand::Auto;
  // Tempo.
  double tempoPercent = 100.0;
  double tempoBpm = 0.0;            // the piece's beat at that tempo, 0 = unknown
  bool metronome = false;
  int leadInBeats = 0;
  // Loop (score seconds).
  std::optional<double> loopA, loopB;
  // Hand.
  std::vector<std::string> handPresets;
  int handPreset = 0;               // index into handPresets, -1 for a custom file
  std::string customHandFile;
  double lookAheadSec = 2.0;
  // Statistics.
  TakeCounts live;
  TakeSummary summary;
  // Errors to show, oldest first (device lost, a file that cannot be read, no OpenGL 3.3 ...).
  std::vector<std::string> errors;
};

// --- the actions ---------------------------------------------------------------------------------
// What the user asked for in one frame; unset fields were not asked for.
struct UiActions {
  std::optional<StartMode> start;
  bool stop = false;
  bool toggleRun = false;                  // start or stop, as now
  std::optional<std::string> openPiece;
  std::optional<std::string> openReplay;   // a take or a MIDI file to replay (with start Demo: now)
  std::optional<follow::HandsToPlay> hands;
  std::optional<OtherHand> otherHand;
  std::optional<double> tempoPercent;
  std::optional<bool> metronome;
  std::optional<int> leadInBeats;
  std::optional<double> loopSetA, loopSetB;  // score seconds
  bool loopClear = false;
  std::optional<double> seekTo;            // score seconds
  std::optional<double> seekBy;            // seconds, + ahead
  std::optional<int> handPreset;           // index into UiModel::handPresets
  std::optional<std::string> handFile;     // a custom hand file
  std::optional<double> lookAheadSec;
  bool replayTake = false;
  std::optional<int> selectInput;          // index into UiModel::inputs
  bool reconnect = false;
  std::optional<CameraPreset> camera;
  std::optional<int> dismissError;         // index into UiModel::errors
  bool quit = false;

  bool any() const;
};

// --- the state -----------------------------------------------------------------------------------
enum class Screen : std::uint8_t { Start, Practice };

struct UiRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float cx() const { return (x0 + x1) / 2; }
  float cy() const { return (y0 + y1) / 2; }
};

// The backend's key indices (io.KeysDown) of the letter and function keys, which ImGui 1.86 has no
// ImGuiKey for; the defaults are GLFW's key codes, as its backend fills io.KeysDown with them.
// Space, the arrows and Esc are read through io.KeyMap.
struct UiKeys {
  int l = 76;    // GLFW_KEY_L
  int h = 72;    // GLFW_KEY_H
  int f1 = 290;  // GLFW_KEY_F1
};

struct UiState {
  Screen screen = Screen::Start;
  bool help = false;
  // The file dialog.
  bool fileDialog = false;
  FilePurpose filePurpose = FilePurpose::Piece;
  FileList files;
  bool filesOpened = false;        // the list has been filled once
  bool fileDialogFocus = false;    // the dialog takes the focus at its next frame
  // Panels shown.
  bool showInput = true, showPiece = true, showTempo = true, showLoop = true, showHand = true,
       showView = true, showTake = true;
  int loopStep = 0;                // 0: L sets A next, 1: sets B next, 2: clears next
  // View (the app reads these each frame).
  CameraPreset camera = CameraPreset::Player;
  bool fingerNumbers = true, showGuide = true, showNowHand = true;
  double seekStepSec = 2.0;
  UiKeys keys;
  // Where the scene shows, in display coordinates: the whole display on the Start screen, beside
  // the settings column on the Practice screen (set by each drawPracticeUi).
  UiRect sceneArea;
  // The screen rectangles of the widgets named in practice_ui.cpp, as drawn in the last frame
  // (for tests, which click them).
  std::map<std::string, UiRect> rects;
};

// --- drawing -------------------------------------------------------------------------------------
// Draws the screen for this frame (between ImGui::NewFrame and ImGui::Render) and returns what the
// user asked for. Never fails on the model's content (empty lists, NaN, indices out of range).
UiActions drawPracticeUi(const UiModel& model, UiState& state);

}  // namespace kenban::ui
