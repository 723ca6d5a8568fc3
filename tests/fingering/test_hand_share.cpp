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

}  // namespace
}  // namespace kenban
