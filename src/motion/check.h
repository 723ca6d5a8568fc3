// Checks of planned motion: does the hand really play the keys? Measured from the frames alone
// (forward kinematics of each frame), independently of how the motion was made.
#pragma once

#include <algorithm>
#include <span>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "keyboard/keyboard.h"
#include "motion/motion.h"
#include "music/piece.h"

namespace kenban {

struct MotionCheckConfig {
  double pressedShare = 0.8;   // key-press accuracy: pressed at least this share of the travel
  double downShare = 0.5;      // frame F1: a key counts as down when pressed this far
  double speedFlagMps = 4.0;   // lateral hand speed flagged above this
  std::size_t maxListed = 20;  // examples kept per kind of problem
  // Causes of missed key-frames: within edgeSec of a note's onset or offset; within
  // fingerMoveSec before the note's finger strikes its next note.
  double edgeSec = 0.02;
  double fingerMoveSec = 0.06;
  std::size_t heldListed = 5;  // held notes listed with the most time let go early
};

struct MotionCheckReport {
  // Key-press accuracy: at the first frame at or after each note-on, the assigned finger's pad
  // is on the key (laterally within its strikable width, in its depth range) and pressed at
  // least pressedShare of the key's travel.
  int notes = 0;
  int notesAccurate = 0;
  std::vector<std::string> inaccurate;
  // Frame-level key-press F1 (as RoboPianist measures it): per frame, the keys pressed by any pad
  // against the keys of the notes sounding, averaged over the frames where either is non-empty.
  double f1 = 1.0;
  double precision = 1.0;
  double recall = 1.0;
  int framesScored = 0;
  // The most frame F1 any motion of these hands could reach: per frame, each hand holds at most
  // five of its sounding keys, within its widest span (thumb to little finger, plus a white
  // key's width for where the pads lie on their keys), and presses nothing else; and a key is
  // held at most until its hand strikes a key beyond that span from it, or the same key again
  // (let go, a key sounds again when pressed). A bound, not a target: where it is low the piece
  // holds more keys in one hand than a hand can, or holds keys (as the pedal would) while the
  // hand plays far from them.
  double f1Bound = 1.0;
  // Key-frames missed (a note's key not down in a frame where the note sounds), by cause, first
  // that applies: the key is struck again soon (it comes up first); the note's finger moves to
  // its next note (it strikes it within fingerMoveSec, or already while this note sounds); the
  // note's first or last edgeSec; else the hand moved on and the held key was let go early.
  long keyFramesExpected = 0;
  long missedRestrike = 0, missedFingerMoves = 0, missedEdges = 0, missedLetGo = 0;
  // The notes that lose the most time to being let go early, with the time.
  std::vector<std::string> letGoNotes;
  // Frames (x hands) with a parameter that is not a finite number: the hand is not drawn
  // there, and the frame counts for nothing else.
  long nonFiniteFrames = 0;
  std::vector<std::string> nonFiniteExamples;
  // Joints outside their range (frames x joints), finger capsules overlapping (frames x pairs),
  // pads below a key's top over a key the finger is not playing (frames x fingers).
  long jointViolations = 0;
  // Collisions: capsules of two fingers overlapping, except where the thumb passes under a
  // finger with vertical clearance: at every overlap, the thumb's axis lies below the finger's
  // by at least the larger of the two radii (the thumb is under the finger's core, touching its
  // underside, not beside it or through it). Those are counted apart (frames x fingers).
  long collisions = 0;
  long thumbUnderContacts = 0;
  long accidentalPresses = 0;
  std::vector<std::string> jointExamples, collisionExamples, accidentalExamples;
  // Peak lateral wrist speed per hand (m/s) and the notes near which it exceeds speedFlagMps.
  double peakSpeedRightMps = 0.0;
  double peakSpeedLeftMps = 0.0;
  std::vector<std::string> fastNotes;

  double accuracy() const { return notes ? static_cast<double>(notesAccurate) / notes : 1.0; }
};

MotionCheckReport checkMotion(const Piece& piece, std::span<const int> fingers,
                              const Keyboard& keyboard, const HandModel& hand, const Motion& motion,
                              const MotionCheckConfig& config = {});

// The rule for a thumb passing under a finger: where a capsule of the thumb (radius thumbRadiusMm)
// and one of the finger come close, with c = segmentClosest(thumb segment, finger segment), the
// thumb's nearest point lies below the finger's by at least the larger radius (and marginMm).
inline bool thumbPassesUnder(const SegmentClosest& c, double thumbRadiusMm, double fingerRadiusMm,
                             double marginMm = 0.0) {
  return c.onQ.z - c.onP.z >= std::max(thumbRadiusMm, fingerRadiusMm) + marginMm;
}

// The key whose strikable surface lies under the point (x, y) in the keyboard frame, or -1.
int keyUnder(const Keyboard& keyboard, double xMm, double yMm);

}  // namespace kenban
