// Fingering planner: the seed's graph (one column per chord of a hand, one node per finger
// assignment), solved exactly by Viterbi / shortest path over the whole piece, per hand. A node
// also says which finger still holds the note held on longest from earlier chords (the carried
// note), so that the path keeps a held note's finger on it over every chord it sounds through,
// not only the next.
// Sections: options and results, planning a piece, the column model (for tests and the session).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fingering/speed_model.h"
#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "music/piece.h"

namespace kenban {

enum class CostModelKind { Speed, Parncutt };

struct PlanOptions {
  CostModelKind model = CostModelKind::Speed;
  SpeedCostConfig speed = defaultSpeedCostConfig();
};

struct HandPlanStats {
  int notes = 0;           // notes of this hand in the piece
  int chords = 0;          // columns of the graph
  int unfingered = 0;      // notes left without a finger (more than a hand can hold)
  double cost = 0.0;       // total path cost
  int spanViolations = 0;  // chords or transitions whose fingering breaks a hard span limit (0)
};

struct PlanResult {
  std::vector<int> finger;  // per note of the piece, 1..5, or 0 where none could be planned
  HandPlanStats right;
  HandPlanStats left;
  std::vector<std::string> notesOfConcern;  // e.g. "note 12 (C#7): chord wider than the hand"
};

// Plans both hands. Notes whose hand is Unknown are not planned (finger 0). Fixed fingers
// (Note::finger != 0) are constraints the path passes through; a fixed finger that no playable
// state allows is reported in notesOfConcern and released.
PlanResult planFingering(const Piece& piece, const Keyboard& keyboard, const HandModel& hand,
                         const PlanOptions& options = {});

// --- the column model ----------------------------------------------------------------------
// One chord of one hand in line coordinates (see speed_model.h), notes ordered by u ascending.
struct LineNote {
  int noteIndex = -1;   // index into Piece::notes
  int pitch = 60;
  double uMm = 0.0;     // lateral position in the hand's line coordinate
  bool black = false;
  int fixedFinger = 0;  // 1..5 or 0
  bool tonic = false;   // the key is the local tonic (music/key.h)
  double offsetSec = 0.0;  // the note's release
};

struct LineChord {
  double onsetSec = 0.0;
  std::vector<LineNote> notes;  // u ascending, duplicates of a pitch removed
  std::vector<int> duplicateOf; // for removed duplicates: pairs (noteIndex, keptNoteIndex) flattened
  double gapBeforeSec = 0.0;    // onset time since the chord before (0 for the first)
  bool repeat = false;          // a single note on the same key as the single note before
  int phraseDir = 0;            // a single note opening a phrase: +1 the line rises (u), -1 falls
  // The carried note: of the notes struck in earlier chords that still sound at least
  // kCarriedMinSec past this onset, the one that sounds longest (ties: the lowest note index);
  // -1 none. Its finger is part of each state (ChordState::carried), so that a note held on
  // over several chords is kept by the path, not only over the next chord (see markCarriedNotes).
  int carriedNote = -1;         // index into Piece::notes
  int carriedPitch = 0;
  double carriedUMm = 0.0;
  double carriedOffsetSec = 0.0;
};

// How long past a chord's onset an earlier note must sound on to be its carried note (s).
inline constexpr double kCarriedMinSec = 0.05;

// Sets each chord's carried note from the chords before it (the notes they keep).
void markCarriedNotes(std::vector<LineChord>& chords);

// A finger assignment for a chord: fingers[i] for notes[i], strictly increasing.
struct ChordState {
  std::array<std::uint8_t, 5> fingers{};
  std::uint8_t size = 0;
  float handMm = 0.0f;    // where the hand stands in the reference posture
  float nodeCost = 0.0f;
  // The finger still holding the chord's carried note: the one the path struck it with, while
  // that finger can keep it beside this chord's (another finger, no crossing of two long
  // fingers, within the pair's widest span, not the same key struck again); 0 where there is
  // none or it was let go. Transitions to a state with any other value cost infinity.
  std::uint8_t carried = 0;
};

// Builds the chords of one hand in line coordinates, marking phrase openings (phraseGapSec) and
// the local tonic of stepwise notes (keys over keyWindowSec; 0 = none marked). With
// rollSemitones >= 0, a rolled chord spanning at most that many semitones (music/piece.h:
// groupRolls) is one chord, fingered as the hand shape that holds it.
std::vector<LineChord> buildLineChords(const Piece& piece, Hand hand, const Keyboard& keyboard,
                                       double keyWindowSec = 8.0, double phraseGapSec = 0.4,
                                       int rollSemitones = -1);

// The most states a chord has: C(5,2) = 10 finger sets of two notes, each with none or one of
// the three other fingers holding a carried note.
inline constexpr std::size_t kMaxChordStates = 40;

// All valid states of a chord (order, hard span limits, fixed fingers), with their node costs;
// with a carried note, each once per finger that could be holding it (and once with none).
// Chords that no state can play are reduced first by the caller (see planFingering).
std::vector<ChordState> chordStates(const LineChord& chord, const HandModel& hand,
                                    const SpeedCostConfig& cfg, bool honourFixed = true);

// Edge cost between two states of consecutive chords.
double transitionCost(const LineChord& a, const ChordState& sa, const LineChord& b,
                      const ChordState& sb, const HandModel& hand, const SpeedCostConfig& cfg);

// Total cost of a complete assignment (node + edge costs), for tests and reports.
double pathCost(std::span<const LineChord> chords, std::span<const ChordState> states,
                const HandModel& hand, const SpeedCostConfig& cfg);

// Exact minimum-cost path over the columns; returns the chosen state per column.
std::vector<ChordState> solveLine(std::span<const LineChord> chords, const HandModel& hand,
                                  const SpeedCostConfig& cfg, double* totalCost = nullptr);

// --- the steps of planFingering, for solvers that share its columns ------------------------
// What making a chord playable changed: fixed fingers released, notes dropped (in that order).
struct ChordReduction {
  std::vector<LineNote> released;  // notes whose fixed finger no state honoured
  std::vector<LineNote> dropped;   // notes left out of a chord wider than the hand
};

// Makes one chord playable as planFingering does: releases fixed fingers no state honours, else
// drops notes (keeping the little-finger-side outer voice first, then the thumb side, then inner
// notes from the little-finger side). A reduced chord keeps only its onset and duplicates.
ChordReduction makeChordPlayable(LineChord& chord, const HandModel& hand, const SpeedCostConfig& cfg);

// The columns planFingering solves for one hand (the options' tonic and phrase settings, every
// chord made playable); dropped note indices and messages are appended where given.
std::vector<LineChord> playableLineChords(const Piece& piece, Hand hand, const Keyboard& keyboard,
                                          const HandModel& handModel, const PlanOptions& options,
                                          std::vector<int>* dropped = nullptr,
                                          std::vector<std::string>* concerns = nullptr);

// Writes a path's fingers per note into fingerPerNote (indexed like Piece::notes); removed
// duplicates of a pitch take the finger of the note kept.
void applyPath(std::span<const LineChord> chords, std::span<const ChordState> path,
               std::vector<int>& fingerPerNote);

}  // namespace kenban
