// The kenban executable's pictures, run as a user runs them: the window (`kenban --screenshot FILE
// --at SEC`, under a private Xvfb) and `kenban render` (offscreen, PNG frames or an H.264 video).
// What a frame shows (the Demo lights correct keys green, the Start screen lights none), that a
// screenshot is the same on every run, and that bad input gets exit status 2, a message naming the
// option, and leaves nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "test_support.h"
#include "xvfb_server.h"

#if defined(KENBAN_HAVE_RENDER)
#include "render/gl/image.h"
#include "render/gl/scene_renderer.h"
#endif

namespace kenban {
namespace {

namespace fs = std::filesystem;

#if !defined(KENBAN_HAVE_RENDER)

TEST(WindowCli, NeedsTheRenderer) { GTEST_SKIP() << "built without the renderer (KENBAN_WITH_RENDER off)"; }

#else

using CliRun = test::ShellResult;  // stdout and stderr together

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
std::string quote(const fs::path& p) { return quote(p.string()); }

// A fresh folder per test, with the user's folders (journal, recent files) inside it, apart from
// the outputs: `dir` holds what the test writes and reads, `home` the XDG folders.
struct Sandbox {
  fs::path root, dir, home;
  Sandbox() {
    root = fs::temp_directory_path() / ("kenban-wcli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
    dir = root / "work";
    home = root / "home";
    fs::create_directories(dir);
    fs::create_directories(home / "data");
    fs::create_directories(home / "config");
  }
  ~Sandbox() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  CliRun run(const std::string& args) const {
    const std::string cmd = "XDG_DATA_HOME=" + quote(home / "data") + " XDG_CONFIG_HOME=" + quote(home / "config") +
                            " " + quote(test::binaryDir() / "kenban") + " " + args + " 2>&1";
    return test::runShell(cmd);
  }
};

// The names in a folder, sorted.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += x + " ";
  return s;
}

fs::path bwv846Mid() { return fs::path(KENBAN_BINARY_DIR "/generated/bwv846.mid"); }

std::optional<render::Image> readPng(const fs::path& p) {
  std::string error;
  std::optional<render::Image> img = render::readPng(p, error);
  if (!img) ADD_FAILURE() << p << ": " << error;
  return img;
}

// Pixels of a lit "correct" key: green well above red and blue. colours::kCorrect is (0.18, 0.80,
// 0.30); lit and shaded it stays green-dominant by a wide margin, which nothing else in the
// picture is (white and black keys, the grey UI, skin, the blue and orange bars).
bool correctGreen(const std::uint8_t* px) {
  const int r = px[0], g = px[1], b = px[2];
  return g > r + 60 && g > b + 60;
}

// Green-dominant pixels in the lower half of the image (where the keyboard is).
int greenPixelsInLowerHalf(const render::Image& img) {
  int n = 0;
  for (int y = img.height / 2; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) n += correctGreen(img.at(x, y));
  }
  return n;
}

// kCorrect itself passes the test above (else the test would be measuring something else).
TEST(WindowCli, TheCorrectColourIsWhatTheGreenTestLooksFor) {
  const glm::vec3 c = render::colours::kCorrect;
  const std::uint8_t px[4] = {static_cast<std::uint8_t>(c.r * 255.0f + 0.5f), static_cast<std::uint8_t>(c.g * 255.0f + 0.5f),
                              static_cast<std::uint8_t>(c.b * 255.0f + 0.5f), 255};
  EXPECT_TRUE(correctGreen(px));
  for (const glm::vec3& other : {render::colours::kWhiteKey, render::colours::kBlackKey, render::colours::kPlanTint,
                                 render::colours::kRightBar, render::colours::kLeftBar, render::colours::kSkin,
                                 render::colours::kBackground, render::colours::kWrong, render::colours::kTiming}) {
    const std::uint8_t o[4] = {static_cast<std::uint8_t>(other.r * 255.0f + 0.5f),
                               static_cast<std::uint8_t>(other.g * 255.0f + 0.5f),
                               static_cast<std::uint8_t>(other.b * 255.0f + 0.5f), 255};
    EXPECT_FALSE(correctGreen(o)) << other.r << " " << other.g << " " << other.b;
  }
}

// A private X server for the test (or the display already set); skips the test without one.
#define KENBAN_REQUIRE_DISPLAY(xvfb)                                                            \
  test::XvfbServer xvfb;                                                                        \
  {                                                                                             \
    std::string xvfbError_;                                                                     \
    if (!xvfb.start(xvfbError_)) GTEST_SKIP() << "no X display for the window: " << xvfbError_; \
  }

std::string demoShot(const fs::path& png, const std::string& size, double at = 3.0) {
  return "--replay " + quote(bwv846Mid()) + " --screenshot " + quote(png) + " --at " + std::to_string(at) + " --size " +
         size;
}

// Runs the window with `args`, which write a screenshot to `png`, and reads it back into `img`:
// the run succeeds and the image has the size asked for. Call with ASSERT_NO_FATAL_FAILURE.
void shoot(Sandbox& box, const std::string& args, const fs::path& png, int w, int h, render::Image& img,
           std::string* out = nullptr) {
  CliRun r = box.run(args);
  ASSERT_EQ(r.status, 0) << r.out;
  if (out) *out = r.out;
  std::optional<render::Image> read = readPng(png);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->width, w);
  EXPECT_EQ(read->height, h);
  img = std::move(*read);
}

// A command line refused as bad input: what it ran, the option its message must name, and the
// problem it must say.
struct BadInput {
  std::string args, option, problem;
};

// The run exits with status 2 and a message that names the option and the problem, not an
// internal error.
void expectRefused(Sandbox& box, const BadInput& c) {
  CliRun r = box.run(c.args);
  EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
  EXPECT_NE(r.out.find(c.option), std::string::npos) << c.args << "\n" << r.out;
  EXPECT_NE(r.out.find(c.problem), std::string::npos) << c.args << "\n" << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
}

// --- the window ----------------------------------------------------------------------------------

TEST(WindowCli, DemoScreenshotLightsCorrectKeysGreenAndTheStartScreenNone) {
  KENBAN_REQUIRE_DISPLAY(xvfb);
  Sandbox box;
  const fs::path demo = box.dir / "demo.png", start = box.dir / "start.png";
  render::Image d, st;
  std::string out;
  ASSERT_NO_FATAL_FAILURE(shoot(box, demoShot(demo, "1280x720"), demo, 1280, 720, d, &out));
  EXPECT_NE(out.find("screenshot"), std::string::npos) << out;
  const int demoGreen = greenPixelsInLowerHalf(d);
  EXPECT_GE(demoGreen, 200) << "the Demo at 3 s should show keys lit as correct";

  ASSERT_NO_FATAL_FAILURE(shoot(box, "--screenshot " + quote(start) + " --at 0.5 --size 1280x720", start, 1280, 720, st));
  EXPECT_EQ(greenPixelsInLowerHalf(st), 0) << "nothing is played on the Start screen";
  // The two screens are different pictures, not two blank frames.
  EXPECT_GT(render::differingShare(d, st, 8), 0.05);
}

// The frame is read back at the framebuffer's size, which must be the size asked for (and the
// scene laid out for it): a smaller 4:3 window.
TEST(WindowCli, ScreenshotHasTheSizeAskedFor) {
  KENBAN_REQUIRE_DISPLAY(xvfb);
  Sandbox box;
  const fs::path png = box.dir / "small.png";
  render::Image img;
  ASSERT_NO_FATAL_FAILURE(shoot(box, demoShot(png, "800x600") + " --hidden", png, 800, 600, img));
  EXPECT_GE(greenPixelsInLowerHalf(img), 40) << "the keyboard is drawn at this size too";
  EXPECT_EQ(listing(box.dir), std::vector<std::string>{"small.png"});
}

TEST(WindowCli, DemoScreenshotIsTheSameOnEveryRun) {
  KENBAN_REQUIRE_DISPLAY(xvfb);
  Sandbox box;
  const fs::path a = box.dir / "a.png", b = box.dir / "b.png";
  CliRun ra = box.run(demoShot(a, "1280x720"));
  ASSERT_EQ(ra.status, 0) << ra.out;
  CliRun rb = box.run(demoShot(b, "1280x720"));
  ASSERT_EQ(rb.status, 0) << rb.out;
  std::optional<render::Image> ia = readPng(a), ib = readPng(b);
  ASSERT_TRUE(ia && ib);
  const double share = render::differingShare(*ia, *ib, 8);
  const fs::path diff = fs::temp_directory_path() / "kenban-wcli-screenshot-diff.png";
  EXPECT_LT(share, 0.005) << "two runs of the same Demo screenshot differ in " << share * 100
                          << " % of the pixels (the differences: " << diff.string() << ")";
  if (share >= 0.005) (void)render::writePng(diff, render::diffImage(*ia, *ib, 8));
}

// A display without OpenGL 3.3 (Mesa told to offer 2.1): the window says so, in a window, and
// the program ends with status 1 and the reason on the terminal.
TEST(WindowCli, WithoutOpenGl33AWindowSaysSo) {
  KENBAN_REQUIRE_DISPLAY(xvfb);
  Sandbox box;
  const fs::path png = box.dir / "nogl.png";
  CliRun r = box.run("--screenshot " + quote(png) + " --hidden --size 800x600");
  ASSERT_EQ(r.status, 0) << r.out;  // with 3.3 the usual window
  fs::remove(png);
  CliRun n = test::runShell("MESA_GL_VERSION_OVERRIDE=2.1 XDG_DATA_HOME=" + quote(box.home / "data") +
                            " XDG_CONFIG_HOME=" + quote(box.home / "config") + " " +
                            quote(test::binaryDir() / "kenban") + " --screenshot " + quote(png) +
                            " --hidden --size 800x600 2>&1");
  EXPECT_EQ(n.status, 1) << n.out;
  EXPECT_NE(n.out.find("OpenGL 3.3 is not available"), std::string::npos) << n.out;
  std::optional<render::Image> img = readPng(png);
  ASSERT_TRUE(img) << "the message window's picture";
  // The message box is drawn in the middle: many pixels there are not the plain background.
  int drawn = 0;
  const std::uint8_t* bg = img->at(5, 5);
  for (int y = img->height / 3; y < 2 * img->height / 3; ++y) {
    for (int x = img->width / 4; x < 3 * img->width / 4; ++x) {
      const std::uint8_t* p = img->at(x, y);
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 30) ++drawn;
    }
  }
  EXPECT_GT(drawn, 2000);
}

TEST(WindowCli, BadInputGetsStatus2AndWritesNothing) {
  KENBAN_REQUIRE_DISPLAY(xvfb);  // so that a wrongly accepted run would draw and write its file
  Sandbox box;
  const fs::path png = box.dir / "x.png";
  const std::string shot = " --screenshot " + quote(png) + " --at 0.1";
  const BadInput cases[] = {
      {"--size 10x10" + shot, "--size", "10x10"},
      {"--size abc" + shot, "--size", "abc"},
      {"--mode nonsense" + shot, "--mode", "nonsense"},
      {"--replay /nonexistent.mid" + shot, "--replay", "/nonexistent.mid"},
      {"--screenshot /nonexistent-dir/x.png --at 0.1", "--screenshot", "does not exist"},
      {"--screenshot " + quote(png) + " --at -1", "--at", "-1"},
  };
  for (const BadInput& c : cases) {
    expectRefused(box, c);
    EXPECT_FALSE(fs::exists(png)) << c.args;
    EXPECT_TRUE(listing(box.dir).empty()) << c.args << ": " << joined(listing(box.dir));
    std::error_code ec;
    fs::remove_all(png, ec);
  }
  EXPECT_FALSE(fs::exists("/nonexistent-dir"));
}

// --- kenban render -------------------------------------------------------------------------------

// A piece that is no MIDI file (here a MusicXML score) is played as written when no replay is given.
TEST(RenderCli, AMusicXmlPieceIsPlayedAsWritten) {
  KENBAN_REQUIRE_CORPUS(corpus);
  Sandbox box;
  const fs::path out = box.dir / "frames";
  const fs::path score = corpus / "performances/asap/Bach/Prelude/bwv_846/xml_score.musicxml";
  CliRun r = box.run("render --piece " + quote(score) + " --out " + quote(out) + " --from 1 --to 1.5 --fps 10 --size 160x90");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("kenban render: 5 frames"), std::string::npos) << r.out;
  EXPECT_EQ(listing(out).size(), 5u);
}

TEST(RenderCli, FramesIntoAFolderOnePngPerFrameAndTheCameraChangesThem) {
  Sandbox box;
  const fs::path player = box.dir / "player", top = box.dir / "top";
  const std::string common = " --from 2 --to 3 --fps 10 --size 320x180";
  CliRun r = box.run("render --out " + quote(player) + common);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("kenban render: 10 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(player.string()), std::string::npos) << r.out;
  std::vector<std::string> expected;
  for (int k = 0; k < 10; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    expected.push_back(name);
  }
  EXPECT_EQ(listing(player), expected);
  for (const std::string& name : expected) {
    std::optional<render::Image> img = readPng(player / name);
    ASSERT_TRUE(img) << name;
    EXPECT_EQ(img->width, 320) << name;
    EXPECT_EQ(img->height, 180) << name;
  }
  // Nothing left beside the folder (the .partial folder it was written into is renamed).
  EXPECT_EQ(listing(box.dir), std::vector<std::string>{"player"});

  CliRun t = box.run("render --out " + quote(top) + common + " --camera top");
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_EQ(listing(top), expected);
  EXPECT_EQ(listing(box.dir), (std::vector<std::string>{"player", "top"}));
  std::optional<render::Image> p5 = readPng(player / expected[5]), t5 = readPng(top / expected[5]);
  std::optional<render::Image> p0 = readPng(player / expected[0]), p9 = readPng(player / expected[9]);
  ASSERT_TRUE(p5 && t5 && p0 && p9);
  EXPECT_GT(render::differingShare(*p5, *t5, 8), 0.05) << "the top camera should show another view";
  // The performance moves: the first and the last frame of the second are not the same picture.
  EXPECT_GT(render::differingShare(*p0, *p9, 8), 0.0);
}

TEST(RenderCli, VideoWithSoundHasAnH264AndAnAacStreamAndNoTemporaryFiles) {
  Sandbox box;
  const fs::path mp4 = box.dir / "out.mp4";
  CliRun r = box.run("render --video " + quote(mp4) + " --to 2 --fps 10 --size 320x180 --audio");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("kenban render: 20 frames"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::is_regular_file(mp4));
  EXPECT_GT(fs::file_size(mp4), 1000u);
  CliRun probe = test::runShell("ffprobe -v error -show_entries stream=codec_name -of csv=p=0 " + quote(mp4) + " 2>&1");
  ASSERT_EQ(probe.status, 0) << probe.out;
  std::set<std::string> codecs;
  {
    std::string line;
    for (char ch : probe.out + "\n") {
      if (ch == '\n' || ch == '\r') {
        if (!line.empty()) codecs.insert(line);
        line.clear();
      } else {
        line += ch;
      }
    }
  }
  EXPECT_EQ(codecs, (std::set<std::string>{"aac", "h264"})) << probe.out;
  CliRun frames = test::runShell("ffprobe -v error -select_streams v:0 -show_entries stream=width,height,nb_frames -of "
                                 "csv=p=0 " + quote(mp4) + " 2>&1");
  ASSERT_EQ(frames.status, 0) << frames.out;
  EXPECT_EQ(frames.out.substr(0, frames.out.find_last_not_of("\r\n") + 1), "320,180,20") << frames.out;
  // The sound (a .wav), the default piece's MIDI for fluidsynth and the partial video are gone.
  EXPECT_EQ(listing(box.dir), std::vector<std::string>{"out.mp4"});
}

TEST(RenderCli, BadInputGetsStatus2AndWritesNothing) {
  Sandbox box;
  const fs::path notMidi = box.dir / "notes.mid";
  std::ofstream(notMidi) << "this is not a MIDI file\n";
  const fs::path full = box.dir / "full";
  fs::create_directories(full);
  std::ofstream(full / "keep.txt") << "keep me\n";
  const fs::path frames = box.dir / "frames", mp4 = box.dir / "v.mp4";
  const std::string out = " --out " + quote(frames), video = " --video " + quote(mp4);
  const BadInput cases[] = {
      {"render --to 1", "--out", "--video"},
      {"render --to 1" + out + video, "--out", "--video"},
      {"render --to 1 --audio" + out, "--audio", "--video"},
      {"render --to 1 --size 65x33" + video, "--size", "65x33"},  // under 64x64
      {"render --to 1 --size 322x181" + video, "--size", "even"},  // odd, for a video
      {"render --fps 0" + out, "--fps 0", "between"},
      {"render --to 1 --from 2" + out, "--to", "--from"},
      {"render --from 500" + out, "--from", "ends at"},  // past the end of the performance
      {"render --to 1 --out " + quote(full), "--out", "not empty"},
      {"render --to 1 --out " + quote(box.dir / "missing" / "frames"), "--out", "does not exist"},
      {"render --to 1 --replay " + quote(notMidi) + out, "--replay", notMidi.string()},
  };
  const std::vector<std::string> before = listing(box.dir);
  for (const BadInput& c : cases) {
    expectRefused(box, c);
    EXPECT_EQ(listing(box.dir), before) << c.args << ": " << joined(listing(box.dir));
    EXPECT_EQ(listing(full), std::vector<std::string>{"keep.txt"}) << c.args;
    EXPECT_EQ(test::readText(full / "keep.txt"), "keep me\n") << c.args;
  }
  EXPECT_FALSE(fs::exists(box.dir / "missing"));
}

#endif  // KENBAN_HAVE_RENDER

}  // namespace
}  // namespace kenban
