// Sharing out chords wider than a hand: a note the other hand takes.
//
// A chord of one hand wider than the hand spans comfortably (thumb to little finger, the hand
// model's comfortable span) gives its inner outer note (the left hand's top, the right hand's
// bottom) to the other hand, as a teacher marks "r.h." over the top of a left-hand tenth, where
// the other hand can take it without strain:
//  - the note has no fixed finger (a fingering from the file keeps its hand);
//  - without it, the chord is within the hand's comfortable span;
//  - it lies beyond the other hand's notes on the side facing this hand (below all of the right
//    hand's notes struck with it, held at its onset or struck while it sounds; above the left
//    hand's), so the hands do not cross;
//  - with the other hand's chord at that onset it makes at most five notes;
//  - every note the other hand strikes within nearSec of it lies within that hand's comfortable
//    span of it (so its chord there does too), so that the other hand does not leap to take it.
// Where that does not hold, the note stays: the plan and the motion report it if it is beyond
// the hand.
#pragma once
#include <vector>

#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "music/piece.h"

namespace kenban {

struct HandShareOptions {
  double nearSec = 0.5;  // the other hand's notes struck this close in time count
};

// Moves such notes to the other hand (Note::hand) and returns their indices, in onset order.
std::vector<int> shareWideChords(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                                 const HandShareOptions& options = {});

}  // namespace kenban
