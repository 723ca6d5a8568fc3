// `kenban render` (see render_cmd.h). Sections: checking the arguments, the sound, the encoder,
// the frames.
#include "app/render_cmd.h"

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "app/app.h"
#include "app/common.h"
#include "app/companion.h"
#include "midi_io/smf.h"
#include "render/gl/offscreen.h"
#include "render/model/scene_model.h"

namespace kenban::app {

namespace fs = std::filesystem;

namespace {

// --- checking the arguments ---------------------------------------------------------------------
struct Checked {
  int width = 1280, height = 720;
  render::CameraPreset camera = render::CameraPreset::Player;
  follow::FollowMode mode = follow::FollowMode::Follow;
  std::optional<LoadedPiece> piece;
  std::shared_ptr<const midi::SmfFile> replay;
  std::string replayName;
  fs::path out, video;
  std::string soundfont;
};

// A program on the PATH, or empty.
std::string findProgram(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return {};
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

Checked check(const RenderArgs& a) {
  Checked c;
  if (a.out.empty() == a.video.empty()) throw InputError("render: give either --out DIR (PNG frames) or --video OUT.mp4");
  if (a.audio && a.video.empty()) throw InputError("--audio needs --video OUT.mp4");
  {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(a.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 64 ||
        h < 64 || w > 7680 || h > 4320) {
      throw InputError("--size " + a.size + ": give WIDTHxHEIGHT in pixels, from 64x64 to 7680x4320");
    }
    if (!a.video.empty() && (w % 2 || h % 2)) throw InputError("--size " + a.size + ": a video needs an even width and height");
    c.width = w;
    c.height = h;
  }
  if (!(std::isfinite(a.fps) && a.fps >= 1.0 && a.fps <= 240.0)) throw InputError("--fps " + num("%g", a.fps) + ": must be between 1 and 240");
  if (a.fromSec && !(std::isfinite(*a.fromSec) && *a.fromSec >= 0.0)) throw InputError("--from " + num("%g", *a.fromSec) + ": must be 0 seconds or more");
  if (a.toSec && !(std::isfinite(*a.toSec) && *a.toSec > a.fromSec.value_or(0.0) && *a.toSec <= 86400.0)) {
    throw InputError("--to " + num("%g", *a.toSec) + ": must be after --from (" + num("%g", a.fromSec.value_or(0.0)) + " s)");
  }
  if (a.camera == "player") c.camera = render::CameraPreset::Player;
  else if (a.camera == "top") c.camera = render::CameraPreset::Top;
  else if (a.camera == "side") c.camera = render::CameraPreset::Side;
  else throw InputError("--camera " + a.camera + ": must be player, top or side");
  if (a.mode == "follow") c.mode = follow::FollowMode::Follow;
  else if (a.mode == "play-along") c.mode = follow::FollowMode::PlayAlong;
  else if (a.mode == "wait") c.mode = follow::FollowMode::Wait;
  else throw InputError("--mode " + a.mode + ": must be follow, play-along or wait");
  if (!a.out.empty()) {
    c.out = a.out;
    std::error_code ec;
    if (fs::exists(c.out, ec)) {
      if (!fs::is_directory(c.out, ec)) throw InputError("--out " + a.out + ": is a file, not a folder");
      if (!fs::is_empty(c.out, ec)) throw InputError("--out " + a.out + ": the folder is not empty");
    }
    fs::path parent = fs::absolute(c.out).parent_path();
    if (!fs::is_directory(parent, ec)) throw InputError("--out " + a.out + ": the folder " + parent.string() + " does not exist");
    if (::access(parent.c_str(), W_OK) != 0) throw InputError("--out " + a.out + ": cannot write in " + parent.string());
  } else {
    c.video = a.video;
    std::error_code ec;
    if (fs::is_directory(c.video, ec)) throw InputError("--video " + a.video + ": is a folder, not a file");
    fs::path parent = fs::absolute(c.video).parent_path();
    if (!fs::is_directory(parent, ec)) throw InputError("--video " + a.video + ": the folder " + parent.string() + " does not exist");
    if (::access(parent.c_str(), W_OK) != 0) throw InputError("--video " + a.video + ": cannot write in " + parent.string());
    if (findProgram("ffmpeg").empty()) throw InputError("--video needs ffmpeg, which is not installed (apt-get install ffmpeg)");
    if (a.audio) {
      if (findProgram("fluidsynth").empty()) throw InputError("--audio needs fluidsynth, which is not installed (apt-get install fluidsynth)");
      for (const char* sf : {"/usr/share/sounds/sf2/TimGM6mb.sf2", "/usr/share/sounds/sf2/default-GM.sf2",
                             "/usr/share/sounds/sf2/FluidR3_GM.sf2"}) {
        if (fs::is_regular_file(sf, ec)) {
          c.soundfont = sf;
          break;
        }
      }
      if (c.soundfont.empty()) throw InputError("--audio needs a General MIDI soundfont (apt-get install timgm6mb-soundfont)");
    }
  }
  c.piece = loadPiece(a.piece.empty() ? std::nullopt : std::optional<fs::path>(a.piece), false);
  // A piece that is not a MIDI file (MusicXML, PIG) is played as written, through the SMF writer.
  const bool pieceAsWritten = a.replay.empty() && !a.piece.empty() && c.piece->kind != "midi";
  Result<midi::SmfFile> replay =
      !a.replay.empty()   ? midi::readSmfFile(a.replay, midi::SmfMode::Lenient)
      : pieceAsWritten    ? Result<midi::SmfFile>(midi::pieceToSmf(c.piece->piece))
      : !a.piece.empty()  ? midi::readSmfFile(a.piece, midi::SmfMode::Lenient)
                          : midi::readSmf(kDefaultPieceMid());
  if (!replay) {
    if (a.replay.empty() && !a.piece.empty()) throw InputError("--piece " + replay.error().toString());
    throw InputError("--replay " + replay.error().toString());
  }
  c.replay = std::make_shared<const midi::SmfFile>(pianistsPart(replay.value()));
  c.replayName = !a.replay.empty() ? a.replay : !a.piece.empty() ? a.piece : "the default piece";
  return c;
}

// The replay's MIDI as a file for fluidsynth: the one given, else the embedded default written out.
struct TempFiles {
  std::vector<fs::path> paths;
  ~TempFiles() {
    std::error_code ec;
    for (const fs::path& p : paths) fs::remove_all(p, ec);
  }
  fs::path make(const fs::path& near, const std::string& suffix) {
    fs::path p = near;
    p += ".kenban-" + std::to_string(::getpid()) + "-" + std::to_string(paths.size()) + suffix;
    paths.push_back(p);
    return p;
  }
};

// --- the sound ------------------------------------------------------------------------------------
// Renders `midi` to a WAV file with fluidsynth; empty on success, else what went wrong.
std::string renderAudio(const Checked& c, const fs::path& midi, const fs::path& wav) {
  const std::string cmd = shellQuote(findProgram("fluidsynth")) + " -ni -q -g 0.7 -r 48000 -F " + shellQuote(wav.string()) +
                          " " + shellQuote(c.soundfont) + " " + shellQuote(midi.string()) + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::error_code ec;
  if (rc != 0 || !fs::is_regular_file(wav, ec) || fs::file_size(wav, ec) < 64) return "fluidsynth could not render the sound";
  return {};
}

}  // namespace

CLI::App* addRenderCommand(CLI::App& app, RenderArgs& a) {
  CLI::App* sub = app.add_subcommand(
      "render", "Draw the window's picture with no display: PNG frames into a folder, or a video through "
                "ffmpeg (optionally with the sound, rendered by fluidsynth)");
  sub->add_option("--piece", a.piece, "The piece (MIDI, MusicXML or PIG file); default the built-in piece (BWV 846)");
  sub->add_option("--replay", a.replay, "The performance replayed (a take or any MIDI file); default the piece as written");
  sub->add_option("--out", a.out, "Write PNG frames (frame_000000.png ...) into this folder (new or empty)");
  sub->add_option("--video", a.video, "Write an H.264 video (.mp4) through ffmpeg instead of frames");
  sub->add_flag("--audio", a.audio, "With --video: add the replay's sound (fluidsynth, a General MIDI soundfont)");
  sub->add_option("--from", a.fromSec, "Start at this many seconds into the performance; default 0");
  sub->add_option("--to", a.toSec, "End at this many seconds; default the end of the performance");
  sub->add_option("--fps", a.fps, "Frames per second; default 30");
  sub->add_option("--size", a.size, "WIDTHxHEIGHT in pixels; default 1280x720");
  sub->add_option("--camera", a.camera, "player (default), top or side");
  sub->add_option("--mode", a.mode, "How the session follows the replay: follow (default), play-along or wait");
  sub->add_option("--hand", a.hand, "Hand model: a preset or a file; default adult-medium");
  sub->add_option("--keyboard", a.keyboard, "Keyboard: a preset (88, 76, 61) or a file; default 88");
  sub->add_flag("--quiet", a.quiet, "No progress lines");
  return sub;
}

int runRender(const RenderArgs& a) {
  const Checked c = check(a);
  const HandModel hand = loadHand(a.hand);
  const Keyboard keyboard = loadKeyboard(a.keyboard);
  TempFiles temps;

  // The sound first: a failure there writes nothing.
  fs::path wav;
  if (a.audio) {
    fs::path midiForSound;
    if (!a.replay.empty()) midiForSound = a.replay;
    else if (!a.piece.empty()) midiForSound = a.piece;
    else {
      midiForSound = temps.make(fs::absolute(c.video), ".mid");
      std::span<const unsigned char> bytes = kDefaultPieceMid();
      writeFileAtomic(midiForSound, std::string(bytes.begin(), bytes.end()));
    }
    wav = temps.make(fs::absolute(c.video), ".wav");
    if (std::string e = renderAudio(c, midiForSound, wav); !e.empty()) {
      std::cerr << "kenban render: " << e << "\n";
      return kExitInternal;
    }
  }

  std::string error;
  std::unique_ptr<render::OffscreenRenderer> renderer =
      render::OffscreenRenderer::create(keyboard, hand, c.width, c.height, error);
  if (!renderer) {
    std::cerr << "kenban render: cannot draw: " << error << "\n";
    return kExitInternal;
  }

  // The performance, through the companion on a stepped clock.
  CompanionConfig cc;
  cc.keyboard = keyboard;
  cc.hand = hand;
  cc.openInput = false;
  cc.journal = false;
  cc.steppedClock = true;
  Companion companion(cc);
  companion.openPiece(a.piece.empty() ? std::nullopt : std::optional<fs::path>(a.piece));
  const std::int64_t t0 = 1'000'000'000;  // the stepped clock's origin
  while (companion.state() == CompanionState::Loading) {
    companion.frame(t0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  for (const std::string& e : companion.takeErrors()) {
    std::cerr << "kenban render: " << e << "\n";
    return kExitBadInput;
  }
  TakeSettings ts;
  ts.mode = c.mode;
  ts.replay = c.replayName;
  ts.replayData = c.replay;
  companion.start(ts, t0);
  for (const std::string& e : companion.takeErrors()) {
    std::cerr << "kenban render: " << e << "\n";
    return kExitBadInput;
  }
  const double replayEndSec = [&] {
    double end = 0.0;
    for (const midi::TimedMessage& m : midi::buildReplaySchedule(*c.replay, {})) end = std::max(end, m.offsetNs * 1e-9);
    return end + 1.0;
  }();
  const double fromSec = a.fromSec.value_or(0.0);
  const double toSec = a.toSec.value_or(replayEndSec);
  if (fromSec >= toSec) throw InputError("--from " + num("%g", fromSec) + ": the performance ends at " + num("%.1f", toSec) + " s");
  const long frames = std::max(1L, static_cast<long>(std::floor((toSec - fromSec) * a.fps + 1e-9)));

  // The encoder, or the folder the frames go to (renamed into place at the end).
  fs::path partial, videoPartial;
  FILE* pipe = nullptr;
  if (!c.out.empty()) {
    partial = temps.make(fs::absolute(c.out), ".partial");
    fs::create_directories(partial);
  } else {
    videoPartial = temps.make(fs::absolute(c.video), ".mp4");
    std::string cmd = shellQuote(findProgram("ffmpeg")) + " -y -loglevel error -f rawvideo -pix_fmt rgba -s " +
                      std::to_string(c.width) + "x" + std::to_string(c.height) + " -framerate " + num("%g", a.fps) +
                      " -i -";
    if (a.audio) cmd += " -ss " + num("%.3f", fromSec) + " -t " + num("%.3f", toSec - fromSec) + " -i " + shellQuote(wav.string());
    cmd += " -c:v libx264 -preset veryfast -crf 20 -pix_fmt yuv420p";
    if (a.audio) cmd += " -c:a aac -b:a 160k -shortest";
    cmd += " -movflags +faststart -f mp4 " + shellQuote(videoPartial.string());
    pipe = ::popen(cmd.c_str(), "w");
    if (!pipe) {
      std::cerr << "kenban render: cannot start ffmpeg\n";
      return kExitInternal;
    }
  }

  render::SceneModel model(keyboard, hand);
  render::SceneOptions options;
  render::Camera camera = render::Camera::forKeyboard(keyboard, options.barHorizonSec * options.barMmPerSec, c.camera);
  const auto started = std::chrono::steady_clock::now();
  bool failed = false;
  for (long k = 0; k < frames && !failed; ++k) {
    const double t = fromSec + static_cast<double>(k) / a.fps;
    const std::int64_t nowNs = t0 + static_cast<std::int64_t>(std::llround(t * 1e9));
    FrameEvents ev = companion.frame(nowNs);
    for (const KeyEvent& key : ev.keys) model.playerKey(key.pitch, key.down, key.perfSec);
    for (const session::NoteReport& r : ev.reports) model.report(r);
    const session::Session* s = companion.session();
    if (!s) break;
    const session::SessionSnapshot snap = companion.snapshot(nowNs);
    const render::Scene scene = model.build(snap, *s, options);
    const render::Image img = renderer->render(scene, camera);
    if (pipe) {
      if (std::fwrite(img.rgba.data(), 1, img.rgba.size(), pipe) != img.rgba.size()) failed = true;
    } else {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06ld.png", k);
      if (std::string e = render::writePng(partial / name, img); !e.empty()) {
        std::cerr << "kenban render: " << e << "\n";
        failed = true;
      }
    }
    if (!a.quiet && (k + 1) % static_cast<long>(std::max(1.0, a.fps * 10)) == 0) {
      std::cerr << "kenban render: " << (k + 1) << " of " << frames << " frames\n";
    }
  }
  if (pipe) {
    const int status = ::pclose(pipe);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) failed = true;
  }
  if (failed) {
    std::cerr << "kenban render: the frames could not be written; nothing was kept\n";
    return kExitInternal;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::error_code ec;
  fs::path result;
  std::uintmax_t bytes = 0;
  if (!c.out.empty()) {
    if (fs::exists(c.out, ec)) fs::remove(c.out, ec);  // empty (checked)
    fs::rename(partial, c.out, ec);
    if (ec) {
      std::cerr << "kenban render: cannot move the frames to " << c.out.string() << ": " << ec.message() << "\n";
      return kExitInternal;
    }
    for (const fs::directory_entry& e : fs::directory_iterator(c.out, ec)) bytes += e.file_size(ec);
    result = c.out;
  } else {
    fs::rename(videoPartial, c.video, ec);
    if (ec) {
      std::cerr << "kenban render: cannot write " << c.video.string() << ": " << ec.message() << "\n";
      return kExitInternal;
    }
    bytes = fs::file_size(c.video, ec);
    result = c.video;
  }
  std::cout << "kenban render: " << frames << " frames (" << num("%.1f", toSec - fromSec) << " s at "
            << num("%g", a.fps) << " fps, " << c.width << "x" << c.height << ") in " << num("%.1f", seconds)
            << " s, " << num("%.1f", static_cast<double>(bytes) / 1e6) << " MB: " << result.string() << "\n";
  return kExitOk;
}

}  // namespace kenban::app
