// What the player is expected to play: the piece's notes of the hands being practised, grouped
// into chords (both hands together, since a player's notes carry no hand), with bars and beats.
// Sections: hands to play, expected notes and chords, building.
#pragma once
#include <cstdint>
#include <vector>

#include "music/piece.h"

namespace kenban::follow {

// --- hands to play ------------------------------------------------------------------------------
// Which hands the player plays; the other hand's notes are not expected (shown or played for them).
enum class HandsToPlay : std::uint8_t { Both, Right, Left };

const char* handsToPlayName(HandsToPlay hands);  // "both", "right", "left"

// --- expected notes and chords ------------------------------------------------------------------
struct ExpectedNote {
  int pieceNote = -1;     // index into Piece::notes
  int pitch = 60;
  Hand hand = Hand::Unknown;
  double onsetSec = 0.0;  // score time
  int chord = -1;         // index into ExpectedScore::chords
  int bar = 0;            // index into ExpectedScore::barStartsSec
};

// One chord of the expected notes: the notes of both (or the one) practised hands whose onsets lie
// within the chord window. Its notes are ExpectedScore::notes[firstNote, firstNote + noteCount),
// sorted by pitch.
struct ExpectedChord {
  double onsetSec = 0.0;
  int firstNote = 0;
  int noteCount = 0;
  int bar = 0;
};

struct ExpectedScore {
  std::vector<ExpectedNote> notes;
  std::vector<ExpectedChord> chords;  // in onset order
  std::vector<double> barStartsSec;   // the piece's bars, else a grid of 4 beats of 0.5 s
  std::vector<double> beatStartsSec;  // the piece's beats, else every 0.5 s
  double endSec = 0.0;                // the last expected note's offset (0 when there are none)

  int chordCount() const { return static_cast<int>(chords.size()); }
  // The bar holding score time `sec` (0 before the first bar line).
  int barAt(double sec) const;
  // The first chord with an onset at or after `sec` (chordCount() when none).
  int chordAtOrAfter(double sec) const;
  // The length of the beat at score time `sec`, in score seconds (0.5 when unknown).
  double beatLengthAt(double sec) const;
};

// --- building -----------------------------------------------------------------------------------
// Notes of an Unknown hand count as played by whoever plays Both; with one hand they are left out.
ExpectedScore buildExpectedScore(const Piece& piece, HandsToPlay hands,
                                 double chordWindowSec = kChordWindowSec);

}  // namespace kenban::follow
