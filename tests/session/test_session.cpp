// The session fed event by event with simulated times: real performances against their scores
// (committed fingers never change, they are the offline plan with an unbounded window, the motion
// shown is continuous across updates, what the session says about the take), free play on a
// scale, re-anchoring on a note out of reach, and the timeline of each mode.
// Sections: helpers, performances, free play, re-anchoring, timelines.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "fingering/hand_share.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "session/session.h"
#include "test_support.h"

namespace kenban::session {
namespace {

namespace fs = std::filesystem;
using follow::FollowMode;

// --- helpers -------------------------------------------------------------------------------------
constexpr std::int64_t kOriginNs = 1'000'000'000'000;  // an arbitrary steady-clock time

std::int64_t ns(double sec) { return kOriginNs + static_cast<std::int64_t>(std::llround(sec * 1e9)); }

struct Event {
  double timeSec = 0.0;
  bool on = true;
  int pitch = 60;
  int velocity = 64;
};

SessionInput input(const Event& e) {
  SessionInput in;
  in.timeNs = ns(e.timeSec);
  in.status = e.on ? 0x90 : 0x80;
  in.data1 = static_cast<std::uint8_t>(e.pitch);
  in.data2 = static_cast<std::uint8_t>(e.on ? e.velocity : 0);
  return in;
}

std::vector<Event> eventsOf(const Piece& perf) {
  std::vector<Event> ev;
  for (const Note& n : perf.notes) {
    ev.push_back({n.onsetSec, true, n.pitch, n.velocity});
    ev.push_back({n.offsetSec, false, n.pitch, 0});
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Event& a, const Event& b) {
    if (a.timeSec != b.timeSec) return a.timeSec < b.timeSec;
    return !a.on && b.on;  // releases first at equal times
  });
  return ev;
}

Piece readPiece(const fs::path& p) {
  auto r = midi::readSmfFile(p);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().toString());
  if (!r.ok()) return {};
  Piece piece = midi::smfToPiece(*r);
  assignHands(piece);
  return piece;
}

struct Case {
  std::string name;
  fs::path dir;
  std::string performance;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"bach_846", "performances/asap/Bach/Prelude/bwv_846", "Shi05M"},
      {"chopin_10_3", "performances/asap/Chopin/Etudes_op_10/3", "SunMeiting08"},
      {"mozart_11_3", "performances/asap/Mozart/Piano_Sonatas/11-3", "Stahievitch02"},
  };
  return c;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Piece scale(const std::vector<int>& pitches, Hand hand, double stepSec) {
  Piece p;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    Note n;
    n.onsetSec = 0.5 + stepSec * static_cast<double>(i);
    n.offsetSec = n.onsetSec + stepSec * 0.9;
    n.pitch = pitches[i];
    n.hand = hand;
    p.notes.push_back(n);
  }
  return p;
}

const std::vector<int> kCMajorUp = {60, 62, 64, 65, 67, 69, 71, 72, 74, 76, 77, 79, 81, 83, 84};

// --- performances --------------------------------------------------------------------------------
// A performance played into a session with snapshots as a display takes them (every event and
// every 1/30 s): what was committed, what was shown, and what the session said.
struct Played {
  std::vector<int> committed;           // final committed fingers per score note
  bool committedStable = true;          // no committed finger ever changed
  std::string firstChange;
  double maxShownStepMm = 0.0;          // hand x, frame to frame, of the frames shown
  double maxReplanJumpMm = 0.0;         // the frame shown against the previous snapshot's for it
  int replans = 0;
  follow::AccuracyCounts counts;       // the snapshot's running counts at the end
  follow::AccuracyCounts finalCounts;  // the take statistics' (the follower's latest judgements)
  std::vector<double> timingMs;
  double eventMicros = 0.0;             // mean cost of feed() per event
  double snapshotMicros = 0.0;          // mean cost of snapshot() (motion updates included)
  int reanchors = 0;
  std::vector<follow::NoteStatus> status;
  std::vector<int> pieceNoteOfExpected;
};

Played playInto(const Piece& score, const std::vector<Event>& events, SessionSettings settings,
                double untilSec = 1e18) {
  Session s(score, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  Played out;
  std::vector<int> seen(score.notes.size(), 0);
  const double fps = settings.motion.fps;
  // The frame shown last, on the grid: index and hand x (right, left).
  long lastShown = -1;
  std::array<double, 2> lastX{};
  std::array<bool, 2> lastUsed{};
  MotionSnapshot prevMotion;
  double nextFrameSec = 0.0;
  double feedSec = 0.0, snapSec = 0.0;
  int feeds = 0, snaps = 0;
  const auto check = [&](double t) {
    const auto t0 = std::chrono::steady_clock::now();
    const SessionSnapshot snap = s.snapshot(ns(t));
    snapSec += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++snaps;
    for (std::size_t i = 0; i < snap.committedFingers.size(); ++i) {
      const int f = snap.committedFingers[i];
      if (seen[i] != 0 && f != seen[i] && out.committedStable) {
        out.committedStable = false;
        out.firstChange = "note " + std::to_string(i) + " from " + std::to_string(seen[i]) + " to " +
                          std::to_string(f) + " at " + std::to_string(t) + " s";
      }
      if (f != 0) seen[i] = f;
    }
    if (!settings.planMotion) return;
    // The frame the display shows now: the first of the snapshot (at the timeline's position).
    if (snap.motion.frameTimes.empty()) return;
    const long k = std::lround(snap.motion.frameTimes.front() * fps);
    std::array<double, 2> x = {snap.motion.right.front()[0], snap.motion.left.front()[0]};
    std::array<bool, 2> used = {snap.motion.rightUsed, snap.motion.leftUsed};
    if (lastShown >= 0 && k == lastShown + 1) {
      for (int h = 0; h < 2; ++h) {
        if (used[h] && lastUsed[h]) out.maxShownStepMm = std::max(out.maxShownStepMm, std::fabs(x[h] - lastX[h]));
      }
    }
    if (k != lastShown) {
      lastShown = k;
      lastX = x;
      lastUsed = used;
    }
    // The frame shown now against what the previous snapshot held for the same instant: a new
    // plan must not move what is already on the screen.
    if (!prevMotion.frameTimes.empty()) {
      const long idx = k - std::lround(prevMotion.frameTimes.front() * fps);
      if (idx >= 0 && idx < static_cast<long>(prevMotion.frameTimes.size())) {
        ++out.replans;
        if (used[0] && prevMotion.rightUsed) {
          out.maxReplanJumpMm = std::max(out.maxReplanJumpMm, std::fabs(x[0] - prevMotion.right[idx][0]));
        }
        if (used[1] && prevMotion.leftUsed) {
          out.maxReplanJumpMm = std::max(out.maxReplanJumpMm, std::fabs(x[1] - prevMotion.left[idx][0]));
        }
      }
    }
    prevMotion = snap.motion;
  };
  for (const Event& e : events) {
    if (e.timeSec > untilSec) break;
    // The display's frames up to this event, one per grid frame of the timeline.
    while (settings.planMotion && nextFrameSec < e.timeSec) {
      check(nextFrameSec);
      nextFrameSec += 1.0 / fps;
    }
    const auto t0 = std::chrono::steady_clock::now();
    s.feed(input(e));
    feedSec += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++feeds;
    if (!settings.planMotion) check(e.timeSec);
  }
  const double end = std::min(untilSec, events.empty() ? 0.0 : events.back().timeSec) + 0.5;
  s.finish(ns(end));
  check(end);
  for (const NoteReport& r : s.takeReports()) {
    if (r.timed) out.timingMs.push_back(r.errorMs);
  }
  out.committed = s.committedFingers();
  out.counts = s.snapshot(ns(end)).overall.counts;
  out.finalCounts = s.stats().overall.counts;
  out.eventMicros = feeds ? feedSec / feeds * 1e6 : 0.0;
  out.snapshotMicros = snaps ? snapSec / snaps * 1e6 : 0.0;
  out.reanchors = s.reanchorCount();
  out.status = s.follower().noteStatus();
  for (const follow::ExpectedNote& n : s.follower().score().notes) out.pieceNoteOfExpected.push_back(n.pieceNote);
  return out;
}

TEST(SessionCorpus, CommittedFingersNeverChangeAndTheTakeIsJudged) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Piece score = readPiece(corpus / c.dir / "midi_score.mid");
    const Piece perf = readPiece(corpus / c.dir / (c.performance + ".mid"));
    SessionSettings settings;
    settings.planMotion = false;
    const Played p = playInto(score, eventsOf(perf), settings);
    EXPECT_TRUE(p.committedStable) << c.name << ": " << p.firstChange;
    int committed = 0;
    for (int f : p.committed) committed += f != 0 ? 1 : 0;
    const double accuracy = p.counts.accuracy();
    std::vector<double> absMs;
    for (double e : p.timingMs) absMs.push_back(std::fabs(e));
    std::printf("[ measured ] session %s: accuracy %.3f (%d of %d judged), timing |error| median %.0f ms "
                "(%zu timed), %d of %zu notes committed, %d re-anchors, %.1f us per event (fingering only)\n",
                c.name.c_str(), accuracy, p.counts.pitchCorrect(), p.counts.judged(), median(absMs),
                p.timingMs.size(), committed, score.notes.size(), p.reanchors, p.eventMicros);
    EXPECT_GE(accuracy, 0.9) << c.name;
    // The running counts take the follower's revisions: at the end they are the take's.
    EXPECT_EQ(p.counts.correct, p.finalCounts.correct) << c.name;
    EXPECT_EQ(p.counts.early, p.finalCounts.early) << c.name;
    EXPECT_EQ(p.counts.late, p.finalCounts.late) << c.name;
    EXPECT_EQ(p.counts.wrongPitch, p.finalCounts.wrongPitch) << c.name;
    EXPECT_EQ(p.counts.missed, p.finalCounts.missed) << c.name;
    EXPECT_EQ(p.counts.extra, p.finalCounts.extra) << c.name;
    EXPECT_LT(median(absMs), 150.0) << c.name;
    EXPECT_GE(committed, static_cast<int>(0.95 * static_cast<double>(score.notes.size()))) << c.name;
  }
}

// With an unbounded window and nothing re-anchored, what is committed is the offline plan for
// every note the player reached in order; with the default window and re-anchoring, the
// agreement is measured.
TEST(SessionCorpus, AnUnboundedWindowCommitsTheOfflinePlan) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Piece score = readPiece(corpus / c.dir / "midi_score.mid");
    const Piece perf = readPiece(corpus / c.dir / (c.performance + ".mid"));
    // The offline plan of the piece as the session plays it: chords wider than a hand shared out
    // or rolled.
    Piece shared = score;
    shareAndRoll(shared, Keyboard(), defaultHandModel());
    const PlanResult offline = planFingering(shared, Keyboard(), defaultHandModel());
    const auto agreement = [&](const Played& p, int& compared) {
      int same = 0;
      compared = 0;
      for (std::size_t e = 0; e < p.status.size(); ++e) {
        if (p.status[e] != follow::NoteStatus::Correct) continue;
        const int n = p.pieceNoteOfExpected[e];
        if (p.committed[n] == 0 || offline.finger[n] == 0) continue;
        ++compared;
        same += p.committed[n] == offline.finger[n] ? 1 : 0;
      }
      return compared ? static_cast<double>(same) / compared : 0.0;
    };
    SessionSettings exact;
    exact.planMotion = false;
    exact.reanchor = false;
    exact.windowColumns = IncrementalPlanner::kUnbounded;
    int n1 = 0, n2 = 0;
    const double a1 = agreement(playInto(score, eventsOf(perf), exact), n1);
    SessionSettings usual;
    usual.planMotion = false;
    const double a2 = agreement(playInto(score, eventsOf(perf), usual), n2);
    std::printf("[ measured ] session %s: committed fingers = offline plan for %.4f of %d notes played right "
                "(unbounded window, no re-anchoring); %.4f with W = %d and re-anchoring\n",
                c.name.c_str(), a1, n1, a2, usual.windowColumns);
    EXPECT_GT(n1, 200) << c.name;
    EXPECT_EQ(a1, 1.0) << c.name;
    EXPECT_GE(a2, 0.95) << c.name;
  }
}

// The motion a display shows (the snapshot's first frame at each of its frames) moves no faster
// than the offline plan's motion does, across the seams of successive updates too.
TEST(SessionCorpus, TheMotionShownIsContinuousAcrossUpdates) {
  KENBAN_REQUIRE_CORPUS(corpus);
  for (const Case& c : cases()) {
    if (!fs::exists(corpus / c.dir)) GTEST_SKIP() << "missing " << (corpus / c.dir);
    const Piece score = readPiece(corpus / c.dir / "midi_score.mid");
    const Piece perf = readPiece(corpus / c.dir / (c.performance + ".mid"));
    const double untilSec = 20.0;  // the first 20 s of the performance
    SessionSettings settings;
    const Played p = playInto(score, eventsOf(perf), settings, untilSec);
    // The offline motion over the same part of the piece, frame to frame. The timeline follows the
    // player, so a shown frame may follow one a little more than a grid step away: per frame of
    // the timeline, the offline plan's largest step bounds it (with the player's tempo as slack).
    const PlanResult offline = planFingering(score, Keyboard(), defaultHandModel());
    MotionConfig mc;
    mc.framesToSec = untilSec * 1.5;
    const Motion m = planMotion(score, offline.finger, Keyboard(), defaultHandModel(), mc);
    double offlineStep = 0.0;
    for (const HandMotion* hm : {&m.right, &m.left}) {
      if (!hm->used) continue;
      for (std::size_t i = 1; i < hm->frames.size(); ++i) {
        offlineStep = std::max(offlineStep, std::fabs(hm->frames[i][0] - hm->frames[i - 1][0]));
      }
    }
    std::printf("[ measured ] session %s, first %.0f s: shown hand x step max %.2f mm per frame, "
                "offline plan max %.2f mm per frame; shown frame "
                "against the previous snapshot's max %.3f mm over %d snapshots; "
                "%.1f us per event, %.0f us per snapshot (motion updates included)\n",
                c.name.c_str(), untilSec, p.maxShownStepMm, offlineStep,
                p.maxReplanJumpMm, p.replans, p.eventMicros, p.snapshotMicros);
    EXPECT_GT(p.replans, 100) << c.name;
    EXPECT_LT(p.maxReplanJumpMm, 1.0) << c.name;
    EXPECT_TRUE(p.committedStable) << c.name << ": " << p.firstChange;
    EXPECT_GT(offlineStep, 0.0) << c.name;
    EXPECT_LE(p.maxShownStepMm, 1.5 * offlineStep + 1.0) << c.name;
  }
}

// --- free play -----------------------------------------------------------------------------------
std::vector<int> freePlayFingers(const std::vector<int>& pitches, int splitPitch) {
  SessionSettings settings;
  settings.follow.mode = FollowMode::FreePlay;
  settings.splitPitch = splitPitch;
  Session s(std::nullopt, settings, Keyboard(), defaultHandModel());
  EXPECT_TRUE(s.freePlay());
  s.start(ns(0.0));
  const double step = 0.25;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    const double t = 0.5 + step * static_cast<double>(i);
    s.feed(input({t, true, pitches[i], 70}));
    s.tick(ns(t + 0.05));
    s.feed(input({t + 0.2, false, pitches[i], 0}));
  }
  s.finish(ns(0.5 + step * static_cast<double>(pitches.size()) + 0.5));
  const std::vector<NoteReport> reports = s.takeReports();
  EXPECT_EQ(reports.size(), pitches.size());
  for (const NoteReport& r : reports) EXPECT_EQ(r.verdict, Verdict::Played);
  EXPECT_EQ(s.piece().notes.size(), pitches.size());
  EXPECT_EQ(s.committedFingers(), s.fingers()) << "all committed at the end";
  return s.committedFingers();
}

TEST(SessionFreePlay, APlayedScaleGetsTheTextbookFingering) {
  EXPECT_EQ(freePlayFingers(kCMajorUp, 60),
            (std::vector<int>{1, 2, 3, 1, 2, 3, 4, 1, 2, 3, 1, 2, 3, 4, 5}));
  std::vector<int> down(kCMajorUp.rbegin(), kCMajorUp.rend());
  EXPECT_EQ(freePlayFingers(down, 60), (std::vector<int>{5, 4, 3, 2, 1, 3, 2, 1, 4, 3, 2, 1, 3, 2, 1}));
  // The left hand (below the split), two octaves up from C2: the plan of the whole scale (offline) crosses the thumb one note early in the second
  // octave (its model's choice); played, the session plans the same.
  Piece leftUp = scale({}, Hand::Left, 0.25);
  for (std::size_t i = 0; i < kCMajorUp.size(); ++i) {
    Note n;
    n.onsetSec = 0.5 + 0.25 * static_cast<double>(i);
    n.offsetSec = n.onsetSec + 0.2;
    n.pitch = kCMajorUp[i] - 24;
    n.hand = Hand::Left;
    leftUp.notes.push_back(n);
  }
  std::vector<int> upPitches;
  for (const Note& n : leftUp.notes) upPitches.push_back(n.pitch);
  EXPECT_EQ(freePlayFingers(upPitches, 61), planFingering(leftUp, Keyboard(), defaultHandModel()).finger);
}

TEST(SessionFreePlay, TheMotionOfWhatWasPlayedIsBuilt) {
  SessionSettings settings;
  settings.follow.mode = FollowMode::FreePlay;
  Session s(std::nullopt, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  for (std::size_t i = 0; i < 8; ++i) {
    const double t = 0.5 + 0.25 * static_cast<double>(i);
    s.feed(input({t, true, kCMajorUp[i], 70}));
    // A chord in the left hand with every second note.
    if (i % 2 == 0) {
      s.feed(input({t + 0.005, true, 48, 60}));
      s.feed(input({t + 0.010, true, 52, 60}));
    }
    s.tick(ns(t + 0.1));
    s.feed(input({t + 0.2, false, kCMajorUp[i], 0}));
    if (i % 2 == 0) {
      s.feed(input({t + 0.2, false, 48, 0}));
      s.feed(input({t + 0.2, false, 52, 0}));
    }
  }
  const SessionSnapshot snap = s.snapshot(ns(2.6));
  EXPECT_TRUE(snap.motion.rightUsed);
  EXPECT_TRUE(snap.motion.leftUsed);
  ASSERT_FALSE(snap.motion.frameTimes.empty());
  EXPECT_LE(snap.motion.frameTimes.back(), 2.6 + 1e-9);
  EXPECT_GE(snap.motion.frameTimes.front(), 2.6 - settings.lookAheadSec - 1e-9);
  // The left hand's chords: both notes fingered, the lower with the higher finger.
  int leftChords = 0;
  for (std::size_t i = 0; i + 1 < s.piece().notes.size(); ++i) {
    const Note& a = s.piece().notes[i];
    const Note& b = s.piece().notes[i + 1];
    if (a.pitch == 48 && b.pitch == 52 && a.hand == Hand::Left) {
      ++leftChords;
      EXPECT_GT(s.fingers()[i], s.fingers()[i + 1]);
    }
  }
  EXPECT_EQ(leftChords, 4);
}

// --- rolled chords -------------------------------------------------------------------------------
// Left-hand tenths with a note inside (A3-E4-C5 under the right hand's E5+E6, as in prelude.mid),
// which the medium hand rolls and the right hand cannot take: the session's piece (what the hands
// on screen play) has them rolled, 35 ms a key, and the player is judged against them as written:
// struck at once they are on time, and rolled as shown they are played right too.
TEST(SessionRolled, ARolledChordIsShownRolledAndJudgedAsWritten) {
  Piece score;
  for (int k = 0; k < 4; ++k) {
    for (int pitch : {57, 64, 72, 76, 88}) {
      Note n;
      n.onsetSec = 0.5 + k;
      n.offsetSec = 1.3 + k;
      n.pitch = pitch;
      n.hand = pitch < 76 ? Hand::Left : Hand::Right;
      score.notes.push_back(n);
    }
  }
  SessionSettings settings;
  settings.planMotion = false;
  for (const double step : {0.0, 0.035}) {
    Session s(score, settings, Keyboard(), defaultHandModel());
    ASSERT_EQ(s.piece().notes.size(), 20u);
    for (int k = 0; k < 4; ++k) {  // shown rolled: A3 (with E5+E6), then E4, then C5
      const std::vector<Note>& n = s.piece().notes;
      EXPECT_EQ(n[5 * k].pitch, 57);
      EXPECT_EQ(n[5 * k + 3].pitch, 64);
      EXPECT_EQ(n[5 * k + 4].pitch, 72);
      EXPECT_EQ(n[5 * k + 4].hand, Hand::Left);
      EXPECT_NEAR(n[5 * k + 3].onsetSec, 0.535 + k, 1e-9);
      EXPECT_NEAR(n[5 * k + 4].onsetSec, 0.57 + k, 1e-9);
    }
    s.start(ns(0.0));
    for (int k = 0; k < 4; ++k) {
      int j = 0;
      for (int pitch : {57, 76, 88}) s.feed(input({0.5 + k, true, pitch, 70}));
      for (int pitch : {64, 72}) s.feed(input({0.5 + k + step * ++j, true, pitch, 70}));
      for (int pitch : {57, 64, 72, 76, 88}) s.feed(input({1.3 + k, false, pitch, 0}));
    }
    const SessionSnapshot snap = s.snapshot(ns(5.0));
    EXPECT_EQ(snap.overall.counts.pitchCorrect(), 20) << "step " << step;
    EXPECT_EQ(snap.overall.counts.wrongPitch + snap.overall.counts.missed + snap.overall.counts.extra, 0);
    // Timing against the written onsets: struck at once, nothing is early; rolled, the keys
    // struck late are as late as the roll.
    s.finish(ns(5.0));
    double worstMs = 0.0;
    for (const NoteReport& r : s.takeReports()) {
      if (r.timed) worstMs = std::max(worstMs, std::fabs(r.errorMs));
    }
    if (step == 0.0) {
      EXPECT_EQ(snap.overall.counts.correct, 20) << "struck at once, as written: on time";
      EXPECT_LT(worstMs, 5.0);
    } else {
      EXPECT_GT(worstMs, 50.0);
    }
  }
}

// --- re-anchoring --------------------------------------------------------------------------------
// C D E F G A B C in the right hand: C D E are played right (1 2 3), then a wrong note.
struct AnchorRun {
  int reanchors = 0;
  std::vector<int> fingersBefore, fingersAfter, committed;
};

AnchorRun playWithWrongNote(int wrongPitch) {
  const Piece score = scale({60, 62, 64, 65, 67, 69, 71, 72}, Hand::Right, 0.4);
  SessionSettings settings;
  settings.planMotion = false;
  Session s(score, settings, Keyboard(), defaultHandModel());
  s.start(ns(0.0));
  for (int i = 0; i < 3; ++i) {
    const Note& n = score.notes[i];
    s.feed(input({n.onsetSec, true, n.pitch, 70}));
    s.feed(input({n.offsetSec, false, n.pitch, 0}));
  }
  AnchorRun out;
  out.fingersBefore = s.fingers();
  const double t = score.notes[3].onsetSec;
  s.feed(input({t, true, wrongPitch, 70}));
  s.feed(input({t + 0.1, false, wrongPitch, 0}));
  out.reanchors = s.reanchorCount();
  out.fingersAfter = s.fingers();
  out.committed = s.committedFingers();
  return out;
}

TEST(SessionReanchor, ANoteOutOfTheHandsReachReanchorsTheFingering) {
  const AnchorRun far = playWithWrongNote(43);  // G2, an octave and more below the hand
  EXPECT_EQ(far.reanchors, 1);
  ASSERT_EQ(far.fingersBefore.size(), 8u);
  EXPECT_EQ((std::vector<int>(far.fingersBefore.begin(), far.fingersBefore.begin() + 4)),
            (std::vector<int>{1, 2, 3, 1}));
  // The hand was far below: the next open note is planned from there (the finger that puts the
  // hand lowest), and the notes played keep their fingers.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(far.committed[i], i + 1);
  EXPECT_NE(far.fingersAfter, far.fingersBefore);
  EXPECT_GE(*std::find_if(far.fingersAfter.begin() + 3, far.fingersAfter.end(), [](int f) { return f != 0; }), 4);

  const AnchorRun nearby = playWithWrongNote(66);  // F#4 for F4: within reach, nothing to learn
  EXPECT_EQ(nearby.reanchors, 0);
  const AnchorRun high = playWithWrongNote(96);  // C7, far above
  EXPECT_EQ(high.reanchors, 1);
}

// --- timelines -----------------------------------------------------------------------------------
TEST(SessionTimeline, EachModeMapsTheTimelineAsItShould) {
  const Piece score = scale(kCMajorUp, Hand::Right, 0.5);  // onsets 0.5, 1.0, ... at 120 bpm
  const auto make = [&](FollowMode mode) {
    SessionSettings settings;
    settings.planMotion = false;
    settings.follow.mode = mode;
    return std::make_unique<Session>(score, settings, Keyboard(), defaultHandModel());
  };
  {  // play-along: the timeline runs at the set tempo from the start, played or not
    SessionSettings settings;
    settings.planMotion = false;
    settings.follow.mode = FollowMode::PlayAlong;
    settings.follow.tempoPercent = 50.0;
    Session s(score, settings, Keyboard(), defaultHandModel());
    s.start(ns(0.0));
    const double p1 = s.snapshot(ns(1.0)).positionSec, p2 = s.snapshot(ns(3.0)).positionSec;
    EXPECT_NEAR(p2 - p1, 1.0, 1e-6) << "2 s at half speed is 1 s of score";
    EXPECT_NEAR(s.snapshot(ns(3.0)).tempoPercent, 50.0, 1e-6);
  }
  {  // wait: the timeline comes to the first chord and holds there until it is played
    auto s = make(FollowMode::Wait);
    s->start(ns(0.0));
    EXPECT_NEAR(s->snapshot(ns(5.0)).positionSec, 0.5, 1e-6);
    EXPECT_NEAR(s->snapshot(ns(9.0)).positionSec, 0.5, 1e-6);
    EXPECT_EQ(s->snapshot(ns(9.0)).right.front().pitch, 60);
    s->feed(input({9.0, true, 60, 70}));
    const SessionSnapshot after = s->snapshot(ns(20.0));
    EXPECT_NEAR(after.positionSec, 1.0, 1e-6) << "held at the second chord";
    EXPECT_EQ(after.right.front().pitch, 62);
    EXPECT_EQ(after.right.front().finger, 2);
    ASSERT_FALSE(after.recent.empty());
    EXPECT_EQ(after.recent.back().verdict, Verdict::Correct);
  }
  {  // follow: the timeline follows the player, here at twice the score's speed
    auto s = make(FollowMode::Follow);
    s->start(ns(0.0));
    for (int i = 0; i < 8; ++i) {
      const double t = 2.0 + 0.25 * i;
      s->feed(input({t, true, kCMajorUp[i], 70}));
      s->feed(input({t + 0.2, false, kCMajorUp[i], 0}));
    }
    const SessionSnapshot snap = s->snapshot(ns(3.75));
    EXPECT_NEAR(snap.positionSec, score.notes[7].onsetSec, 0.05);
    EXPECT_NEAR(snap.tempoPercent, 200.0, 30.0);
    EXPECT_EQ(snap.overall.counts.pitchCorrect(), 8);
    ASSERT_FALSE(snap.right.empty());
    EXPECT_EQ(snap.right.front().pitch, kCMajorUp[8]);
    EXPECT_EQ(snap.right.front().finger, 2);
    for (int i = 0; i < 8; ++i) EXPECT_NE(snap.committedFingers[i], 0) << i;
  }
}

}  // namespace
}  // namespace kenban::session
