// The piece model: notes with onsets and offsets in seconds, per hand, with optional fixed fingers.
// Sections: Hand, Note, PedalEvent, Piece, Chord grouping.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace kenban {

// Right = 0 and Left = 1 match the PIG channel column.
enum class Hand : std::uint8_t { Right = 0, Left = 1, Unknown = 2 };

inline const char* handName(Hand h) {
  return h == Hand::Right ? "right" : h == Hand::Left ? "left" : "unknown";
}

struct Note {
  double onsetSec = 0.0;
  double offsetSec = 0.0;
  int pitch = 60;          // MIDI note number, C4 = 60
  int velocity = 64;       // onset velocity 1..127
  int offVelocity = 64;    // release velocity 0..127
  Hand hand = Hand::Unknown;
  int finger = 0;          // fixed finger 1..5 (thumb..little), 0 = free to plan
  int fingerEnd = 0;       // substitution on a held key: press with `finger`, change to this; 0 = none
  std::string spelling;    // written pitch such as "F#4" or "Gb4"; empty = derive from pitch
  int track = -1;          // source track index (SMF), -1 if none
  int channel = -1;        // source MIDI channel 0..15 (SMF) or PIG channel, -1 if none
};

// Sustain (CC 64) and other pedals, kept as events.
struct PedalEvent {
  double timeSec = 0.0;
  int controller = 64;  // 64 sustain, 66 sostenuto, 67 soft
  int value = 0;        // 0..127
  int channel = 0;
  int track = -1;
};

struct Piece {
  std::vector<Note> notes;               // in input order; readers sort by onset, then pitch
  std::vector<PedalEvent> pedals;
  std::vector<std::string> trackNames;   // SMF track names by track index ("" where none)
  std::string title;
  std::vector<std::string> warnings;     // what a lenient reader tolerated, in words
  std::vector<double> barStartsSec;      // bar lines from the SMF time signatures; empty = unknown
  std::vector<double> beatStartsSec;     // beats (the denominator; a dotted one in 6/8, 9/8, 12/8)
};

// Notes whose onsets lie within this window of a chord's first onset are one chord (PIG's rule).
inline constexpr double kChordWindowSec = 0.030;

// A chord (or a single note) of one hand: indices into Piece::notes, sorted by ascending pitch.
struct Chord {
  double onsetSec = 0.0;
  std::vector<int> notes;
};

// Groups the notes of `hand` into chords: a note joins the current chord while its onset is within
// `windowSec` of the chord's first onset. Chords are in onset order; duplicates of a pitch inside a
// chord are kept as separate notes (each is played).
std::vector<Chord> groupChords(const Piece& piece, Hand hand, double windowSec = kChordWindowSec);

// Rolled chords (arpeggios whose keys are held together): consecutive chords of one hand, each
// struck within kRollStepSec of the last (all within kRollSpanSec of the first), each wholly above
// (or wholly below) every key before it, the same way throughout, and every key held on at least
// kRollHeldSec past the last onset. A roll of more than five keys, or spanning more than
// maxSemitones, stays its chords one by one. With `fingers` (per note of the piece, 0 = none),
// only fingered notes count, and a roll with a finger twice stays its chords too. The chords in
// order, grouped: one group per roll, or per chord alone.
inline constexpr double kRollStepSec = 0.07;
inline constexpr double kRollSpanSec = 0.3;
inline constexpr double kRollHeldSec = 0.1;
std::vector<std::vector<Chord>> groupRolls(const Piece& piece, const std::vector<Chord>& chords,
                                           int maxSemitones, std::span<const int> fingers = {});
// A group's chords as one chord: the first onset, all the notes by ascending pitch.
Chord joinChords(const Piece& piece, const std::vector<Chord>& group);

}  // namespace kenban
