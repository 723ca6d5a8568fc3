// The GL scene drawn offscreen: the key pattern, lit keys, hands over the keys the motion
// presses, bars over their keys, framing at any size, golden images, and the draw-call budget.
// Sections: smoke, keys, hands, bars, framing, golden images, draw calls.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "motion/check.h"
#include "render_test_util.h"
#include "test_support.h"

namespace kenban::render {
namespace {

using namespace kenban::render::test;

constexpr int kW = 1280, kH = 720;

// Frames written for a person to look at: <build>/render_look.
std::filesystem::path lookDir() {
  const auto dir = kenban::test::binaryDir() / "render_look";
  std::filesystem::create_directories(dir);
  return dir;
}

// --- smoke ------------------------------------------------------------------------------------

// Writes the three presets of a scene with both hands, guide hands, bars and lit keys.
TEST(SceneRender, DrawsAFrameAndWritesIt) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const PlayedLine rh = playLine(kb, {60, 62, 64, 65, 67}, {1, 2, 3, 4, 5}, Hand::Right);
  const PlayedLine lh = playLine(kb, {48, 52, 55}, {5, 3, 1}, Hand::Left);
  Scene s = emptyScene(kb);
  s.hands[1][0] = handAt(rh.motion, Hand::Right, 1.0);
  s.hands[1][1] = handAt(lh.motion, Hand::Left, 1.0);
  s.hands[0][0] = handAt(rh.motion, Hand::Right, 1.5, 0.35f);
  keyOf(s, 64).playerDown = true;
  keyOf(s, 64).light = KeyLight::Correct;
  keyOf(s, 64).lightAlpha = 1;
  keyOf(s, 52).planDownMm = 8;
  for (int i = 0; i < 8; ++i) s.bars.push_back({60 + 2 * i, 0.3f * i, 0.4f, Hand::Right, 1 + i % 5, true});
  for (int i = 0; i < 5; ++i) s.bars.push_back({43 + 3 * i, 0.4f * i, 0.3f, Hand::Left, 5 - i, i % 2 == 0});
  const std::filesystem::path look = lookDir();
  for (CameraPreset p : {CameraPreset::Player, CameraPreset::Top, CameraPreset::Side}) {
    const Camera cam = Camera::forKeyboard(kb, s.barHorizonSec * s.barMmPerSec, p);
    const Image img = r->render(s, cam);
    ASSERT_EQ(img.width, kW);
    ASSERT_EQ(img.height, kH);
    const char* name = p == CameraPreset::Player ? "player" : p == CameraPreset::Top ? "top" : "side";
    EXPECT_EQ(writePng(look / (std::string(name) + ".png"), img), "");
  }
  std::cout << "renderer: " << r->context().renderer() << ", draw calls " << r->lastDrawCalls() << "\n";
}

// A short keyboard, so that the hands are large in the frame.
TEST(SceneRender, DrawsAShortKeyboardClose) {
  KeyboardConfig cfg;
  cfg.lowestPitch = 41;
  cfg.highestPitch = 72;
  const Keyboard kb(cfg);
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const PlayedLine rh = playLine(kb, {60, 62, 64, 65, 67}, {1, 2, 3, 4, 5}, Hand::Right);
  const PlayedLine lh = playLine(kb, {48, 52, 55}, {5, 3, 1}, Hand::Left);
  Scene s = emptyScene(kb);
  s.hands[1][0] = handAt(rh.motion, Hand::Right, 1.0);
  s.hands[1][1] = handAt(lh.motion, Hand::Left, 1.0);
  s.hands[0][0] = handAt(rh.motion, Hand::Right, 1.5, 0.35f);
  for (CameraPreset p : {CameraPreset::Player, CameraPreset::Top, CameraPreset::Side}) {
    const Camera cam = Camera::forKeyboard(kb, 100, p);
    const char* name = p == CameraPreset::Player ? "cplayer" : p == CameraPreset::Top ? "ctop" : "cside";
    EXPECT_EQ(writePng(lookDir() / (std::string(name) + ".png"), r->render(s, cam)), "");
  }
}

// --- keys -------------------------------------------------------------------------------------

// Top view: through the black keys' zone every key shows its colour at its centre, and through
// the white keys' front part every key is white.
void expectKeyPattern(const Keyboard& kb) {
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const Scene s = emptyScene(kb);
  const Camera cam = Camera::forKeyboard(kb, s.barHorizonSec * s.barMmPerSec, CameraPreset::Top);
  const Image img = r->render(s, cam);
  int checked = 0;
  for (int p = kb.lowest(); p <= kb.highest(); ++p) {
    const KeyGeometry& k = kb.key(p);
    const float backX = k.black ? static_cast<float>(k.lateralMm)
                                : static_cast<float>(k.narrowLeftMm + k.narrowRightMm) / 2;
    const glm::vec3 back = cam.project({backX, 110.0f, static_cast<float>(k.topZMm)}, kW, kH);
    const Rgb b = pixel(img, back.x, back.y);
    if (k.black) {
      EXPECT_TRUE(isDark(b)) << "pitch " << p << " at y 110: " << str(b);
    } else {
      EXPECT_TRUE(isLight(b)) << "pitch " << p << " at y 110: " << str(b);
      const glm::vec3 front = cam.project({static_cast<float>(k.lateralMm), 25.0f, 0.0f}, kW, kH);
      const Rgb f = pixel(img, front.x, front.y);
      EXPECT_TRUE(isLight(f)) << "pitch " << p << " at y 25: " << str(f);
    }
    ++checked;
  }
  EXPECT_EQ(checked, kb.highest() - kb.lowest() + 1);
  // Between two white keys' fronts there is a gap, darker than the keys.
  const KeyGeometry& c = kb.key(60);
  const glm::vec3 gap = cam.project({static_cast<float>(c.lateralMm + c.widthMm / 2), 25.0f, 0.0f}, kW, kH);
  const glm::vec3 mid = cam.project({static_cast<float>(c.lateralMm), 25.0f, 0.0f}, kW, kH);
  EXPECT_LT(luma(pixel(img, gap.x, gap.y)) + 25, luma(pixel(img, mid.x, mid.y)))
      << str(pixel(img, gap.x, gap.y)) << " vs " << str(pixel(img, mid.x, mid.y));
}

TEST(SceneRenderKeys, PatternAlongThe88KeyRow) { expectKeyPattern(Keyboard()); }

TEST(SceneRenderKeys, PatternAlongA61KeyRow) {
  KeyboardConfig cfg;
  cfg.lowestPitch = 36;
  cfg.highestPitch = 96;
  expectKeyPattern(Keyboard(cfg));
}

// A key lit by the player's note shows the light on its front; its neighbours do not.
TEST(SceneRenderKeys, APlayedKeyIsLitInItsFrame) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const Camera cam = Camera::forKeyboard(kb, 480.0f, CameraPreset::Top);
  auto frontPixel = [&](const Image& img, int pitch) {
    const glm::vec3 p = cam.project({static_cast<float>(kb.key(pitch).lateralMm), 25.0f, -10.0f}, kW, kH);
    return pixel(img, p.x, p.y);
  };
  for (KeyLight light : {KeyLight::Correct, KeyLight::Wrong}) {
    Scene s = emptyScene(kb);
    keyOf(s, 64).playerDown = true;
    keyOf(s, 64).light = light;
    keyOf(s, 64).lightAlpha = 1.0f;
    const Image img = r->render(s, cam);
    auto lit = light == KeyLight::Correct ? isGreen : isRed;
    EXPECT_TRUE(lit(frontPixel(img, 64))) << str(frontPixel(img, 64));
    for (int n : {62, 65}) {
      EXPECT_FALSE(lit(frontPixel(img, n))) << n << " " << str(frontPixel(img, n));
      EXPECT_TRUE(isLight(frontPixel(img, n))) << n << " " << str(frontPixel(img, n));
    }
  }
  // Unlit, the same key is white again.
  const Image plain = r->render(emptyScene(kb), cam);
  EXPECT_TRUE(isLight(frontPixel(plain, 64)));
}

// Late latching: a frame drawn with no key lit, then the key a note lit meanwhile repainted over
// it, shows that key lit and nothing else changed; where a hand lies over the key, the hand stays.
TEST(SceneRenderKeys, AKeyLatchedLateIsLitAndTheHandOverItStays) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const Camera cam = Camera::forKeyboard(kb, 480.0f, CameraPreset::Top);
  const PlayedLine rh = playLine(kb, {60, 62, 64, 65, 67}, {1, 2, 3, 4, 5}, Hand::Right);
  Scene drawn = emptyScene(kb);
  drawn.fingerNumbers = false;
  drawn.hands[1][0] = handAt(rh.motion, Hand::Right, rh.piece.notes[2].onsetSec);
  Scene now = drawn;
  keyOf(now, 48).light = KeyLight::Correct;  // far from the hand
  keyOf(now, 48).lightAlpha = 1.0f;
  keyOf(now, 64).light = KeyLight::Correct;  // under the middle finger, which presses it
  keyOf(now, 64).lightAlpha = 1.0f;
  const Image before = r->render(drawn, cam);
  const Image latched = r->render(drawn, cam, &now);
  const Image direct = r->render(now, cam);
  const auto frontPixel = [&](const Image& img, int pitch) {
    const glm::vec3 p = cam.project({static_cast<float>(kb.key(pitch).lateralMm), 25.0f, -10.0f}, kW, kH);
    return pixel(img, p.x, p.y);
  };
  EXPECT_FALSE(isGreen(frontPixel(before, 48)));
  EXPECT_TRUE(isGreen(frontPixel(latched, 48))) << str(frontPixel(latched, 48));
  // The pressing finger's pad is over key 64: there the hand is drawn, lit key or not.
  const glm::dvec3 pad = drawn.hands[1][0].geometry.fingers[2].padMm;
  const glm::vec3 at = cam.project(glm::vec3(pad), kW, kH);
  EXPECT_TRUE(isSkin(pixel(latched, at.x, at.y))) << str(pixel(latched, at.x, at.y));
  // Apart from the two keys, the late picture is the frame as drawn; and the keys look as a frame
  // drawn lit from the start shows them.
  EXPECT_LT(differingShare(latched, direct, 24), 0.002);
  EXPECT_GT(differingShare(latched, before, 24), 0.001);
}

// --- hands ------------------------------------------------------------------------------------

// At each note's onset, the pressing finger's pad is drawn in skin over the key the motion plays.
TEST(SceneRenderHands, TheFingertipIsOverTheKeyItPresses) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const std::vector<int> pitches = {60, 62, 64, 65, 67};
  const PlayedLine rh = playLine(kb, pitches, {1, 2, 3, 4, 5}, Hand::Right);
  const Camera cam = Camera::forKeyboard(kb, 480.0f, CameraPreset::Top);
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    const Note& n = rh.piece.notes[i];
    Scene s = emptyScene(kb);
    s.hands[1][0] = handAt(rh.motion, Hand::Right, n.onsetSec);
    keyOf(s, n.pitch).playerDown = true;
    const Image img = r->render(s, cam);
    const glm::dvec3 pad = s.hands[1][0].geometry.fingers[static_cast<std::size_t>(n.finger - 1)].padMm;
    EXPECT_EQ(keyUnder(kb, pad.x, pad.y), n.pitch) << "note " << i;
    const glm::vec3 at = cam.project(glm::vec3(pad), kW, kH);
    const Rgb c = pixel(img, at.x, at.y);
    EXPECT_TRUE(isSkin(c)) << "note " << i << " pad pixel " << str(c);
    const KeyGeometry& k = kb.key(n.pitch);
    const LateralRange range = strikableWidthAt(k, pad.y, kb.config().whiteKeyPitchMm);
    const float lo = cam.project({static_cast<float>(range.loMm), static_cast<float>(pad.y), 0.0f}, kW, kH).x;
    const float hi = cam.project({static_cast<float>(range.hiMm), static_cast<float>(pad.y), 0.0f}, kW, kH).x;
    EXPECT_GE(at.x, lo) << "note " << i;
    EXPECT_LE(at.x, hi) << "note " << i;
  }
}

// --- bars -------------------------------------------------------------------------------------

// Top view: each bar's pixels, on a row through it, lie over its key's x range and nowhere else.
TEST(SceneRenderBars, BarsLieOverTheirKeys) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  const Camera cam = Camera::forKeyboard(kb, 480.0f, CameraPreset::Top);
  const std::vector<int> pitches = {21, 60, 61, 66, 70, 95, 108};
  Scene s = emptyScene(kb);
  s.fingerNumbers = false;
  for (std::size_t i = 0; i < pitches.size(); ++i)
    s.bars.push_back({pitches[i], 0.2f + 0.5f * static_cast<float>(i), 0.35f, Hand::Right, 0, true});
  const Image img = r->render(s, cam);
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    glm::vec3 lo, hi;
    ASSERT_TRUE(r->scene().barBox(s, s.bars[i], lo, hi));
    const float y = (lo.y + hi.y) / 2;
    const glm::vec3 a = cam.project({lo.x, y, hi.z}, kW, kH), b = cam.project({hi.x, y, hi.z}, kW, kH);
    const KeyGeometry& k = kb.key(pitches[i]);
    const float keyLo = cam.project({static_cast<float>(k.lateralMm - k.widthMm / 2), y, hi.z}, kW, kH).x;
    const float keyHi = cam.project({static_cast<float>(k.lateralMm + k.widthMm / 2), y, hi.z}, kW, kH).x;
    int inside = 0, outside = 0;
    for (int x = 0; x < kW; ++x) {
      if (!isRightBar(pixel(img, static_cast<float>(x), a.y))) continue;
      (x >= keyLo - 1 && x <= keyHi + 1) ? ++inside : ++outside;
    }
    EXPECT_GT(inside, static_cast<int>((b.x - a.x) * 0.6f)) << "pitch " << pitches[i];
    EXPECT_EQ(outside, 0) << "pitch " << pitches[i];
  }
  // A bar beyond the horizon is not drawn.
  Scene far = emptyScene(kb);
  far.bars.push_back({60, 5.0f, 1.0f, Hand::Right, 0, true});
  glm::vec3 lo, hi;
  EXPECT_FALSE(r->scene().barBox(far, far.bars[0], lo, hi));
}

// --- framing ----------------------------------------------------------------------------------

TEST(SceneRenderFraming, AResizeKeepsTheKeyboardInView) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, 320, 200);
  const float width = Camera::keyboardWidthMm(kb);
  const Scene s = emptyScene(kb);
  for (auto [w, h] : {std::pair{1280, 720}, {640, 720}, {400, 800}, {1920, 400}}) {
    ASSERT_EQ(r->resize(w, h), "");
    for (CameraPreset p : {CameraPreset::Player, CameraPreset::Top, CameraPreset::Side}) {
      const Camera cam = Camera::forKeyboard(kb, 480.0f, p);
      for (float x : {0.0f, width})
        for (float y : {0.0f, 150.0f}) {
          const glm::vec3 c = cam.project({x, y, 0.0f}, w, h);
          EXPECT_TRUE(c.x >= 0 && c.y >= 0 && c.x <= static_cast<float>(w) && c.y <= static_cast<float>(h))
              << w << "x" << h << " preset " << static_cast<int>(p) << " corner " << x << "," << y;
        }
      const Image img = r->render(s, cam);
      ASSERT_EQ(img.width, w);
      ASSERT_EQ(img.height, h);
      if (std::getenv("KENBAN_RENDER_LOOK"))
        writePng(lookDir() / ("frame_" + std::to_string(w) + "x" + std::to_string(h) + "_" +
                     std::to_string(static_cast<int>(p)) + ".png"), img);
      for (int pitch : {kb.lowest(), kb.highest()}) {
        const KeyGeometry& k = kb.key(pitch);
        const glm::vec3 c = cam.project({static_cast<float>(k.lateralMm), 25.0f, 0.0f}, w, h);
        EXPECT_TRUE(isLight(pixel(img, c.x, c.y)))
            << w << "x" << h << " preset " << static_cast<int>(p) << " pitch " << pitch << " " << str(pixel(img, c.x, c.y));
      }
    }
  }
}

// --- golden images ----------------------------------------------------------------------------

Scene goldenScene(const Keyboard& kb) {
  const PlayedLine rh = playLine(kb, {60, 62, 64, 65, 67}, {1, 2, 3, 4, 5}, Hand::Right);
  const PlayedLine lh = playLine(kb, {48, 52, 55}, {5, 3, 1}, Hand::Left);
  Scene s = emptyScene(kb);
  s.positionSec = 1.0;
  s.hands[1][0] = handAt(rh.motion, Hand::Right, 1.0);
  s.hands[1][1] = handAt(lh.motion, Hand::Left, 1.0);
  s.hands[0][0] = handAt(rh.motion, Hand::Right, 1.5, 0.35f);
  s.hands[0][1] = handAt(lh.motion, Hand::Left, 1.5, 0.35f);
  keyOf(s, 62).playerDown = true;
  keyOf(s, 62).light = KeyLight::Correct;
  keyOf(s, 62).lightAlpha = 1.0f;
  keyOf(s, 52).light = KeyLight::Timing;
  keyOf(s, 52).lightAlpha = 0.8f;
  keyOf(s, 49).light = KeyLight::Wrong;
  keyOf(s, 49).lightAlpha = 1.0f;
  keyOf(s, 64).planDownMm = 6.0f;
  s.labels.push_back({static_cast<float>(kb.key(52).lateralMm), 30.0f, 10.0f, "+42 ms", 0xff40c0ffu});
  for (const Note& n : rh.piece.notes)
    s.bars.push_back({n.pitch, static_cast<float>(n.onsetSec - 1.0), static_cast<float>(n.offsetSec - n.onsetSec),
                      Hand::Right, n.finger, true});
  for (const Note& n : lh.piece.notes)
    s.bars.push_back({n.pitch, static_cast<float>(n.onsetSec - 1.0), static_cast<float>(n.offsetSec - n.onsetSec),
                      Hand::Left, n.finger, false});
  return s;
}

void expectGolden(const std::string& name, const Image& actual) {
  const auto golden = kenban::test::sourceDir() / "tests/golden/render" / (name + ".png");
  if (kenban::test::updateGolden()) {
    std::filesystem::create_directories(golden.parent_path());
    ASSERT_EQ(writePng(golden, actual), "");
    return;
  }
  std::string error;
  const auto expected = readPng(golden, error);
  ASSERT_TRUE(expected) << error << " (KENBAN_UPDATE_GOLDEN=1 writes it)";
  const double share = differingShare(actual, *expected, 24);
  if (share > 0.01) {
    const auto dir = kenban::test::binaryDir() / "render_failures";
    std::filesystem::create_directories(dir);
    const auto actualPath = dir / (name + ".actual.png"), diffPath = dir / (name + ".diff.png");
    writePng(actualPath, actual);
    writePng(diffPath, diffImage(actual, *expected, 24));
    ADD_FAILURE() << name << ": " << share * 100 << " % of the pixels differ from " << golden << "; actual "
                  << actualPath << ", differences " << diffPath;
  }
}

TEST(SceneRenderGolden, PlayerViewWithBothHands) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, 640, 360);
  const Scene s = goldenScene(kb);
  expectGolden("player", r->render(s, Camera::forKeyboard(kb, 480.0f, CameraPreset::Player)));
}

TEST(SceneRenderGolden, TopView) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, 640, 360);
  const Scene s = goldenScene(kb);
  expectGolden("top", r->render(s, Camera::forKeyboard(kb, 480.0f, CameraPreset::Top)));
}

// --- draw calls -------------------------------------------------------------------------------

TEST(SceneRenderDrawCalls, ABusySceneStaysWithinTwenty) {
  const Keyboard kb;
  KENBAN_REQUIRE_RENDERER(r, kb, kW, kH);
  Scene s = goldenScene(kb);
  for (KeyState& k : s.keys) {
    k.light = static_cast<KeyLight>(1 + k.pitch % 4);
    k.lightAlpha = 0.7f;
    k.planDownMm = (k.pitch % 3) ? 0.0f : 4.0f;
  }
  s.bars.clear();
  for (int i = 0; i < 300; ++i)
    s.bars.push_back({21 + (i * 7) % 88, 0.013f * static_cast<float>(i) - 0.5f, 0.2f, i % 2 ? Hand::Left : Hand::Right,
                      1 + i % 5, i % 3 != 0});
  for (int i = 0; i < 20; ++i) s.labels.push_back({50.0f * static_cast<float>(i), 40.0f, 12.0f, "-12 ms", 0xffffffffu});
  const Image img = r->render(s, Camera::forKeyboard(kb, 480.0f, CameraPreset::Player));
  EXPECT_LE(r->scene().lastDrawCalls(), 6);
  EXPECT_GT(r->lastDrawCalls(), r->scene().lastDrawCalls());  // the labels were drawn too
  EXPECT_LE(r->lastDrawCalls(), 20);
  EXPECT_GT(r->scene().labels(s, Camera::forKeyboard(kb, 480.0f, CameraPreset::Player), kW, kH).size(), 100u);
  writePng(lookDir() / "busy.png", img);
}

}  // namespace
}  // namespace kenban::render
