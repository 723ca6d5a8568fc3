// The speed-model fingering planner: exactness against brute force, textbook fingerings, span
// limits, fixed fingers, chords, and the cost config loader.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <tuple>

#include "fingering/planner.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "music/pitch.h"
#include "test_support.h"

namespace kenban {
namespace {

// A monophonic line of one hand, one note every `dtSec`.
Piece line(const std::vector<int>& pitches, Hand hand, double dtSec = 0.125) {
  Piece p;
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    Note n;
    n.onsetSec = i * dtSec;
    n.offsetSec = n.onsetSec + dtSec;
    n.pitch = pitches[i];
    n.hand = hand;
    p.notes.push_back(n);
  }
  return p;
}

std::vector<int> fingersOf(const Piece& p, const PlanResult& r, Hand h) {
  std::vector<int> out;
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    if (p.notes[i].hand == h) out.push_back(r.finger[i]);
  }
  return out;
}

// C major scale pitches from `from` over `octaves` octaves, ascending.
std::vector<int> cMajorUp(int from, int octaves) {
  const int steps[7] = {0, 2, 4, 5, 7, 9, 11};
  std::vector<int> out;
  for (int o = 0; o < octaves; ++o) {
    for (int s : steps) out.push_back(from + 12 * o + s);
  }
  out.push_back(from + 12 * octaves);
  return out;
}

TEST(Planner, CMajorScaleRightHandAscendingIsTheTextbookFingering) {
  Piece p = line(cMajorUp(60, 2), Hand::Right);
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  EXPECT_EQ(fingersOf(p, r, Hand::Right),
            (std::vector<int>{1, 2, 3, 1, 2, 3, 4, 1, 2, 3, 1, 2, 3, 4, 5}));
}

TEST(Planner, CMajorScaleLeftHandAscendingIsTheTextbookFingering) {
  Piece p = line(cMajorUp(48, 2), Hand::Left);
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  EXPECT_EQ(fingersOf(p, r, Hand::Left),
            (std::vector<int>{5, 4, 3, 2, 1, 3, 2, 1, 4, 3, 2, 1, 3, 2, 1}));
}

// Mozart's K. 331/3 (ASAP score), 192.5 to 194.0 s, right hand: the rolled A major chord
// C#5-E5-A5-C#6 twice, its keys struck 33 ms apart and held together. Each roll is fingered as
// the chord it is, 1-2-4-5, no finger taken twice while its key still sounds; note by note the
// second came out 2-1-2-4.
TEST(Planner, ARolledChordIsFingeredAsOneChord) {
  Piece p;
  for (const double t : {0.5, 1.5}) {
    int k = 0;
    for (const int pitch : {73, 76, 81, 85}) {
      Note n;
      n.pitch = pitch;
      n.hand = Hand::Right;
      n.onsetSec = t + 0.033 * k++;
      n.offsetSec = t + 0.499;
      p.notes.push_back(n);
    }
  }
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  EXPECT_EQ(fingersOf(p, r, Hand::Right), (std::vector<int>{1, 2, 4, 5, 1, 2, 4, 5}));
  // Not a roll: the last key let go at once (a held note and a passing one), or wider than an
  // octave; these keep their chords one by one.
  const std::vector<Chord> chords = groupChords(p, Hand::Right);
  EXPECT_EQ(groupRolls(p, chords, 12).size(), 2u);
  EXPECT_EQ(groupRolls(p, chords, 11).size(), chords.size());
  Piece passing = p;
  passing.notes[3].offsetSec = passing.notes[3].onsetSec + 0.08;
  const std::vector<std::vector<Chord>> g = groupRolls(passing, groupChords(passing, Hand::Right), 12);
  ASSERT_EQ(g.size(), 5u);
  EXPECT_EQ(g[0].size(), 1u);
  EXPECT_EQ(g[4].size(), 4u);
}

TEST(Planner, BothHandsArePlannedIndependently) {
  Piece rh = line(cMajorUp(60, 2), Hand::Right);
  Piece lh = line(cMajorUp(48, 2), Hand::Left);
  Piece both = rh;
  both.notes.insert(both.notes.end(), lh.notes.begin(), lh.notes.end());
  PlanResult r = planFingering(both, Keyboard(), defaultHandModel());
  EXPECT_EQ(fingersOf(both, r, Hand::Right),
            fingersOf(rh, planFingering(rh, Keyboard(), defaultHandModel()), Hand::Right));
  EXPECT_EQ(fingersOf(both, r, Hand::Left),
            fingersOf(lh, planFingering(lh, Keyboard(), defaultHandModel()), Hand::Left));
  EXPECT_EQ(r.right.notes, 15);
  EXPECT_EQ(r.left.notes, 15);
}

TEST(Planner, UnknownHandNotesAreNotPlanned) {
  Piece p = line({60, 62, 64}, Hand::Unknown);
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  EXPECT_EQ(r.finger, (std::vector<int>{0, 0, 0}));
}

// --- exactness: the Viterbi optimum equals the brute-force minimum ----------------------------
struct RandomCase {
  std::vector<LineChord> chords;
};

RandomCase randomCase(std::mt19937& rng, const Keyboard& kb, Hand hand, bool withFixed,
                      bool withChords, int lowPitch = 55, int highPitch = 76) {
  std::uniform_int_distribution<int> len(2, 6), pitch(lowPitch, highPitch), size(1, withChords ? 3 : 1),
      fix(0, 6);
  std::uniform_real_distribution<double> dt(0.03, 0.6);
  Piece p;
  double t = 0.0;
  const int n = len(rng);
  for (int i = 0; i < n; ++i) {
    const int k = size(rng);
    for (int j = 0; j < k; ++j) {
      Note note;
      note.onsetSec = t + 0.001 * j;
      note.offsetSec = t + 0.2;
      note.pitch = pitch(rng);
      note.hand = hand;
      if (withFixed && fix(rng) == 6) note.finger = 1 + static_cast<int>(rng() % 5);
      p.notes.push_back(note);
    }
    t += dt(rng);
  }
  return {buildLineChords(p, hand, kb)};
}

double bruteForce(const std::vector<LineChord>& chords, const HandModel& hand,
                  const SpeedCostConfig& cfg) {
  std::vector<std::vector<ChordState>> options;
  for (const LineChord& c : chords) options.push_back(chordStates(c, hand, cfg));
  std::vector<ChordState> cur(chords.size());
  double best = std::numeric_limits<double>::infinity();
  std::function<void(std::size_t)> rec = [&](std::size_t i) {
    if (i == chords.size()) {
      best = std::min(best, pathCost(chords, cur, hand, cfg));
      return;
    }
    for (const ChordState& s : options[i]) {
      cur[i] = s;
      rec(i + 1);
    }
  };
  rec(0);
  return best;
}

void checkAgainstBruteForce(bool withFixed, bool withChords, bool stepwise = false) {
  std::mt19937 rng(withFixed * 2 + withChords + 12345 + stepwise * 7);
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  SpeedCostConfig cfg = defaultSpeedCostConfig();
  if (stepwise) {  // lines of steps around C4..E4: the tonic, phrase and fade terms all act
    cfg.thumbOnTonic = -1.5;
    cfg.phraseStart = 0.8;
    cfg.biasFullRatio = 1.1;
  }
  int compared = 0, tonics = 0, phrases = 0, carried = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const Hand h = iter % 2 ? Hand::Left : Hand::Right;
    RandomCase rc = stepwise ? randomCase(rng, kb, h, withFixed, withChords, 60, 64)
                             : randomCase(rng, kb, h, withFixed, withChords);
    for (const LineChord& c : rc.chords) {
      carried += c.carriedNote >= 0;
      phrases += c.phraseDir != 0;
      for (const LineNote& n : c.notes) tonics += n.tonic;
    }
    bool playable = true;
    for (const LineChord& c : rc.chords) playable &= !chordStates(c, hand, cfg).empty();
    if (!playable) continue;  // planFingering reduces such chords first; solveLine needs states
    double cost = 0.0;
    std::vector<ChordState> path = solveLine(rc.chords, hand, cfg, &cost);
    const double brute = bruteForce(rc.chords, hand, cfg);
    ASSERT_NEAR(cost, brute, 1e-6 * std::max(1.0, brute)) << "iteration " << iter;
    ASSERT_NEAR(pathCost(rc.chords, path, hand, cfg), cost, 1e-6 * std::max(1.0, cost));
    for (std::size_t i = 0; i < path.size(); ++i) {
      for (std::size_t k = 0; k < rc.chords[i].notes.size(); ++k) {
        const int fixed = rc.chords[i].notes[k].fixedFinger;
        if (fixed) {
          ASSERT_EQ(path[i].fingers[k], fixed);
        }
      }
    }
    ++compared;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(carried, 100) << "chords with a carried note (a note held over the chord before)";
  if (stepwise) {
    EXPECT_GT(tonics, 50);
    EXPECT_GT(phrases, 100);
  }
}

TEST(PlannerExactness, SingleNotesMatchBruteForce) { checkAgainstBruteForce(false, false); }
TEST(PlannerExactness, SingleNotesWithFixedFingersMatchBruteForce) { checkAgainstBruteForce(true, false); }
TEST(PlannerExactness, ChordsMatchBruteForce) { checkAgainstBruteForce(false, true); }
TEST(PlannerExactness, ChordsWithFixedFingersMatchBruteForce) { checkAgainstBruteForce(true, true); }
TEST(PlannerExactness, StepwiseLinesWithTonicAndPhraseTermsMatchBruteForce) {
  checkAgainstBruteForce(false, false, true);
  checkAgainstBruteForce(true, false, true);
}

// --- the terms beyond speed and bias ----------------------------------------------------------
TEST(Planner, TransitionBiasFadesAtABreakInTheLine) {
  const Keyboard kb;
  const HandModel& hand = defaultHandModel();
  SpeedCostConfig cfg = defaultSpeedCostConfig();
  cfg.speedWeight = 0.0;  // the bias alone
  cfg.biasFullRatio = 2.0;
  // Notes 0.1 s apart, then E4 -> F4 after `gap`: full up to 2 x 0.1 s, then 0.2 / gap.
  for (double gap : {0.1, 0.2, 0.4, 1.6}) {
    Piece p = line({62, 64}, Hand::Right, 0.1);
    Note n = p.notes.back();
    n.onsetSec += gap;
    n.offsetSec += gap;
    n.pitch = 65;
    p.notes.push_back(n);
    const std::vector<LineChord> c = buildLineChords(p, Hand::Right, kb);
    ASSERT_EQ(c.size(), 3u);
    ASSERT_NEAR(c[1].gapBeforeSec, 0.1, 1e-12);
    ChordState a = chordStates(c[1], hand, cfg)[2], b = chordStates(c[2], hand, cfg)[0];  // 3 -> 1
    SpeedCostConfig full = cfg;
    full.biasFullRatio = 1e6;
    const double unfaded = transitionCost(c[1], a, c[2], b, hand, full);
    ASSERT_GT(unfaded, 0.0);
    EXPECT_NEAR(transitionCost(c[1], a, c[2], b, hand, cfg), unfaded * std::min(1.0, 0.2 / gap), 1e-9)
        << gap;
  }
  // A slow line at an even pace keeps its biases in full: the fade is relative.
  const std::vector<LineChord> slow = buildLineChords(line({62, 64, 65}, Hand::Right, 1.0), Hand::Right, kb);
  ChordState a = chordStates(slow[1], hand, cfg)[2], b = chordStates(slow[2], hand, cfg)[0];
  SpeedCostConfig full = cfg;
  full.biasFullRatio = 1e6;
  EXPECT_DOUBLE_EQ(transitionCost(slow[1], a, slow[2], b, hand, cfg),
                   transitionCost(slow[1], a, slow[2], b, hand, full));
}

TEST(Planner, APhraseOpensAtTheEndAwayFromWhereItGoes) {
  const Keyboard kb;
  // Rising after a rest: opens on the thumb (right hand); falling: on the little finger.
  Piece p = line({60, 62, 64, 65, 67}, Hand::Right, 0.125);
  for (Note& n : p.notes) n.onsetSec += 1.0, n.offsetSec += 1.0;
  Piece q = line({79, 77, 76, 74, 72}, Hand::Right, 0.125);
  for (Note& n : q.notes) n.onsetSec += 3.0, n.offsetSec += 3.0;
  p.notes.insert(p.notes.end(), q.notes.begin(), q.notes.end());
  const auto chords = buildLineChords(p, Hand::Right, kb, 8.0, 0.4);
  ASSERT_EQ(chords.size(), 10u);
  EXPECT_EQ(chords[0].phraseDir, 1);
  EXPECT_EQ(chords[1].phraseDir, 0);
  EXPECT_EQ(chords[5].phraseDir, -1);
  PlanOptions opt;
  opt.speed.phraseStart = 2.0;
  const PlanResult r = planFingering(p, kb, defaultHandModel(), opt);
  EXPECT_EQ(r.finger[0], 1);
  EXPECT_EQ(r.finger[5], 5);
  // For the left hand, rising in pitch is falling in its line: it opens on the little finger.
  for (Note& n : p.notes) n.hand = Hand::Left, n.pitch -= 24;
  const PlanResult l = planFingering(p, kb, defaultHandModel(), opt);
  EXPECT_EQ(l.finger[0], 5);
  EXPECT_EQ(l.finger[5], 1);
}

TEST(Planner, TheTonicCountsOnlyInStepwiseMotion) {
  const Keyboard kb;
  // A C major scale, then a C major arpeggio: the scale's Cs are tonics, the arpeggio's are not.
  std::vector<int> pitches = cMajorUp(60, 1);
  for (int x : {64, 67, 72, 76, 79, 84}) pitches.push_back(x);
  const auto chords = buildLineChords(line(pitches, Hand::Right), Hand::Right, kb);
  ASSERT_EQ(chords.size(), pitches.size());
  EXPECT_TRUE(chords[0].notes[0].tonic);
  EXPECT_FALSE(chords[1].notes[0].tonic);  // D
  EXPECT_FALSE(chords[7].notes[0].tonic);  // the top C turns to the arpeggio: a third follows
  for (std::size_t i = 8; i < chords.size(); ++i) EXPECT_FALSE(chords[i].notes[0].tonic) << i;
}

// --- chords and span limits -----------------------------------------------------------------
TEST(Planner, ChordFingersFollowPitchOrderInBothHands) {
  Piece p;
  for (Hand h : {Hand::Right, Hand::Left}) {
    const int base = h == Hand::Right ? 60 : 48;
    for (int i = 0; i < 4; ++i) {
      for (int off : {0, 4, 7}) {
        Note n;
        n.onsetSec = i * 0.5;
        n.offsetSec = n.onsetSec + 0.4;
        n.pitch = base + off + (i % 2) * 5;
        n.hand = h;
        p.notes.push_back(n);
      }
    }
  }
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  for (std::size_t i = 0; i + 2 < p.notes.size(); i += 3) {
    const int a = r.finger[i], b = r.finger[i + 1], c = r.finger[i + 2];  // ascending pitch
    ASSERT_NE(a, 0);
    if (p.notes[i].hand == Hand::Right) {
      EXPECT_TRUE(a < b && b < c) << a << b << c;
    } else {
      EXPECT_TRUE(a > b && b > c) << a << b << c;
    }
  }
  EXPECT_EQ(r.right.spanViolations + r.left.spanViolations, 0);
}

TEST(Planner, NoChordStateBreaksAHardSpanLimit) {
  const HandModel& hand = defaultHandModel();
  const SpeedCostConfig cfg = defaultSpeedCostConfig();
  const Keyboard kb;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pitch(40, 90), size(2, 5);
  for (int iter = 0; iter < 500; ++iter) {
    Piece p;
    const int k = size(rng);
    for (int j = 0; j < k; ++j) {
      Note n;
      n.pitch = pitch(rng);
      n.offsetSec = 1.0;
      n.hand = iter % 2 ? Hand::Left : Hand::Right;
      p.notes.push_back(n);
    }
    std::vector<LineChord> chords = buildLineChords(p, p.notes[0].hand, kb);
    ASSERT_EQ(chords.size(), 1u);
    for (const ChordState& s : chordStates(chords[0], hand, cfg)) {
      for (int a = 0; a < s.size; ++a) {
        for (int b = a + 1; b < s.size; ++b) {
          ASSERT_LT(s.fingers[a], s.fingers[b]);
          ASSERT_LE(chords[0].notes[b].uMm - chords[0].notes[a].uMm,
                    hand.spanMaxMm[s.fingers[a] - 1][s.fingers[b] - 1] + 1e-9);
          // ... nor leaves the fingers between two of its fingers too little room.
          ASSERT_GE(chords[0].notes[b].uMm - chords[0].notes[a].uMm,
                    hand.chordMinSpanMm[s.fingers[a] - 1][s.fingers[b] - 1] - 1e-9);
        }
      }
    }
  }
}

// A run that ends before a leap ends on the finger at its end, as a teacher writes it:
// test_scales_all_keys.xml (pianoplayer), the right hand's two octaves of C major up to C6, then
// G major from G4. The top C6 was taken by the thumb: 5 then 1 an eleventh down was costed as a
// stretch of the whole hand (far beyond its widest span), where the hand is simply placed anew,
// as it is for the thumb taken on to G4.
TEST(Planner, ARunEndsOnItsLastFingerBeforeALeap) {
  const Keyboard kb;
  Piece p;
  double t = 0.0;
  for (int pitch : {60, 62, 64, 65, 67, 69, 71, 72, 74, 76, 77, 79, 81, 83, 84, 67, 69, 71, 72, 74, 76, 78, 79}) {
    test::addNote(p, pitch, t, t + 0.25, Hand::Right);
    t += 0.25;
  }
  const PlanResult r = planFingering(p, kb, defaultHandModel());
  EXPECT_EQ((std::vector<int>(r.finger.begin(), r.finger.begin() + 15)),
            (std::vector<int>{1, 2, 3, 1, 2, 3, 4, 1, 2, 3, 1, 2, 3, 4, 5}));
  EXPECT_EQ(r.finger[15], 1);  // G4
}

// A long finger is not sent beyond another that still holds its note. Clair de lune
// (piano-midi.de), 49.7 to 56 s, left hand: Bb2, then F3-Bb3-Eb4 held while Eb4 gives way to
// Db4. The plan took Db4 with the ring finger over the middle finger's held Bb3 (the wrist dived
// to reach it, and the free index folded into the middle finger); now the thumb, or a finger on
// the thumb's side of those holding, takes it.
TEST(Planner, ALongFingerIsNotSentBeyondAnotherThatHoldsItsNote) {
  const Keyboard kb;
  Piece p;
  auto add = [&](int pitch, double on, double off) { test::addNote(p, pitch, on, off, Hand::Left); };
  add(46, 0.075, 2.682);
  add(53, 0.486, 4.514);
  add(58, 0.486, 4.514);
  add(63, 0.486, 1.991);
  add(61, 1.991, 4.514);
  // (What follows, which the plan looks ahead to: Eb1-Eb2, then chords up at Eb4-F#4-Bb4.)
  add(27, 4.514, 6.965);
  add(39, 4.514, 6.965);
  add(65, 5.158, 6.965);
  add(66, 5.158, 6.582);
  add(70, 5.158, 6.582);
  add(63, 6.200, 6.582);
  add(66, 6.200, 6.933);
  add(70, 6.200, 6.933);
  const PlanResult r = planFingering(p, kb, defaultHandModel());
  ASSERT_EQ(r.finger.size(), 13u);
  const int f3 = r.finger[1], bb3 = r.finger[2], db4 = r.finger[4];
  for (int held : {f3, bb3}) {
    if (held == 1 || db4 == 1) continue;
    EXPECT_LT(db4, held) << "Db4 with " << db4 << " beyond the held note's finger " << held;
  }
}

// Chords whose close keys the plan gave to fingers with another between them, which no hand
// fits between them (the middle finger folded under between 4 and 2 on a whole tone): Chopin's
// op. 10 no. 3 (the score MIDI file of the ASAP performances, 51.8 s), the left hand's
// C#3-E3-F#3-Bb3 after G#3, struck twice, was 5-4-2-1 and then 5-3-2-1; the menuet's Eb3-F#3-Ab3
// was 5-4-2. Both now take the middle finger, as a teacher writes them.
TEST(Planner, ChordFingersLeaveTheFingersBetweenThemRoom) {
  const Keyboard kb;
  {
    Piece p;
    auto add = [&](int pitch, double on, double off) { test::addNote(p, pitch, on, off, Hand::Left); };
    add(56, 0.0, 0.39);
    for (double on : {0.394, 0.789}) {
      for (int pitch : {49, 52, 54, 58}) add(pitch, on, on + 0.39);
    }
    const PlanResult r = planFingering(p, kb, defaultHandModel());
    EXPECT_EQ((std::vector<int>(r.finger.begin() + 1, r.finger.begin() + 5)), (std::vector<int>{5, 3, 2, 1}));
    EXPECT_EQ((std::vector<int>(r.finger.begin() + 5, r.finger.end())), (std::vector<int>{5, 3, 2, 1}));
  }
  {
    Piece p;
    for (int pitch : {51, 54, 56}) test::addNote(p, pitch, 0.0, 0.4, Hand::Left);
    const PlanResult r = planFingering(p, kb, defaultHandModel());
    // Not 5-4-2: the ring finger on F#3 a whole tone from the index's Ab3.
    EXPECT_FALSE(r.finger[1] == 4 && r.finger[2] == 2) << r.finger[0] << r.finger[1] << r.finger[2];
  }
  {
    // The menuet (piano-midi.de), 197.5 to 199.8 s, left hand: from E2 up to D5+E5 and back down
    // to E3 and E2. Not thumb and little finger on the whole tone, which would leave the three
    // fingers between them no room (the thumb slips under the index finger only).
    Piece p;
    auto add = [&](int pitch, double on, double off) { test::addNote(p, pitch, on, off, Hand::Left); };
    add(40, 0.0, 0.386);
    add(74, 0.766, 1.145);
    add(76, 0.766, 1.145);
    add(52, 1.520, 2.267);
    add(40, 2.084, 2.267);
    const PlanResult r = planFingering(p, kb, defaultHandModel());
    EXPECT_FALSE(r.finger[1] == 5 && r.finger[2] == 1) << r.finger[1] << "-" << r.finger[2];
    EXPECT_GT(r.finger[1], r.finger[2]);
  }
}

// Within a chord, a pair of fingers stretched beyond its comfortable span costs
// chordStretchWeight per semitone width of the excess: the octave C4+C5 with thumb and middle
// finger (comfortable to about ten semitones) costs that much more than with thumb and little
// finger (comfortable to thirteen), over what it costs without the term.
TEST(Planner, AChordStretchedBeyondItsComfortableSpanCostsPerSemitone) {
  const HandModel& hand = defaultHandModel();
  Piece p;
  for (int pitch : {60, 72}) {
    Note n;
    n.pitch = pitch;
    n.offsetSec = 1.0;
    n.hand = Hand::Right;
    p.notes.push_back(n);
  }
  const std::vector<LineChord> chords = buildLineChords(p, Hand::Right, Keyboard());
  ASSERT_EQ(chords.size(), 1u);
  const double span = chords[0].notes[1].uMm - chords[0].notes[0].uMm;
  ASSERT_GT(span, hand.spanComfortMm[0][2]);
  ASSERT_LE(span, hand.spanComfortMm[0][4]);
  auto costOf = [&](const SpeedCostConfig& cfg, int a, int b) {
    for (const ChordState& s : chordStates(chords[0], hand, cfg)) {
      if (s.fingers[0] == a && s.fingers[1] == b) return static_cast<double>(s.nodeCost);
    }
    ADD_FAILURE() << "no state " << a << "+" << b;
    return 0.0;
  };
  SpeedCostConfig off = defaultSpeedCostConfig();
  off.chordStretchWeight = 0.0;
  SpeedCostConfig on = off;
  on.chordStretchWeight = 3.0;
  const double extra = (costOf(on, 1, 3) - costOf(on, 1, 5)) - (costOf(off, 1, 3) - costOf(off, 1, 5));
  EXPECT_NEAR(extra, 3.0 * (span - hand.spanComfortMm[0][2]) / (164.5 / 12.0), 1e-4);
  EXPECT_GT(defaultSpeedCostConfig().chordStretchWeight, 0.0);
}

// On the corpus scores, no octave on two keys is taken by a pair of fingers stretched beyond
// their comfortable span where the thumb and little finger span it comfortably (octaves with
// the thumb and middle finger: the hand reaches them least surely).
TEST(Planner, CorpusChordsAreSpannedComfortablyWhereTheyCanBe) {
  KENBAN_REQUIRE_CORPUS(dir);
  const HandModel& hand = defaultHandModel();
  const Keyboard kb;
  int chordsSeen = 0, stretched = 0;
  for (const char* sub : {"scores/piano-midi.de", "performances"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir / sub)) {
      if (!e.is_regular_file() || e.path().extension() != ".mid") continue;
      if (std::string(sub) == "performances" && e.path().filename() != "midi_score.mid") continue;
      Result<midi::SmfFile> smf = midi::readSmfFile(e.path());
      ASSERT_TRUE(smf.ok()) << e.path();
      Piece piece = midi::smfToPiece(smf.value());
      assignHands(piece);
      const PlanResult r = planFingering(piece, kb, hand);
      for (Hand h : {Hand::Right, Hand::Left}) {
        for (const LineChord& c : buildLineChords(piece, h, kb)) {
          std::vector<std::pair<double, int>> fs;  // (u, finger) of the fingered notes
          for (const LineNote& n : c.notes) {
            if (r.finger[n.noteIndex] > 0) fs.push_back({n.uMm, r.finger[n.noteIndex]});
          }
          if (fs.size() < 2) continue;
          ++chordsSeen;
          std::sort(fs.begin(), fs.end());
          const double width = fs.back().first - fs.front().first;
          const int lo = std::min(fs.front().second, fs.back().second), hi = std::max(fs.front().second, fs.back().second);
          // An octave or more on two keys with a pair beyond its comfortable span, though thumb
          // and little finger span it comfortably. (Narrower chords may take a stretched pair
          // where other voices hold the thumb: 2-5 sixths in Bach.)
          constexpr double kOctaveMm = 164.5;
          if (fs.size() == 2 && width >= kOctaveMm - 1e-6 && width > hand.spanComfortMm[lo - 1][hi - 1] + 1e-6 &&
              width <= hand.spanComfortMm[0][4]) {
            ++stretched;
            ADD_FAILURE() << e.path().filename() << ": " << spellPitch(piece.notes[c.notes.front().noteIndex].pitch)
                          << " chord fingered " << lo << "-" << hi << " over " << width << " mm";
          }
        }
      }
    }
  }
  EXPECT_GT(chordsSeen, 1000);
  EXPECT_EQ(stretched, 0);
}

// A finger taken to another key while its note still sounds costs heldFinger per second the
// note is cut short (up to heldFingerCapSec); the same move after the note ends costs nothing
// more, and neither does another finger.
TEST(Planner, AFingerLeavingASoundingNoteCostsPerSecondCutShort) {
  const HandModel& hand = defaultHandModel();
  auto chordsFor = [](double firstOffset) {
    Piece p;
    test::addNote(p, 60, 0.0, firstOffset);
    test::addNote(p, 64, 0.5, 1.0);
    return buildLineChords(p, Hand::Right, Keyboard());
  };
  ChordState s1, s2, s3;
  s1.size = s2.size = s3.size = 1;
  s1.fingers[0] = 2;
  s2.fingers[0] = 2;
  s3.fingers[0] = 3;
  SpeedCostConfig cfg = defaultSpeedCostConfig();
  ASSERT_GT(cfg.heldFinger, 0.0);
  cfg.heldFinger = 2.0;
  cfg.heldFingerCapSec = 1.0;
  for (double off : {0.5, 0.8, 3.0}) {
    SCOPED_TRACE(off);
    const std::vector<LineChord> held = chordsFor(off), released = chordsFor(0.5);
    ASSERT_EQ(held.size(), 2u);
    // C4 still sounding is E4's carried note: the index keeps it while the middle finger plays
    // E4 (a state saying otherwise is no path), and cannot while it plays E4 itself.
    ASSERT_EQ(held[1].carriedNote, off > 0.5 ? 0 : -1);
    ChordState s3held = s3;
    s3held.carried = held[1].carriedNote >= 0 ? 2 : 0;
    const double cut = std::min(off - 0.5, 1.0);
    EXPECT_NEAR(transitionCost(held[0], s1, held[1], s2, hand, cfg) -
                    transitionCost(released[0], s1, released[1], s2, hand, cfg),
                2.0 * cut, 1e-9);
    EXPECT_NEAR(transitionCost(held[0], s1, held[1], s3held, hand, cfg),
                transitionCost(released[0], s1, released[1], s3, hand, cfg), 1e-12);
    if (held[1].carriedNote >= 0) {
      EXPECT_EQ(transitionCost(held[0], s1, held[1], s3, hand, cfg), std::numeric_limits<double>::infinity());
      ChordState s2held = s2;
      s2held.carried = 2;
      EXPECT_EQ(transitionCost(held[0], s1, held[1], s2held, hand, cfg), std::numeric_limits<double>::infinity());
    }
  }
}

// Chopin, Etude op. 10 no. 3, bar 4 (the ASAP score at 6.0 s), right hand: G#3-E4-G#4 struck
// together, the melody's G#4 held over the inner voice's B3, G#3, B3, G#3. The melody keeps its
// finger over every chord while it sounds (the held-note terms see one chord ahead; the carried
// note the rest): no later chord takes that finger, crosses two long fingers over it, or
// stands beyond the pair's widest span from it. (A path seeing only the next chord played the
// melody with 4 and the second G#3 with 2, an octave from it: the melody was let go.)
TEST(Planner, AMelodyNoteHeldOverTheInnerVoiceKeepsItsFinger) {
  const HandModel& hand = defaultHandModel();
  const Keyboard kb;
  Piece p;
  test::addNote(p, 56, 0.500005, 0.925005);
  test::addNote(p, 64, 0.500005, 2.210720);
  test::addNote(p, 68, 0.500005, 2.639292);
  test::addNote(p, 59, 0.928576, 1.353577);
  test::addNote(p, 56, 1.357148, 1.782148);
  test::addNote(p, 59, 1.785720, 2.210720);
  test::addNote(p, 56, 2.214291, 2.639292);
  const PlanResult r = planFingering(p, kb, hand);
  const int melody = r.finger[2];
  ASSERT_GE(melody, 1);
  const double uMelody = kb.lateralMm(68);
  for (std::size_t i = 3; i < p.notes.size(); ++i) {
    SCOPED_TRACE(i);
    const int f = r.finger[i];
    ASSERT_GE(f, 1);
    EXPECT_NE(f, melody);
    const double span = (f > melody ? 1.0 : -1.0) * (kb.lateralMm(p.notes[i].pitch) - uMelody);
    if (f > 1 && melody > 1) {
      EXPECT_GE(span, 0.0) << "two long fingers crossing";
    }
    EXPECT_LE(span, hand.spanMaxMm[std::min(f, melody) - 1][std::max(f, melody) - 1]);
  }
}

TEST(Planner, AChordWiderThanTheHandIsReducedAndReported) {
  // C3 E3 G3 C4 E4 G4 C5 in one hand: seven keys over two octaves.
  Piece p;
  for (int off : {0, 4, 7, 12, 16, 19, 24}) {
    Note n;
    n.pitch = 48 + off;
    n.offsetSec = 1.0;
    n.hand = Hand::Right;
    p.notes.push_back(n);
  }
  const HandModel& hand = defaultHandModel();
  PlanResult r = planFingering(p, Keyboard(), hand);
  EXPECT_GT(r.right.unfingered, 0);
  EXPECT_EQ(static_cast<std::size_t>(r.right.unfingered), r.notesOfConcern.size());
  EXPECT_EQ(r.finger.back(), 5);  // the top voice is kept, with the little finger
  // What was kept fits in the hand.
  const Keyboard kb;
  double lo = 1e9, hi = -1e9;
  for (std::size_t i = 0; i < p.notes.size(); ++i) {
    if (!r.finger[i]) continue;
    lo = std::min(lo, kb.lateralMm(p.notes[i].pitch));
    hi = std::max(hi, kb.lateralMm(p.notes[i].pitch));
  }
  EXPECT_LE(hi - lo, hand.spanMaxMm[0][4]);
  EXPECT_EQ(r.right.spanViolations, 0);
}

TEST(Planner, RepeatedPitchInAChordGetsOneFinger) {
  Piece p;
  for (int pitch : {60, 64, 64}) {
    Note n;
    n.pitch = pitch;
    n.offsetSec = 1.0;
    n.hand = Hand::Right;
    p.notes.push_back(n);
  }
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  EXPECT_NE(r.finger[1], 0);
  EXPECT_EQ(r.finger[1], r.finger[2]);
  EXPECT_LT(r.finger[0], r.finger[1]);
}

// --- fixed fingers ----------------------------------------------------------------------------
TEST(Planner, FixedFingersAreConstraintsThePathPassesThrough) {
  Piece p = line(cMajorUp(60, 1), Hand::Right);
  p.notes[3].finger = 4;  // F with 4: then the thumb must come later
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  EXPECT_EQ(r.finger[3], 4);
  PlanResult free = planFingering(line(cMajorUp(60, 1), Hand::Right), Keyboard(), defaultHandModel());
  EXPECT_NE(free.finger[3], 4);  // the constraint changed the plan, so it was really applied
  EXPECT_GE(r.right.cost, free.right.cost);
}

TEST(Planner, TheThumbAvoidsBlackKeysInAScaleWithSharps) {
  // D major, right hand, two octaves: the textbook keeps the thumb on D and G.
  const int steps[7] = {0, 2, 4, 5, 7, 9, 11};
  std::vector<int> pitches;
  for (int o = 0; o < 2; ++o) {
    for (int s : steps) pitches.push_back(62 + 12 * o + s);
  }
  pitches.push_back(86);
  Piece p = line(pitches, Hand::Right);
  PlanResult r = planFingering(p, Keyboard(), defaultHandModel());
  for (std::size_t i = 0; i < pitches.size(); ++i) {
    if (Keyboard::isBlack(pitches[i])) {
      EXPECT_NE(r.finger[i], 1) << spellPitch(pitches[i]);
    }
  }
}

// --- the cost config ------------------------------------------------------------------------
TEST(SpeedCostConfig, TheShippedFileIsTheDefault) {
  Result<SpeedCostConfig> c =
      loadSpeedCostConfig(test::sourceDir() / "config" / "costs" / "speed.toml");
  ASSERT_TRUE(c.ok()) << c.error().toString();
  const SpeedCostConfig d = defaultSpeedCostConfig();
  EXPECT_EQ(c->up, d.up);
  EXPECT_EQ(c->down, d.down);
  EXPECT_EQ(c->fingerUse, d.fingerUse);
  EXPECT_EQ(c->thumbOnBlack, d.thumbOnBlack);
  EXPECT_EQ(c->minDtSec, d.minDtSec);
  // And the file really sets values (a default-constructed config has empty tables).
  EXPECT_NE(d.up, SpeedCostConfig{}.up);
}

TEST(SpeedCostConfig, BadFilesNameTheLineAndTheProblem) {
  struct Case {
    const char* text;
    int line;
    const char* needle;
  };
  const Case cases[] = {
      {"[speed]\nweight = -1\n", 2, "out of range"},
      {"[speed]\nwieght = 1\n", 2, "unknown key 'wieght'"},
      {"[bias]\nup = [[1,2,3,4,5]]\n", 2, "5 rows"},
      {"[keys]\n\nfinger_use = [0, 0, \"x\", 0, 0]\n", 3, "must be a number"},
      {"[spans]\ncrossing_comfort_mm = [0, 80, 0, 0, 0]\ncrossing_max_mm = 60\n", 3, "greater than"},
      {"[speed\nweight = 1\n", 1, ""},
      {"[nonsense]\n", 1, "unknown key"},
  };
  for (const Case& c : cases) {
    Result<SpeedCostConfig> r = parseSpeedCostConfig(c.text, "bad.toml");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().line.value_or(-1), c.line) << c.text << " -> " << r.error().toString();
    EXPECT_NE(r.error().toString().find("bad.toml:" + std::to_string(c.line)), std::string::npos)
        << r.error().toString();
    EXPECT_NE(r.error().message.find(c.needle), std::string::npos) << r.error().toString();
  }
}

}  // namespace
}  // namespace kenban
