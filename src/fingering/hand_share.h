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
  // Rolling (rollWideChords): chords spanning more than the comfortable span plus this share of
  // the way to the maximum; each note struck rollStepSec after the one below it.
  double rollBeyondShare = 0.75;
  double rollStepSec = 0.035;
};

// Moves such notes to the other hand (Note::hand) and returns their indices, in onset order.
std::vector<int> shareWideChords(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                                 const HandShareOptions& options = {});

// Rolling what no hand takes: a chord of three keys or more that still spans nearly the hand's
// whole stretch (more than the comfortable thumb-little span plus rollBeyondShare of the way to
// the maximum) is rolled from the bottom, as a teacher marks an arpeggio sign over a tenth with
// a note inside for a hand that cannot hold it: each key is struck rollStepSec after the one
// below it (at most half its length late, and before the hand's next chord), and held to its
// written end. A hand at full stretch has no finger to spare for the keys between; rolled, it
// strikes the bass and moves on to the top. Not where a note of the chord has a fixed finger.
// The piece is sorted again (onset, then pitch), and the indices in `keep` follow their notes;
// `writtenOnsetSec` (where given, and where a chord was rolled) gets each note's onset as
// written, in the new order. Returns the chords rolled (each its keys' notes, bottom first), in
// onset order.
std::vector<std::vector<int>> rollWideChords(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                                             std::vector<int>* keep = nullptr,
                                             const HandShareOptions& options = {},
                                             std::vector<double>* writtenOnsetSec = nullptr);

// Both, as the plan and the session use them: chords shared out, then those still too wide
// rolled. The indices are those of the piece as it ends up.
struct HandShare {
  std::vector<int> taken;   // notes the other hand takes
  std::vector<std::vector<int>> rolled;  // chords rolled, each bottom first
  // Each note's onset as written (what a player is judged against), where a chord was rolled;
  // else empty.
  std::vector<double> writtenOnsetSec;
};
HandShare shareAndRoll(Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                       const HandShareOptions& options = {});

}  // namespace kenban
