// Sharing out chords wider than a hand: the other hand takes the inner outer note where it can
// without crossing, crowding or leaping, and nowhere else.
#include <gtest/gtest.h>

#include "fingering/hand_share.h"
#include "hand/hand_model.h"
#include "keyboard/keyboard.h"

namespace kenban {
namespace {

Note note(int pitch, Hand hand, double on, double off, int finger = 0) {
  Note n;
  n.pitch = pitch;
  n.hand = hand;
  n.onsetSec = on;
  n.offsetSec = off;
  n.finger = finger;
  return n;
}

std::vector<int> share(Piece& p) { return shareWideChords(p, Keyboard{}, defaultHandModel()); }

// prelude.mid at 5.254 s: the left hand's F2-C3-A3 (a tenth) under the right hand's C4+G4.
Piece prelude() {
  Piece p;
  p.notes = {note(41, Hand::Left, 1.0, 2.0), note(48, Hand::Left, 1.0, 2.0), note(57, Hand::Left, 1.0, 2.5),
             note(60, Hand::Right, 1.0, 2.0), note(67, Hand::Right, 1.0, 1.2), note(65, Hand::Right, 1.2, 1.4)};
  return p;
}

TEST(HandShare, TheRightHandTakesTheTopOfALeftHandTenth) {
  Piece p = prelude();
  EXPECT_EQ(share(p), std::vector<int>{2});
  EXPECT_EQ(p.notes[2].hand, Hand::Right);
  for (int i : {0, 1}) EXPECT_EQ(p.notes[i].hand, Hand::Left);
  for (int i : {3, 4, 5}) EXPECT_EQ(p.notes[i].hand, Hand::Right);
}

TEST(HandShare, TheLeftHandTakesTheBottomOfARightHandTenth) {
  Piece p;
  p.notes = {note(60, Hand::Right, 1.0, 2.0), note(69, Hand::Right, 1.0, 2.0), note(76, Hand::Right, 1.0, 2.0),
             note(53, Hand::Left, 1.0, 2.0)};
  EXPECT_EQ(share(p), std::vector<int>{0});
  EXPECT_EQ(p.notes[0].hand, Hand::Left);
}

TEST(HandShare, ChordsAHandSpansStayWhole) {
  Piece p;
  // An octave and a ninth with a note inside (within the medium hand's comfortable 184.6 mm: the
  // octave 164.5 mm; a ninth on white keys is 188 mm, beyond it, so C-C only).
  p.notes = {note(48, Hand::Left, 1.0, 2.0), note(55, Hand::Left, 1.0, 2.0), note(60, Hand::Left, 1.0, 2.0),
             note(64, Hand::Right, 1.0, 2.0)};
  EXPECT_TRUE(share(p).empty());
}

TEST(HandShare, NoNoteIsTakenWhereTheHandsWouldCrossCrowdOrLeap) {
  {  // the right hand strikes a note below it at the same time
    Piece p = prelude();
    p.notes.push_back(note(55, Hand::Right, 1.0, 1.5));
    EXPECT_TRUE(share(p).empty());
  }
  {  // the right hand holds a key below it
    Piece p = prelude();
    p.notes.push_back(note(55, Hand::Right, 0.5, 1.5));
    EXPECT_TRUE(share(p).empty());
  }
  {  // the right hand goes below it while it sounds
    Piece p = prelude();
    p.notes.push_back(note(56, Hand::Right, 1.8, 1.9));
    EXPECT_TRUE(share(p).empty());
  }
  {  // the right hand plays far above just before (more than its comfortable span away)
    Piece p = prelude();
    p.notes.push_back(note(84, Hand::Right, 0.7, 0.8));
    EXPECT_TRUE(share(p).empty());
  }
  {  // ... or just after
    Piece p = prelude();
    p.notes.push_back(note(84, Hand::Right, 1.4, 1.5));
    EXPECT_TRUE(share(p).empty());
  }
  {  // the right hand already plays five notes there
    Piece p = prelude();
    for (int pitch : {62, 64, 69}) p.notes.push_back(note(pitch, Hand::Right, 1.0, 1.5));
    EXPECT_TRUE(share(p).empty());
  }
  {  // far enough away in time, the right hand's high notes do not count
    Piece p = prelude();
    p.notes.push_back(note(84, Hand::Right, 0.2, 0.3));
    EXPECT_EQ(share(p), std::vector<int>{2});
  }
}

TEST(HandShare, AFixedFingerOrAChordStillTooWideKeepsItsHand) {
  {
    Piece p = prelude();
    p.notes[2].finger = 1;
    EXPECT_TRUE(share(p).empty());
  }
  {  // F2-A3 and C5 above: without C5 the chord is still a tenth
    Piece p;
    p.notes = {note(41, Hand::Left, 1.0, 2.0), note(57, Hand::Left, 1.0, 2.0), note(72, Hand::Left, 1.0, 2.0),
               note(76, Hand::Right, 1.0, 2.0)};
    EXPECT_TRUE(share(p).empty());
  }
}

// --- rolling -------------------------------------------------------------------------------------

std::vector<std::vector<int>> roll(Piece& p, std::vector<int>* keep = nullptr, std::vector<double>* written = nullptr) {
  return rollWideChords(p, Keyboard{}, defaultHandModel(), keep, {}, written);
}

// prelude.mid at 52.799 s: the left hand's A3-E4-C5 (a tenth, 211.5 mm, with a note inside),
// which the right hand, playing E5+E6 above it, cannot take. Rolled from the bottom: E4 35 ms
// after A3, C5 35 ms after that, each held to its written end; the piece sorted again.
TEST(HandShare, ATenthWithANoteInsideThatNoHandTakesIsRolledFromTheBottom) {
  Piece p;
  p.notes = {note(57, Hand::Left, 1.0, 2.0), note(64, Hand::Left, 1.0, 2.0), note(72, Hand::Left, 1.0, 2.0),
             note(76, Hand::Right, 1.0, 1.5), note(88, Hand::Right, 1.0, 1.5), note(74, Hand::Right, 1.05, 1.5)};
  std::vector<int> keep = {3, 5};
  std::vector<double> written;
  const std::vector<std::vector<int>> rolled = roll(p, &keep, &written);
  ASSERT_EQ(rolled.size(), 1u);
  // Sorted: A3, E5, E6 at 1.0; E4 at 1.035; D5 at 1.05; C5 at 1.07.
  const std::vector<int> pitches = {57, 76, 88, 64, 74, 72};
  for (std::size_t i = 0; i < pitches.size(); ++i) EXPECT_EQ(p.notes[i].pitch, pitches[i]) << i;
  EXPECT_EQ(rolled[0], (std::vector<int>{0, 3, 5}));
  EXPECT_DOUBLE_EQ(p.notes[3].onsetSec, 1.035);
  EXPECT_DOUBLE_EQ(p.notes[5].onsetSec, 1.07);
  for (int i : {0, 3, 5}) EXPECT_DOUBLE_EQ(p.notes[static_cast<std::size_t>(i)].offsetSec, 2.0);
  EXPECT_EQ(keep, (std::vector<int>{1, 4}));  // E5 and D5 where they are now
  ASSERT_EQ(written.size(), p.notes.size());
  const std::vector<double> was = {1.0, 1.0, 1.0, 1.0, 1.05, 1.0};
  for (std::size_t i = 0; i < was.size(); ++i) EXPECT_DOUBLE_EQ(written[i], was[i]) << i;
}

TEST(HandShare, ChordsTheHandHoldsAreNotRolled) {
  {  // a ninth with a note inside (C3-G3-D4, 211.5 - 23.5 = 188 mm): held at once
    Piece p;
    p.notes = {note(48, Hand::Left, 1.0, 2.0), note(55, Hand::Left, 1.0, 2.0), note(62, Hand::Left, 1.0, 2.0)};
    EXPECT_TRUE(roll(p).empty());
  }
  {  // F#2-B2-A3 (203.1 mm, the prelude's chord the hand reaches whole)
    Piece p;
    p.notes = {note(42, Hand::Left, 1.0, 2.0), note(47, Hand::Left, 1.0, 2.0), note(57, Hand::Left, 1.0, 2.0)};
    EXPECT_TRUE(roll(p).empty());
  }
  {  // a tenth alone: the thumb and the little finger reach it
    Piece p;
    p.notes = {note(57, Hand::Left, 1.0, 2.0), note(72, Hand::Left, 1.0, 2.0)};
    EXPECT_TRUE(roll(p).empty());
  }
  {  // a fingering from the file: the hand holds it, so it says
    Piece p;
    p.notes = {note(57, Hand::Left, 1.0, 2.0, 5), note(64, Hand::Left, 1.0, 2.0, 2), note(72, Hand::Left, 1.0, 2.0, 1)};
    EXPECT_TRUE(roll(p).empty());
    EXPECT_DOUBLE_EQ(p.notes[2].onsetSec, 1.0);
  }
}

// A short chord rolls within its notes' first halves, and before the hand's next chord.
TEST(HandShare, ARolledChordStaysWithinItsNotesAndBeforeTheNextChord) {
  Piece p;
  p.notes = {note(60, Hand::Right, 1.0, 1.1), note(64, Hand::Right, 1.0, 1.04), note(67, Hand::Right, 1.0, 1.1),
             note(76, Hand::Right, 1.0, 1.1), note(74, Hand::Right, 1.1, 1.3)};
  ASSERT_EQ(roll(p).size(), 1u);
  // C4-E4-G4-E5 (235 mm): E4 by 20 ms (half of its 40), G4 by 50 ms (half the way to the next
  // chord), E5 by 50 ms.
  auto at = [&](int pitch) {
    for (const Note& n : p.notes) {
      if (n.pitch == pitch) return n.onsetSec;
    }
    return -1.0;
  };
  EXPECT_DOUBLE_EQ(at(60), 1.0);
  EXPECT_DOUBLE_EQ(at(64), 1.02);
  EXPECT_DOUBLE_EQ(at(67), 1.05);
  EXPECT_DOUBLE_EQ(at(76), 1.05);
  EXPECT_DOUBLE_EQ(at(74), 1.1);
}

}  // namespace
}  // namespace kenban
