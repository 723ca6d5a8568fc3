// The scene model against real sessions fed with simulated performances: the bars ahead, their
// continuity frame to frame at 60 fps, the keys the planned hand presses (from the motion), the
// lights of the judgements, and the hands (now and guide) as the motion's own frames.
// Sections: helpers, bars, continuity, planned presses, lights, hands, a corpus piece.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "hand/kinematics.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "render/model/scene_model.h"
#include "session/session.h"
#include "test_support.h"

namespace kenban::render {
namespace {

using follow::FollowMode;
using session::NoteReport;
using session::Session;
using session::SessionInput;
using session::SessionSettings;
using session::SessionSnapshot;
using session::Verdict;

// --- helpers -------------------------------------------------------------------------------------
constexpr std::int64_t kOriginNs = 1'000'000'000'000;  // an arbitrary steady-clock time
constexpr double kFrameSec = 1.0 / 60.0;

std::int64_t ns(double sec) { return kOriginNs + static_cast<std::int64_t>(std::llround(sec * 1e9)); }

SessionInput noteEvent(double sec, bool on, int pitch) {
  SessionInput in;
  in.timeNs = ns(sec);
  in.status = on ? 0x90 : 0x80;
  in.data1 = static_cast<std::uint8_t>(pitch);
  in.data2 = static_cast<std::uint8_t>(on ? 70 : 0);
  return in;
}

// Two hands: a right-hand scale in quavers at 120 bpm and a left hand in crotchets beneath it,
// with a held note so that a sounding bar spans several others.
Piece twoHands() {
  Piece p;
  const std::vector<int> up = {60, 62, 64, 65, 67, 69, 71, 72, 74, 76, 77, 79, 77, 76, 74, 72};
  for (std::size_t i = 0; i < up.size(); ++i) {
    Note n;
    n.onsetSec = 0.5 + 0.25 * static_cast<double>(i);
    n.offsetSec = n.onsetSec + 0.22;
    n.pitch = up[i];
    n.hand = Hand::Right;
    p.notes.push_back(n);
  }
  const std::vector<int> low = {48, 52, 55, 53};
  for (std::size_t i = 0; i < low.size(); ++i) {
    Note n;
    n.onsetSec = 0.5 + 1.0 * static_cast<double>(i);
    n.offsetSec = n.onsetSec + (i == 0 ? 1.9 : 0.9);
    n.pitch = low[i];
    n.hand = Hand::Left;
    p.notes.push_back(n);
  }
  std::stable_sort(p.notes.begin(), p.notes.end(),
                   [](const Note& a, const Note& b) { return a.onsetSec < b.onsetSec; });
  return p;
}

SessionSettings playAlong() {
  SessionSettings s;
  s.follow.mode = FollowMode::PlayAlong;
  return s;
}

// The performance time at which the play-along timeline reaches score time `pos` (tempo 100 %),
// measured on a probe session so that the session under test sees no extra snapshot.
struct Timeline {
  double offset = 0.0;  // pos = perf + offset
  double perfAt(double pos) const { return pos - offset; }
};
Timeline timelineOf(const Piece& piece, SessionSettings settings) {
  settings.planMotion = false;
  Session probe(piece, settings, Keyboard(), defaultHandModel());
  probe.start(ns(0.0));
  const double p = probe.snapshot(ns(10.0)).positionSec;
  return {p - 10.0};
}

// Every note-on and note-off of a faithful performance, in time order (releases first).
struct Ev {
  double perfSec;
  bool on;
  int pitch;
};
std::vector<Ev> faithful(const Piece& piece, const Timeline& tl) {
  std::vector<Ev> ev;
  for (const Note& n : piece.notes) {
    ev.push_back({tl.perfAt(n.onsetSec), true, n.pitch});
    ev.push_back({tl.perfAt(n.offsetSec), false, n.pitch});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Ev& a, const Ev& b) {
    return a.perfSec != b.perfSec ? a.perfSec < b.perfSec : (!a.on && b.on);
  });
  return ev;
}

// The notes a scene must show at `pos` (score modes): begun before the horizon, not yet ended.
std::set<int> dueBars(const Piece& piece, double pos, double horizon) {
  std::set<int> out;
  for (std::size_t i = 0; i < piece.notes.size(); ++i) {
    const Note& n = piece.notes[i];
    if (n.onsetSec < pos + horizon && n.offsetSec > pos) out.insert(static_cast<int>(i));
  }
  return out;
}

const KeyState& keyOf(const Scene& s, int pitch) {
  return s.keys.at(static_cast<std::size_t>(pitch - s.lowestPitch));
}

// --- bars ----------------------------------------------------------------------------------------
TEST(SceneBars, TheNotesInTheHorizonWithTheirPlannedFingers) {
  const Piece piece = twoHands();
  SessionSettings settings = playAlong();
  settings.follow.hands = follow::HandsToPlay::Right;
  const Timeline tl = timelineOf(piece, settings);
  Session s(piece, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;
  o.barHorizonSec = 1.5f;
  const double pos = 1.3;  // the left hand's first note sounds; the scale is under way
  const SessionSnapshot snap = s.snapshot(ns(tl.perfAt(pos)));
  ASSERT_NEAR(snap.positionSec, pos, 1e-6);
  const Scene scene = model.build(snap, s, o);

  const std::set<int> due = dueBars(piece, pos, o.barHorizonSec);
  ASSERT_EQ(scene.bars.size(), due.size());
  int planned = 0;
  for (const NoteBar& b : scene.bars) {
    ASSERT_TRUE(due.count(b.note)) << "note " << b.note << " is outside the horizon";
    const Note& n = piece.notes[static_cast<std::size_t>(b.note)];
    EXPECT_EQ(b.pitch, n.pitch);
    EXPECT_NEAR(b.onsetInSec, n.onsetSec - pos, 1e-5);
    EXPECT_NEAR(b.durationSec, n.offsetSec - n.onsetSec, 1e-5);
    EXPECT_EQ(b.hand, n.hand);
    EXPECT_EQ(b.finger, s.fingers()[static_cast<std::size_t>(b.note)]) << b.note;
    EXPECT_EQ(b.expected, n.hand == Hand::Right) << "only the right hand is practised";
    planned += b.finger != 0;
  }
  EXPECT_GT(planned, 0) << "the fingers ahead are planned";
  // The held bass note sounds: it is shown with a negative onset.
  EXPECT_TRUE(std::any_of(scene.bars.begin(), scene.bars.end(),
                          [](const NoteBar& b) { return b.pitch == 48 && b.onsetInSec < 0; }));
  EXPECT_EQ(scene.barHorizonSec, o.barHorizonSec);
  EXPECT_EQ(scene.keys.size(), 88u);
}

TEST(SceneBars, FreePlayShowsNothingAhead) {
  SessionSettings settings;
  settings.follow.mode = FollowMode::FreePlay;
  Session s(std::nullopt, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  s.feed(noteEvent(0.5, true, 60));
  s.feed(noteEvent(0.8, false, 60));
  s.feed(noteEvent(1.0, true, 64));  // held
  SceneModel model(Keyboard(), defaultHandModel());
  const Scene scene = model.build(s.snapshot(ns(1.2)), s, SceneOptions{});
  ASSERT_EQ(scene.bars.size(), 1u) << "only the held note; the released one has ended";
  EXPECT_EQ(scene.bars[0].pitch, 64);
  EXPECT_LE(scene.bars[0].onsetInSec, 0.0f);
  EXPECT_NEAR(scene.bars[0].onsetInSec, -0.2f, 1e-4f) << "the timeline is the clock";
  EXPECT_FALSE(scene.hands[0][0].visible || scene.hands[0][1].visible) << "no guide in free play";
}

// --- continuity ----------------------------------------------------------------------------------
// A faithful performance at 60 fps: each note's bar is there from the frame it enters the horizon
// to the frame it ends, and moves by exactly the timeline's step; the hands move smoothly through
// the motion window's re-plans.
TEST(SceneContinuity, NoGapsAndNoPopsAt60Fps) {
  const Piece piece = twoHands();
  const SessionSettings settings = playAlong();
  const Timeline tl = timelineOf(piece, settings);
  Session s(piece, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;
  o.barHorizonSec = 2.0f;
  const std::vector<Ev> events = faithful(piece, tl);
  std::size_t next = 0;
  std::map<int, float> lastOnsetIn;  // per note shown in the previous frame
  double lastPos = 0.0;
  bool first = true;
  glm::dvec3 lastWrist{0.0};
  bool haveWrist = false;
  double maxWristStepMm = 0.0, maxStepAt = 0.0, maxJumpMm = 0.0, maxJumpAt = 0.0;
  int compared = 0;
  MotionSnapshot lastMotion;
  int frames = 0, seams = 0;
  double lastPlannedFrom = -1.0;
  const double endPerf = tl.perfAt(piece.notes.back().offsetSec) + 0.5;
  for (double t = 0.0; t < endPerf; t += kFrameSec) {
    for (; next < events.size() && events[next].perfSec <= t; ++next) {
      s.feed(noteEvent(events[next].perfSec, events[next].on, events[next].pitch));
      model.playerKey(events[next].pitch, events[next].on, events[next].perfSec);
    }
    for (const NoteReport& r : s.takeReports()) model.report(r);
    const SessionSnapshot snap = s.snapshot(ns(t));
    const Scene scene = model.build(snap, s, o);
    ++frames;
    if (s.motion() && s.motion()->plannedFromSec() != lastPlannedFrom) {
      ++seams;
      lastPlannedFrom = s.motion()->plannedFromSec();
    }
    std::map<int, float> shown;
    for (const NoteBar& b : scene.bars) {
      EXPECT_FALSE(shown.count(b.note)) << "note " << b.note << " shown twice";
      shown[b.note] = b.onsetInSec;
    }
    for (const int i : dueBars(piece, snap.positionSec, o.barHorizonSec))
      EXPECT_TRUE(shown.count(i)) << "note " << i << " missing at position " << snap.positionSec;
    if (!first) {
      const double step = snap.positionSec - lastPos;
      for (const auto& [note, onsetIn] : shown) {
        const auto it = lastOnsetIn.find(note);
        if (it == lastOnsetIn.end()) continue;
        EXPECT_NEAR(it->second - onsetIn, step, 1e-4) << "note " << note << " jumped at " << t;
      }
    }
    const HandDraw& now = scene.hands[1][0];
    // A pop: what is shown differs from what the previous frame's plan held for the same grid frame.
    const int shownFrame = nearestFrame(snap.motion, snap.positionSec);
    if (now.visible && shownFrame >= 0 && lastMotion.rightUsed) {
      const double shownAt = snap.motion.frameTimes[static_cast<std::size_t>(shownFrame)];
      const int before = nearestFrame(lastMotion, shownAt);
      if (std::abs(lastMotion.frameTimes[static_cast<std::size_t>(before)] - shownAt) < 1e-9) {
        const HandPose was = HandPose::fromParams(lastMotion.right[static_cast<std::size_t>(before)]);
        const double jump = glm::length(was.rootMm - now.geometry.wristMm);
        ++compared;
        if (jump > maxJumpMm) {
          maxJumpMm = jump;
          maxJumpAt = snap.positionSec;
        }
      }
    }
    lastMotion = snap.motion;
    if (now.visible) {
      const double step = haveWrist ? glm::length(now.geometry.wristMm - lastWrist) : 0.0;
      if (step > maxWristStepMm) {
        maxWristStepMm = step;
        maxStepAt = snap.positionSec;
      }
      lastWrist = now.geometry.wristMm;
      haveWrist = true;
    } else {
      haveWrist = false;
    }
    lastOnsetIn = std::move(shown);
    lastPos = snap.positionSec;
    first = false;
  }
  EXPECT_GT(frames, 200);
  EXPECT_GT(seams, 5) << "the motion window was planned again as the timeline moved";
  // The hand shown never leaves the path the plan already showed for that moment (the window's
  // blend); its own speed (a thumb passing under moves it fast) is the plan's.
  EXPECT_GT(compared, frames / 2);
  EXPECT_LT(maxJumpMm, 1.0) << "at position " << maxJumpAt << " (largest step " << maxWristStepMm
                            << " mm at " << maxStepAt << ")";
}

// --- planned presses -----------------------------------------------------------------------------
TEST(ScenePlannedPresses, TheKeysTheMotionPressesAndNoOthers) {
  const Piece piece = twoHands();
  const SessionSettings settings = playAlong();
  const Timeline tl = timelineOf(piece, settings);
  Session s(piece, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  SceneModel model(Keyboard(), defaultHandModel());
  const Keyboard kb;
  const double fps = settings.motion.fps;
  int pressed = 0, checked = 0;
  std::vector<std::string> notPressed;
  for (std::size_t i = 0; i < piece.notes.size(); ++i) {
    const Note& n = piece.notes[i];
    const double pos = n.onsetSec + 1.0 / fps;
    const SessionSnapshot snap = s.snapshot(ns(tl.perfAt(pos)));
    const Scene scene = model.build(snap, s, SceneOptions{});
    ++checked;
    if (keyOf(scene, n.pitch).planDownMm >= 0.5 * kb.key(n.pitch).travelMm) ++pressed;
    else notPressed.push_back(std::to_string(n.pitch) + "@" + std::to_string(n.onsetSec));
    // No key pressed that no note sounds on.
    std::set<int> sounding;
    for (const Note& m : piece.notes)
      if (m.onsetSec <= pos + 0.05 && m.offsetSec >= pos - 0.05) sounding.insert(m.pitch);
    for (const KeyState& k : scene.keys) {
      if (sounding.count(k.pitch)) continue;
      EXPECT_LT(k.planDownMm, 0.5f * static_cast<float>(kb.key(k.pitch).travelMm))
          << "key " << k.pitch << " pressed at " << pos << " with no note on it";
    }
    EXPECT_EQ(keyOf(scene, 100).planDownMm, 0.0f) << "far from both hands";
  }
  EXPECT_EQ(pressed, checked) << "not pressed at their onset: " << ::testing::PrintToString(notPressed);
}

TEST(ScenePlannedPresses, NoMotionNoPresses) {
  SceneModel model(Keyboard(), defaultHandModel());
  const Scene scene = model.build(SessionSnapshot{}, Piece{}, {}, SceneOptions{});
  for (const KeyState& k : scene.keys) EXPECT_EQ(k.planDownMm, 0.0f);
  for (const auto& kind : scene.hands)
    for (const HandDraw& h : kind) EXPECT_FALSE(h.visible);
  EXPECT_TRUE(scene.bars.empty());
}

// --- lights --------------------------------------------------------------------------------------
SessionSnapshot at(double nowSec) {
  SessionSnapshot s;
  s.nowSec = nowSec;
  return s;
}

NoteReport reportOf(Verdict v, double t, int pitch, double errorMs = 0.0) {
  NoteReport r;
  r.verdict = v;
  r.timeSec = t;
  r.pitch = pitch;
  r.errorMs = errorMs;
  r.timed = errorMs != 0.0;
  return r;
}

TEST(SceneLights, CorrectHoldsThenFades) {
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;  // hold 0.5, fade 0.3
  model.report(reportOf(Verdict::Correct, 1.0, 60));
  const auto light = [&](double now) { return keyOf(model.build(at(now), {}, {}, o), 60); };
  EXPECT_EQ(light(1.1).light, KeyLight::Correct);
  EXPECT_FLOAT_EQ(light(1.1).lightAlpha, 1.0f);
  EXPECT_EQ(light(1.65).light, KeyLight::Correct);
  EXPECT_NEAR(light(1.65).lightAlpha, 0.5f, 0.01f);
  EXPECT_GT(light(1.6).lightAlpha, light(1.7).lightAlpha) << "fading";
  EXPECT_EQ(light(1.81).light, KeyLight::None);
  EXPECT_EQ(light(1.81).lightAlpha, 0.0f);
  EXPECT_EQ(keyOf(model.build(at(1.1), {}, {}, o), 62).light, KeyLight::None) << "only its key";
  model.clear();
  EXPECT_EQ(light(1.1).light, KeyLight::None);
}

TEST(SceneLights, LateShowsItsMillisecondsForAWhile) {
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;  // errorShowSec 1.0
  model.report(reportOf(Verdict::Late, 2.0, 64, 35.0));
  model.report(reportOf(Verdict::Early, 2.0, 67, -20.0));
  const Scene early = model.build(at(2.3), {}, {}, o);
  EXPECT_EQ(keyOf(early, 64).light, KeyLight::Timing);
  EXPECT_TRUE(keyOf(early, 64).showError);
  EXPECT_FLOAT_EQ(keyOf(early, 64).errorMs, 35.0f);
  std::set<std::string> texts;
  for (const Label3d& l : early.labels) texts.insert(l.text);
  EXPECT_TRUE(texts.count("+35 ms")) << ::testing::PrintToString(texts);
  EXPECT_TRUE(texts.count("-20 ms")) << ::testing::PrintToString(texts);
  const Label3d& label = *std::find_if(early.labels.begin(), early.labels.end(),
                                       [](const Label3d& l) { return l.text == "+35 ms"; });
  EXPECT_NEAR(label.xMm, Keyboard().key(64).lateralMm, 1e-3) << "above its key";
  // The light has faded (0.8 s) but the ms is still shown until 1 s.
  const Scene later = model.build(at(2.9), {}, {}, o);
  EXPECT_TRUE(keyOf(later, 64).showError);
  EXPECT_EQ(later.labels.size(), 2u);
  const Scene gone = model.build(at(3.05), {}, {}, o);
  EXPECT_FALSE(keyOf(gone, 64).showError);
  EXPECT_TRUE(gone.labels.empty());
}

TEST(SceneLights, MissedFlashesThenGoesOut) {
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;  // missedFlashSec 0.8 at 4 Hz
  model.report(reportOf(Verdict::Missed, 5.0, 72));
  const auto key = [&](double now) { return keyOf(model.build(at(now), {}, {}, o), 72); };
  EXPECT_EQ(key(5.0).light, KeyLight::Missed);
  EXPECT_EQ(key(5.125).light, KeyLight::Missed);
  EXPECT_GT(std::abs(key(5.0).lightAlpha - key(5.125).lightAlpha), 0.5f) << "it flashes";
  EXPECT_EQ(key(5.81).light, KeyLight::None);
}

TEST(SceneLights, WrongAndExtraAreRedAndPlayedKeysAreDown) {
  SceneModel model(Keyboard(), defaultHandModel());
  model.report(reportOf(Verdict::Wrong, 1.0, 61));
  model.report(reportOf(Verdict::Extra, 1.0, 63));
  model.report(reportOf(Verdict::Played, 1.0, 65));
  model.playerKey(61, true, 1.0);
  model.playerKey(200, true, 1.0);  // off the keyboard: ignored
  const Scene s = model.build(at(1.1), {}, {}, SceneOptions{});
  EXPECT_EQ(keyOf(s, 61).light, KeyLight::Wrong);
  EXPECT_EQ(keyOf(s, 63).light, KeyLight::Wrong);
  EXPECT_EQ(keyOf(s, 65).light, KeyLight::None) << "free play judges nothing";
  EXPECT_TRUE(keyOf(s, 61).playerDown);
  EXPECT_FALSE(keyOf(s, 63).playerDown);
  model.playerKey(61, false, 1.2);
  EXPECT_FALSE(keyOf(model.build(at(1.2), {}, {}, SceneOptions{}), 61).playerDown);
}

TEST(SceneLights, ASessionsWrongNoteLightsItsKey) {
  const Piece piece = twoHands();
  SessionSettings settings = playAlong();
  settings.planMotion = false;
  const Timeline tl = timelineOf(piece, settings);
  Session s(piece, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  SceneModel model(Keyboard(), defaultHandModel());
  const double t = tl.perfAt(0.5);
  s.feed(noteEvent(t, true, 60));   // right
  s.feed(noteEvent(t, true, 49));   // the left hand's 48, a semitone off
  bool any = false;
  for (const NoteReport& r : s.takeReports()) {
    model.report(r);
    any = true;
  }
  ASSERT_TRUE(any);
  const Scene scene = model.build(s.snapshot(ns(t + 0.1)), s, SceneOptions{});
  EXPECT_EQ(keyOf(scene, 60).light, KeyLight::Correct);
  EXPECT_EQ(keyOf(scene, 49).light, KeyLight::Wrong);
}

// --- hands ---------------------------------------------------------------------------------------
TEST(SceneHands, NowAndGuideAreTheMotionsFrames) {
  const Piece piece = twoHands();
  const SessionSettings settings = playAlong();
  const Timeline tl = timelineOf(piece, settings);
  Session s(piece, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;
  o.guideLeadSec = 0.4;
  const SessionSnapshot snap = s.snapshot(ns(tl.perfAt(1.0)));
  ASSERT_TRUE(snap.motion.rightUsed && snap.motion.leftUsed);
  ASSERT_FALSE(snap.motion.frameTimes.empty());
  const Scene scene = model.build(snap, s, o);
  const auto frameAt = [&](double t) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < snap.motion.frameTimes.size(); ++i)
      if (std::abs(snap.motion.frameTimes[i] - t) < std::abs(snap.motion.frameTimes[best] - t)) best = i;
    return best;
  };
  const auto expectSame = [](const HandGeometry& a, const HandGeometry& b, const char* what) {
    EXPECT_EQ(a.wristMm, b.wristMm) << what;
    for (int f = 0; f < kFingers; ++f) {
      EXPECT_EQ(a.fingers[f].padMm, b.fingers[f].padMm) << what << " finger " << f;
      for (int j = 0; j < 4; ++j) EXPECT_EQ(a.fingers[f].jointMm[j], b.fingers[f].jointMm[j]) << what;
    }
  };
  for (int side = 0; side < 2; ++side) {
    const Hand h = side == 0 ? Hand::Right : Hand::Left;
    const auto& frames = side == 0 ? snap.motion.right : snap.motion.left;
    const HandDraw& guide = scene.hands[0][side];
    const HandDraw& now = scene.hands[1][side];
    ASSERT_TRUE(guide.visible && now.visible);
    EXPECT_EQ(guide.side, h);
    EXPECT_LT(guide.alpha, 0.6f);
    EXPECT_EQ(now.alpha, 1.0f);
    const std::size_t g = frameAt(snap.positionSec + o.guideLeadSec), n = frameAt(snap.positionSec);
    EXPECT_NEAR(snap.motion.frameTimes[g] - snap.positionSec, o.guideLeadSec, 0.5 / snap.motion.fps);
    expectSame(guide.geometry, forwardKinematics(defaultHandModel(), h, HandPose::fromParams(frames[g])), "guide");
    expectSame(now.geometry, forwardKinematics(defaultHandModel(), h, HandPose::fromParams(frames[n])), "now");
  }
  EXPECT_NE(scene.hands[0][0].geometry.wristMm, scene.hands[1][0].geometry.wristMm) << "the scale moves on";
  // A lead past the frames planned: the last frame.
  o.guideLeadSec = 60.0;
  const Scene far = model.build(snap, s, o);
  expectSame(far.hands[0][0].geometry,
             forwardKinematics(defaultHandModel(), Hand::Right, HandPose::fromParams(snap.motion.right.back())),
             "last frame");
  // Switched off.
  o.showGuide = false;
  o.showNowHand = false;
  const Scene none = model.build(snap, s, o);
  for (const auto& kind : none.hands)
    for (const HandDraw& h : kind) EXPECT_FALSE(h.visible);
}

TEST(SceneHands, OnlyTheHandsTheMotionUses) {
  Piece piece;
  for (int i = 0; i < 8; ++i) {
    Note n;
    n.onsetSec = 0.5 + 0.5 * i;
    n.offsetSec = n.onsetSec + 0.4;
    n.pitch = 60 + 2 * (i % 4);
    n.hand = Hand::Right;
    piece.notes.push_back(n);
  }
  const SessionSettings settings = playAlong();
  Session s(piece, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  SceneModel model(Keyboard(), defaultHandModel());
  const Scene scene = model.build(s.snapshot(ns(0.7)), s, SceneOptions{});
  EXPECT_TRUE(scene.hands[1][0].visible);
  EXPECT_FALSE(scene.hands[1][1].visible) << "no left-hand notes";
  EXPECT_FALSE(scene.hands[0][1].visible);
}

// --- a corpus piece ------------------------------------------------------------------------------
// A real score (hundreds of notes, any order of note lengths): the bars found by the index are
// exactly those a scan of every note finds, at positions all through the piece.
TEST(SceneCorpus, TheIndexFindsWhatAScanFinds) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto path = corpus / "performances/asap/Chopin/Etudes_op_10/3/midi_score.mid";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  auto smf = midi::readSmfFile(path);
  ASSERT_TRUE(smf.ok()) << smf.error().toString();
  Piece piece = midi::smfToPiece(*smf);
  assignHands(piece);
  ASSERT_GT(piece.notes.size(), 300u);
  std::reverse(piece.notes.begin(), piece.notes.end());  // the model may not rely on the order
  std::vector<int> fingers(piece.notes.size());
  for (std::size_t i = 0; i < fingers.size(); ++i) fingers[i] = 1 + static_cast<int>(i % 5);
  SceneModel model(Keyboard(), defaultHandModel());
  SceneOptions o;
  const double end = std::max_element(piece.notes.begin(), piece.notes.end(), [](const Note& a, const Note& b) {
                       return a.offsetSec < b.offsetSec;
                     })->offsetSec;
  int positions = 0;
  for (double pos = -1.0; pos < end + 1.0; pos += 0.37, ++positions) {
    SessionSnapshot snap;
    snap.positionSec = pos;
    const Scene scene = model.build(snap, piece, fingers, o);
    std::set<int> shown;
    for (const NoteBar& b : scene.bars) {
      shown.insert(b.note);
      EXPECT_EQ(b.finger, fingers[static_cast<std::size_t>(b.note)]);
    }
    ASSERT_EQ(shown, dueBars(piece, pos, o.barHorizonSec)) << "at " << pos;
  }
  EXPECT_GT(positions, 100);
}

}  // namespace
}  // namespace kenban::render
