// `kenban render`: the window's picture, frame by frame, with no display: PNG frames into a folder,
// or a video through ffmpeg (with the piece's sound rendered by fluidsynth on request). The
// performance (a replayed file, by default the piece itself played as written) goes through the
// same companion, session and scene as in the window, on a clock that steps one frame at a time.
#pragma once
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace kenban::app {

struct RenderArgs {
  std::string piece;      // empty: the embedded default
  std::string replay;     // empty: the piece itself, played as written
  std::string out;        // a folder for PNG frames (must not exist, or be empty)
  std::string video;      // OUT.mp4 (instead of --out)
  bool audio = false;     // --video only
  std::optional<double> fromSec, toSec;  // performance seconds; default the whole replay
  double fps = 30.0;
  std::string size = "1280x720";
  std::string camera = "player";  // player, top, side
  std::string mode = "follow";    // follow, play-along, wait
  std::string hand;               // a preset or a file
  std::string keyboard;           // 88 (default), 76, 61 or a file
  bool quiet = false;
};

CLI::App* addRenderCommand(CLI::App& app, RenderArgs& a);
// Throws InputError on bad arguments (exit status 2, nothing written). 0 when written, 1 when
// the drawing or the encoder failed (nothing left behind either).
int runRender(const RenderArgs& a);

}  // namespace kenban::app
