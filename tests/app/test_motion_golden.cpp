// Motion, end to end: golden motion for two short pieces (verified by default, rewritten with
// KENBAN_UPDATE_GOLDEN=1), the figures of the motion check on every corpus score, and the
// smoothness of the interpolation (C1: the frame-to-frame change of velocity shrinks with the
// frame time).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "app/common.h"
#include "app/motion_io.h"
#include "fingering/planner.h"
#include "motion/check.h"
#include "motion/motion.h"
#include "test_support.h"

namespace kenban {
namespace {
using namespace app;

struct Planned {
  LoadedPiece lp;
  PlanResult plan;
};

Planned planFile(const std::filesystem::path& p, const HandModel& hand) {
  Planned x{loadPiece(p, false), {}};
  shareHands(x.lp, loadKeyboard(""), hand);
  x.plan = planFingering(x.lp.piece, loadKeyboard(""), hand, loadPlanOptions("speed", ""));
  return x;
}

// Every score of the corpus: the MIDI and MusicXML files under scores/ and the score MIDI files of
// performances/, sorted.
std::vector<std::filesystem::path> corpusScores(const std::filesystem::path& corpus) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(corpus / "scores")) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".mid" || ext == ".xml" || ext == ".musicxml" || ext == ".mxl")) files.push_back(e.path());
  }
  for (const auto& e : std::filesystem::recursive_directory_iterator(corpus / "performances")) {
    if (e.is_regular_file() && e.path().filename() == "midi_score.mid") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::vector<double>> parseCsv(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      row.push_back(cell == "right" ? 0.0 : cell == "left" ? 1.0 : std::stod(cell));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void checkGoldenMotion(const std::string& name, const std::filesystem::path& input) {
  const Planned x = planFile(input, loadHand(""));
  MotionConfig mc;
  mc.fps = 30.0;
  const Motion m = planMotion(x.lp.piece, x.plan.finger, loadKeyboard(""), loadHand(""), mc);
  const std::string csv = motionCsv(m);
  const auto path = test::sourceDir() / "tests/golden/motion" / (name + ".csv");
  if (test::updateGolden()) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << csv;
    GTEST_SKIP() << "rewrote " << path;
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is missing; run with KENBAN_UPDATE_GOLDEN=1";
  const std::string want = test::readText(path);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), want.substr(0, want.find('\n')));
  const auto a = parseCsv(want), b = parseCsv(csv);
  ASSERT_EQ(a.size(), b.size()) << name << ": frame count changed";
  int moved = 0;
  std::string first;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    for (std::size_t c = 0; c < a[i].size(); ++c) {
      if (std::abs(a[i][c] - b[i][c]) > 2e-3) {
        if (++moved <= 3) {
          first += "\n  row " + std::to_string(i) + " column " + std::to_string(c) + ": golden " +
                   std::to_string(a[i][c]) + ", now " + std::to_string(b[i][c]);
        }
      }
    }
  }
  EXPECT_EQ(moved, 0) << name << ": " << moved << " values differ from " << path << first;
}

TEST(GoldenMotion, StartWithMiddleC) {
  KENBAN_REQUIRE_CORPUS(corpus);
  checkGoldenMotion("pianobooster_01", corpus / "scores/pianobooster/BeginnerCourse/01-StartWithMiddleC.mid");
}

TEST(GoldenMotion, ChordOfCMajor) {
  KENBAN_REQUIRE_CORPUS(corpus);
  checkGoldenMotion("pianobooster_02", corpus / "scores/pianobooster/BeginnerCourse/02-ChordOfCMajor.mid");
}

// Every frame's joint velocity changes by O(dt) from one frame to the next when the motion is C1;
// a kink (C0 only) keeps the same jump however fine the frames. Halving the frame time must about
// halve the largest change.
TEST(MotionSmoothness, JointVelocityIsContinuous) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const Planned x = planFile(corpus / "scores/pianobooster/BeginnerCourse/03-UpAndDown.mid", loadHand(""));
  auto maxJump = [&](double fps) {
    MotionConfig mc;
    mc.fps = fps;
    const Motion m = planMotion(x.lp.piece, x.plan.finger, loadKeyboard(""), loadHand(""), mc);
    double worst = 0.0;
    std::string where;
    for (const HandMotion* h : {&m.right, &m.left}) {
      if (!h->used) continue;
      for (std::size_t f = 2; f < h->frames.size(); ++f) {
        for (int c = 0; c < kPoseParams; ++c) {
          const double v1 = (h->frames[f - 1][c] - h->frames[f - 2][c]) * fps;
          const double v2 = (h->frames[f][c] - h->frames[f - 1][c]) * fps;
          if (std::abs(v2 - v1) > worst) {
            worst = std::abs(v2 - v1);
            where = std::string(poseParamNames()[c]) + " at " + std::to_string(m.frameTimes[f]) + " s";
          }
        }
      }
    }
    std::printf("[ measured ] %g fps: largest velocity change %.1f per s, %s\n", fps, worst, where.c_str());
    return worst;
  };
  const double coarse = maxJump(1000.0), fine = maxJump(4000.0);
  EXPECT_GT(coarse, 0.0);
  EXPECT_LT(fine, 0.45 * coarse) << "velocity jumps do not shrink with the frame time: " << coarse
                                 << " at 1000 fps, " << fine << " at 4000 fps";
}

// Every corpus score, both hands, adult medium hand: the figures are printed for each file. The
// pianobooster pieces (single lines and simple chords) must be played exactly: every key pressed
// at its onset by its finger, frame F1 at least 0.99; no piece may break a joint limit.
TEST(MotionCheck, CorpusScoresAreMeasuredAndBeginnerPiecesPlayedExactly) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const std::vector<std::filesystem::path> files = corpusScores(corpus);
  ASSERT_GE(files.size(), 20u);
  const HandModel hand = loadHand("adult-medium");
  const Keyboard kb = loadKeyboard("");
  long notes = 0, accurate = 0, joints = 0, collisions = 0, accidental = 0, thumbUnder = 0;
  double worstF1 = 1.0, peak = 0.0;
  for (const auto& f : files) {
    const Planned x = planFile(f, hand);
    const Motion m = planMotion(x.lp.piece, x.plan.finger, kb, hand);
    const MotionCheckReport r = checkMotion(x.lp.piece, x.plan.finger, kb, hand, m);
    const std::string rel = std::filesystem::relative(f, corpus).string();
    std::printf("[ measured ] %-58s %5d notes: accuracy %6.2f %%, F1 %.4f (at most %.4f), joints %ld, "
                "collisions %ld, accidental %ld, peak %.2f/%.2f m/s\n",
                rel.c_str(), r.notes, 100 * r.accuracy(), r.f1, r.f1Bound, r.jointViolations, r.collisions,
                r.accidentalPresses, r.peakSpeedRightMps, r.peakSpeedLeftMps);
    EXPECT_LE(r.f1, r.f1Bound + 1e-9) << rel;
    notes += r.notes;
    accurate += r.notesAccurate;
    joints += r.jointViolations;
    collisions += r.collisions;
    thumbUnder += r.thumbUnderContacts;
    accidental += r.accidentalPresses;
    worstF1 = std::min(worstF1, r.f1);
    peak = std::max({peak, r.peakSpeedRightMps, r.peakSpeedLeftMps});
    EXPECT_EQ(r.jointViolations, 0) << rel << (r.jointExamples.empty() ? "" : ": " + r.jointExamples[0]);
    EXPECT_EQ(r.nonFiniteFrames, 0) << rel << (r.nonFiniteExamples.empty() ? "" : ": " + r.nonFiniteExamples[0]);
    if (rel.find("pianobooster") != std::string::npos) {
      EXPECT_EQ(r.notesAccurate, r.notes) << rel << (r.inaccurate.empty() ? "" : ": " + r.inaccurate[0]);
      EXPECT_GE(r.f1, 0.99) << rel;
      EXPECT_EQ(r.accidentalPresses, 0) << rel << (r.accidentalExamples.empty() ? "" : ": " + r.accidentalExamples[0]);
    }
  }
  std::printf("[ measured ] all %zu files: %ld notes, accuracy %.3f %%, worst F1 %.4f, joints %ld, "
              "collisions %ld (thumb-under contacts %ld), accidental %ld, peak hand speed %.2f m/s\n",
              files.size(), notes, 100.0 * accurate / std::max(1L, notes), worstF1, joints,
              collisions, thumbUnder, accidental, peak);
  // Every note is struck: key-press accuracy 100 %, and no finger presses a key it is not
  // playing, and no two fingers touch. Guards against losing ground on the rest (peak hand
  // speed 6.7 m/s in this version).
  EXPECT_EQ(accurate, notes);
  EXPECT_EQ(collisions, 0);
  EXPECT_EQ(accidental, 0);
  EXPECT_LE(peak, 12.0);
}

// Every note the check finds not pressed at its onset is one the motion named as a note it
// could not play as asked (and why), in every corpus score: none is missed unannounced, e.g. by
// a strike moved on its key that goes in less deep than the check asks.
TEST(MotionCheck, EveryMissedNoteIsOneTheMotionNamed) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const std::vector<std::filesystem::path> files = corpusScores(corpus);
  const HandModel hand = loadHand("adult-medium");
  const Keyboard kb = loadKeyboard("");
  MotionCheckConfig all;
  all.maxListed = 100000;
  for (const auto& f : files) {
    const Planned x = planFile(f, hand);
    const Motion m = planMotion(x.lp.piece, x.plan.finger, kb, hand);
    const MotionCheckReport r = checkMotion(x.lp.piece, x.plan.finger, kb, hand, m, all);
    std::set<std::string> named;
    for (const std::string& c : m.notesOfConcern) named.insert(c.substr(0, c.find(" (")));
    for (const std::string& miss : r.inaccurate) {
      EXPECT_TRUE(named.count(miss.substr(0, miss.find(" (")))) << f.filename() << ": " << miss;
    }
  }
}

// Frames in which a note of a corpus file (found by hand, key and onset) is down under its
// planned finger, motion planned over the note's time only.
struct HeldNote {
  Planned x;
  std::size_t note = 0;
};
HeldNote findNote(const std::filesystem::path& file, Hand h, int pitch, double onsetSec) {
  HeldNote r{planFile(file, loadHand("adult-medium")), 0};
  const auto& ns = r.x.lp.piece.notes;
  r.note = ns.size();
  for (std::size_t i = 0; i < ns.size(); ++i) {
    if (ns[i].hand == h && ns[i].pitch == pitch && std::abs(ns[i].onsetSec - onsetSec) < 0.01) r.note = i;
  }
  return r;
}
int heldFrames(const HeldNote& h, const MotionConfig& cfg) {
  const Note& n = h.x.lp.piece.notes[h.note];
  const Keyboard kb = loadKeyboard("");
  const HandModel hand = loadHand("adult-medium");
  MotionConfig c = cfg;
  c.framesFromSec = n.onsetSec;
  c.framesToSec = n.offsetSec;
  const Motion m = planMotion(h.x.lp.piece, h.x.plan.finger, kb, hand, c);
  const KeyGeometry& key = kb.key(n.pitch);
  int count = 0;
  for (const auto& frame : (n.hand == Hand::Left ? m.left : m.right).frames) {
    const glm::dvec3 pad = padPosition(hand, n.hand, HandPose::fromParams(frame), h.x.plan.finger[h.note] - 1);
    if (keyUnder(kb, pad.x, pad.y) == n.pitch && key.topZMm - pad.z >= 0.5 * key.travelMm) ++count;
  }
  return count;
}

// Chopin's study op. 10 no. 3, bar 21 (score MIDI), right hand: Ab3 and E4 struck with the
// index and little finger, stretched, after B3 with the thumb, and held 1.8 s while the hand's
// roll toward the thumb eases out. The wrist keeps inside the edges of the range where the
// inverse kinematics reaches them, so the index keeps Ab3; at the range's edge it loses it.
TEST(MotionCheck, AStretchedHeldChordKeepsItsKeysAsTheHandTurns) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const HeldNote ab = findNote(corpus / "performances/asap/Chopin/Etudes_op_10/3/midi_score.mid", Hand::Right, 56, 69.261);
  ASSERT_LT(ab.note, ab.x.lp.piece.notes.size()) << "Ab3 at 69.26 s not found";
  ASSERT_EQ(ab.x.plan.finger[ab.note], 2);
  const Note& n = ab.x.lp.piece.notes[ab.note];
  const int want = static_cast<int>((n.offsetSec - n.onsetSec - 0.2) * 120.0);
  EXPECT_GE(heldFrames(ab, MotionConfig{}), want);
  // (With only the nearest points of the key to slide to, where the edge alone decides.)
  MotionConfig inside;
  inside.holdSlideTries = 12;
  EXPECT_GE(heldFrames(ab, inside), want);
  MotionConfig edge = inside;
  edge.reachInsideMm = 1.0;
  EXPECT_LT(heldFrames(ab, edge), want / 2);
}

// Bach's prelude BWV 846 (score MIDI), bar 15, left hand: E3 held a second by the little finger
// while the hand moves on with the arpeggio; the pad keeps the key by sliding on it, front to
// back too (8 mm), where the nearest few points of the key no longer do.
TEST(MotionCheck, AHeldKeyIsKeptBySlidingFrontToBack) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const HeldNote e = findNote(corpus / "performances/asap/Bach/Prelude/bwv_846/midi_score.mid", Hand::Left, 52, 28.0);
  ASSERT_LT(e.note, e.x.lp.piece.notes.size()) << "E3 at 28 s not found";
  const Note& n = e.x.lp.piece.notes[e.note];
  const int want = static_cast<int>((n.offsetSec - n.onsetSec - 0.2) * 120.0);
  EXPECT_GE(heldFrames(e, MotionConfig{}), want);
  MotionConfig near;
  near.holdSlideTries = 12;
  EXPECT_LT(heldFrames(e, near), want / 2);
}

// bach_847.mid (piano-midi.de) at 30 frames a second: Eb3 at 20.38 s (left hand, ring finger)
// is 0.9 mm short of its strike point from where the hand is. Struck as well as it can be and let
// go at once, it was let go before the first frame after its onset, which showed it 60 % down;
// it is held into that frame, as every strike is.
TEST(MotionCheck, AStrikeThatFallsShortStillShowsDownInAFrame) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const HandModel& hand = defaultHandModel();
  const Keyboard kb = loadKeyboard("");
  const Planned x = planFile(corpus / "scores/piano-midi.de/bach_847.mid", hand);
  MotionConfig cfg;
  cfg.fps = 30.0;
  const Motion m = planMotion(x.lp.piece, x.plan.finger, kb, hand, cfg);
  const MotionCheckReport r = checkMotion(x.lp.piece, x.plan.finger, kb, hand, m);
  EXPECT_EQ(r.notesAccurate, r.notes) << (r.inaccurate.empty() ? "" : r.inaccurate[0]);
}

// A thumb held in a chord whose other keys the moving hand has taken lets go with them where the
// hand moves toward the thumb's side: held on, it was drawn in under the palm into the index.
// mozart_sonfacile.mxl at 81.98 s, left hand: C3-G3-Bb3 (5-2-1) left for F4, the index let go
// first, the thumb still on Bb3. Chopin's op. 10/3 (ASAP score) at 110.94 s, right hand: B4-Eb5
// (1-4) left for Eb4-F#4 below, Eb5 let go first. Both played with no finger touching another.
// Each corpus file (a path under `corpus`), medium hand: every note struck, no finger touching
// another.
void expectPlayedWithoutContact(const std::filesystem::path& corpus, std::initializer_list<const char*> files) {
  const HandModel& hand = defaultHandModel();
  const Keyboard kb = loadKeyboard("");
  for (const char* rel : files) {
    const Planned x = planFile(corpus / rel, hand);
    const Motion m = planMotion(x.lp.piece, x.plan.finger, kb, hand);
    const MotionCheckReport r = checkMotion(x.lp.piece, x.plan.finger, kb, hand, m);
    EXPECT_EQ(r.collisions, 0) << rel << (r.collisionExamples.empty() ? "" : ": " + r.collisionExamples[0]);
    EXPECT_EQ(r.notesAccurate, r.notes) << rel;
  }
}

TEST(MotionCheck, AThumbLetsGoWithTheChordTheHandLeaves) {
  KENBAN_REQUIRE_CORPUS(corpus);
  expectPlayedWithoutContact(corpus, {"scores/pianoplayer-musicxml/mozart_sonfacile.mxl",
                                      "performances/asap/Chopin/Etudes_op_10/3/midi_score.mid"});
}

// A thumb that the hand, flying across the keys, takes off its key lifts where the hand carries
// it, not over the key it left: menuet.mid at 95.53 s, right hand, E5 with the thumb and then
// B4-E5 with 2-5 an octave's move away (over E5 it reached in under the palm and swung back out
// through the index coming down onto B4); claire_de_lune.mid at 131.36 s, left hand, the ring
// finger crossing over the thumb onto F#4 as the hand moves up. No finger touches another in
// either piece.
TEST(MotionCheck, AThumbTheFlyingHandTakesLiftsWhereTheHandCarriesIt) {
  KENBAN_REQUIRE_CORPUS(corpus);
  expectPlayedWithoutContact(corpus, {"scores/piano-midi.de/menuet.mid", "scores/piano-midi.de/claire_de_lune.mid"});
}

// The child's hand (about 8 years) on the beginner pieces: every key pressed at its onset, frame
// F1 at least 0.98, no joint beyond its range; where the small hand falls short of a key, the
// motion says so (printed here).
TEST(MotionCheck, AChildsHandPlaysTheBeginnerPieces) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const HandModel hand = loadHand("child-8");
  const Keyboard kb = loadKeyboard("");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(corpus / "scores/pianobooster/BeginnerCourse")) {
    if (e.path().extension() != ".mid") continue;
    ++files;
    const Planned x = planFile(e.path(), hand);
    const Motion m = planMotion(x.lp.piece, x.plan.finger, kb, hand);
    const MotionCheckReport r = checkMotion(x.lp.piece, x.plan.finger, kb, hand, m);
    std::printf("[ measured ] child-8 %-26s %3d notes: accuracy %6.2f %%, F1 %.4f, joints %ld, "
                "collisions %ld, accidental %ld\n",
                e.path().filename().c_str(), r.notes, 100 * r.accuracy(), r.f1, r.jointViolations,
                r.collisions, r.accidentalPresses);
    for (const std::string& c : m.notesOfConcern) std::printf("             %s\n", c.c_str());
    EXPECT_EQ(r.notesAccurate, r.notes) << e.path();
    EXPECT_GE(r.f1, 0.98) << e.path();
    EXPECT_EQ(r.jointViolations, 0) << e.path();
    EXPECT_EQ(r.nonFiniteFrames, 0) << e.path();
    // (05-ChordOfFMajor: the ring finger's pad, let go of A3 as the hand moves on, was drawn
    // back under B-flat's top by the lift that clears it off its key.)
    EXPECT_EQ(r.accidentalPresses, 0) << e.path() << (r.accidentalExamples.empty() ? "" : ": " + r.accidentalExamples[0]);
    // (02-ChordOfCMajor: two free fingers 0.02 mm into each other, left by the eased corrections.)
    EXPECT_EQ(r.collisions, 0) << e.path() << (r.collisionExamples.empty() ? "" : ": " + r.collisionExamples[0]);
  }
  EXPECT_EQ(files, 6);
}

}  // namespace
}  // namespace kenban
