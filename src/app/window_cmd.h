// The window: `kenban` with no command. Two 3D hands play the plan ahead of the player over a 3D
// keyboard, with the practice screen's panels around them (render/). The loop runs on the main
// thread: poll the window's events, drain the MIDI input into the take, advance the session, take
// its snapshot, draw and swap; loading and planning run on a worker, and nothing in a frame waits
// on MIDI or a file.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace kenban::app {

struct WindowArgs {
  std::string piece;        // empty: the embedded default
  std::string replay;       // a file played in as if live (the Demo); starts at once
  std::string mode;         // wait, follow, play-along, free: starts at once in that mode
  double speed = 1.0;       // of the replay
  std::string hands = "both";
  std::string screenshot;   // FILE.png: save the frame at --at seconds, then exit
  double atSec = 2.0;
  std::string size = "1280x720";
  std::string camera = "player";  // player, top, side
  std::string hand;         // a preset or a file
  std::string keyboard;     // 88 (default), 76, 61 or a file
  std::string input;        // MIDI input: number, name or part of a name; default the last used
  std::string api = "default";
  std::string sound;        // a MIDI output for the metronome and the other hand's part
  bool hidden = false;      // no window on screen (an offscreen-sized hidden window; tests)
  double quitAfterSec = 0;  // > 0: close after this many seconds (tests and measurements)
};

// What a measurement run learns from each frame (tools/window_figures.cpp).
struct FrameReport {
  double workMs = 0.0;        // from the frame's start to the end of its drawing (glFinish), less
                              // the wait for the frame to be due before its late drain
  double intervalMs = 0.0;    // since the previous frame's end
  int drawCalls = 0;
  int bars = 0;               // note bars in the scene
  std::vector<double> inputToPixelsMs;  // notes first shown lit in this frame: stamp to frame end
};
struct WindowHooks {
  std::function<void(const FrameReport&)> onFrame;
  bool finishEachFrame = false;  // glFinish before the swap, so that workMs is the whole frame
  float barHorizonSec = 0.0f;    // > 0: bars this far ahead (a busier scene) ...
  float barMmPerSec = 0.0f;      // ... at this scale (> 0)
};

void addWindowOptions(CLI::App& app, WindowArgs& a);
// Runs the window until it is closed (or --screenshot / quitAfterSec). Throws InputError on bad
// arguments (exit status 2); 1 when no window can be opened (no display, no OpenGL 3.3).
int runWindow(const WindowArgs& a, const WindowHooks& hooks = {});

}  // namespace kenban::app
