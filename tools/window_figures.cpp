// kenban_window_figures: the window's figures, measured in the process that draws it (under the
// X server of $DISPLAY, else a private Xvfb).
//   kenban_window_figures frames [SECONDS]   frame time in the busiest scene: two hands, 88 keys,
//                                            300 and more notes ahead, the UI open, 1280x720, each
//                                            frame finished (glFinish) so that its time is all of it
//   kenban_window_figures latency [SECONDS]  input to pixels: a performance replayed in real time
//                                            (each note stamped as the keyboard callback stamps
//                                            it), from the stamp to the end of the frame that
//                                            first shows its key lit
// Both print the median and p99, and a baseline from the same process: a frame that only clears
// and swaps the same window.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/window_cmd.h"
#include "render/gl/gl.h"
#include "render/gl/gl_context.h"
#include "xvfb_server.h"

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

// The baseline: the same size of window, cleared and swapped, finished each frame.
std::vector<double> baselineFrames(int frames) {
  std::string error;
  std::unique_ptr<kenban::render::GlContext> ctx = kenban::render::GlContext::createWindow(1280, 720, "baseline", true, error);
  std::vector<double> ms;
  if (!ctx) return ms;
  for (int i = 0; i < frames; ++i) {
    const auto t = std::chrono::steady_clock::now();
    glfwPollEvents();
    glViewport(0, 0, 1280, 720);
    glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glFinish();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    ctx->swapBuffers();
  }
  return ms;
}

std::string corpus() {
  const char* c = std::getenv("KENBAN_CORPUS");
  return c && *c ? c : KENBAN_CORPUS_DEFAULT;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what != "frames" && what != "latency") {
    std::fprintf(stderr, "usage: kenban_window_figures frames|latency [SECONDS]\n");
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 20.0;
  kenban::test::XvfbServer x;
  std::string error;
  if (!x.start(error)) {
    std::fprintf(stderr, "kenban_window_figures: %s\n", error.c_str());
    return 1;
  }
  // The piece: Mozart's sonata K. 331 (both hands, dense), replayed from a performance of it.
  const std::filesystem::path dir = std::filesystem::path(corpus()) / "performances/asap/Mozart/Piano_Sonatas/11-3";
  kenban::app::WindowArgs a;
  std::error_code ec;
  if (std::filesystem::is_directory(dir, ec)) {
    a.piece = (dir / "midi_score.mid").string();
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".mid" && e.path().filename() != "midi_score.mid") {
        a.replay = e.path().string();
        break;
      }
    }
  }
  if (a.replay.empty()) a.replay = a.piece;  // without the corpus: the default piece played as written
  a.quitAfterSec = seconds;
  std::vector<double> work, interval, latency;
  std::vector<int> calls, bars;
  kenban::app::WindowHooks hooks;
  hooks.finishEachFrame = what == "frames";
  if (what == "frames") {
    // 300 and more notes ahead, all of them in the bar field the camera frames (480 mm).
    hooks.barHorizonSec = 30.0f;
    hooks.barMmPerSec = 480.0f / hooks.barHorizonSec;
  }
  hooks.onFrame = [&](const kenban::app::FrameReport& r) {
    work.push_back(r.workMs);
    interval.push_back(r.intervalMs);
    calls.push_back(r.drawCalls);
    bars.push_back(r.bars);
    latency.insert(latency.end(), r.inputToPixelsMs.begin(), r.inputToPixelsMs.end());
  };
  std::printf("piece: %s\nreplay: %s\ndisplay: %s\n", a.piece.empty() ? "(default)" : a.piece.c_str(),
              a.replay.empty() ? "(the piece)" : a.replay.c_str(), x.display().c_str());
  const int rc = kenban::app::runWindow(a, hooks);
  if (rc != 0 || work.size() < 10) {
    std::fprintf(stderr, "kenban_window_figures: the window did not run (%d)\n", rc);
    return 1;
  }
  // The first second is the piece being planned and the first frames' shader compiles.
  const std::size_t skip = std::min(work.size() / 4, static_cast<std::size_t>(60));
  work.erase(work.begin(), work.begin() + static_cast<long>(skip));
  interval.erase(interval.begin(), interval.begin() + static_cast<long>(skip));
  std::vector<double> bl = baselineFrames(300);
  const int maxCalls = *std::max_element(calls.begin() + static_cast<long>(skip), calls.end());
  std::vector<double> barsD(bars.begin() + static_cast<long>(skip), bars.end());
  std::printf("frames: %zu measured (first %zu left out); bars ahead: median %.0f, min %.0f; draw calls: max %d\n",
              work.size(), skip, quantile(barsD, 0.5), quantile(barsD, 0.0), maxCalls);
  std::printf("frame work (start to finished drawing): median %.2f ms, p99 %.2f ms\n", quantile(work, 0.5),
              quantile(work, 0.99));
  std::printf("frame interval: median %.2f ms, p99 %.2f ms\n", quantile(interval, 0.5), quantile(interval, 0.99));
  std::printf("baseline (clear and swap, finished): median %.2f ms, p99 %.2f ms\n", quantile(bl, 0.5), quantile(bl, 0.99));
  if (what == "latency") {
    std::printf("input to pixels: %zu notes, median %.2f ms, p99 %.2f ms, max %.2f ms (limit: interval %.2f + 2 = %.2f ms)\n",
                latency.size(), quantile(latency, 0.5), quantile(latency, 0.99), quantile(latency, 1.0),
                quantile(interval, 0.5), quantile(interval, 0.5) + 2.0);
  }
  return 0;
}
