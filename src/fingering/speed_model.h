// The seed method's fingering cost: hand speed under the reference posture plus a finger-transition
// bias, with chord span costs and hard span limits from the hand model. All weights come from
// config/costs/speed.toml (SpeedCostConfig). Sections: config, geometry of a column, costs.
//
// Coordinates. Each hand is planned in its own "line" coordinate u (mm): u = x for the right hand
// and u = -x for the left, so that in both hands finger numbers increase along +u (toward the
// little finger). "Up" below means toward the little finger (rising pitch for the right hand,
// falling for the left).
//
// Edge cost between consecutive chords A -> B of one hand (dt = onset difference):
//   speedWeight * |h(B) - h(A)| / max(dt, minDtSec) / 1000            (hand speed in m/s)
//   + transition bias between the outer voices (table up[a][b] or down[a][b] by direction,
//     including thumb-under and finger-over crossings, plus crossing-colour terms)
//   + stretch between consecutive fingertips beyond the pair's comfortable span
// where h = mean over the chord's notes of (u(key) - refOffset(finger)): where the hand must stand
// to play the chord in its reference posture. Node cost of a chord state: thumb / fifth on black,
// weak-finger use, within-chord spans between neighbours, and any two of the chord's fingers
// beyond their comfortable span (chordStretchWeight; spans beyond the hand's hard maximum are not
// states at all).
#pragma once
#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "config/result.h"

namespace kenban {

struct SpeedCostConfig {
  double speedWeight = 1.0;   // per m/s of uniform hand speed
  double minDtSec = 0.05;     // floor for dt: notes closer than this count as this far apart

  // Transition bias by finger pair (a = from, b = to, index 0 = thumb), when the outer voice moves
  // toward the little finger (up) or toward the thumb (down). Crossings live in these tables:
  // up[a][0] is the thumb passing under finger a, down[0][b] is finger b passing over the thumb.
  std::array<std::array<double, 5>, 5> up{};
  std::array<std::array<double, 5>, 5> down{};
  double repeatSameFinger = 0.0;     // same key, same finger
  double repeatOtherFinger = 0.3;    // same key, another finger
  double sameFingerNewKey = 4.0;     // the same finger on a different key (no legato)
  // Transition costs other than speed (the bias, crossings, spans between successive notes) are
  // about joining notes; at a break in the line the hand lifts and places itself anew. They count
  // fully while the time between onsets is at most biasFullRatio times the one before it, and
  // fall as biasFullRatio * previous / dt beyond. Relative, so that a slow piece keeps its biases.
  double biasFullRatio = 1e6;
  // A phrase starts at the first note and after phraseGapSec or more between onsets. Its first
  // note is best taken by the finger at the far end from where the line goes next (the thumb
  // when it rises toward the little finger, the little finger when it falls), so that the hand has
  // room: phraseStart per finger away from that end.
  double phraseGapSec = 0.4;
  double phraseStart = 0.0;

  double thumbOnBlack = 1.0;         // per note
  double fifthOnBlack = 0.5;
  double crossingWhiteToBlackThumb = 1.0;  // thumb passes onto a black key from a white one
  // A crossing between two white keys with a black key between them (a whole step, say): the
  // thumb passes most easily after a black key or across a half step, where nothing is in the way.
  double crossingAcrossBlack = 0.5;
  std::array<double, 5> fingerUse{};       // per use of each finger (weak fingers)
  // The thumb on the local tonic (negative: a reward). Teachers anchor scale and arpeggio
  // fingerings on the key: the thumb returns to the tonic in each octave. The local key is
  // estimated from the notes within keyWindowSec of each note (src/music/key.h).
  double thumbOnTonic = 0.0;
  double keyWindowSec = 8.0;

  // Spans between consecutive fingertips (and neighbours within a chord), per semitone-width
  // (164.5 / 12 mm) of distance: beyond the reference posture's distance (large span; lower for
  // pairs with the thumb), below it (small span), beyond the hand's comfortable span (stretch)
  // and beyond its maximum.
  double largeSpan = 0.5;
  double largeSpanThumb = 0.25;
  double smallSpan = 0.1;
  double stretchWeight = 1.0;
  double stretchBeyondMax = 3.0;
  double chordSpanWeight = 1.0;   // multiplies the span costs within a chord
  double chordFingerGap = 0.0;    // within a chord, per finger skipped between neighbours
  // Within a chord, per semitone width by which any two of its fingers stand further apart
  // than the pair's comfortable span (config/hands): a chord stretched to a pair's practical
  // maximum (an octave with the thumb and middle finger) is what the hand reaches least
  // surely; another pair of fingers that spans it comfortably is preferred.
  double chordStretchWeight = 0.0;

  // A crossing (thumb under, finger over) between the thumb and finger f spans u-distance d
  // between the two keys: free up to crossingComfortMm[f - 1], then stretchWeight per semitone,
  // and stretchBeyondMax per semitone beyond crossingMaxMm. A crossing of two long fingers uses 0.
  std::array<double, 5> crossingComfortMm{0.0, 41.0, 27.0, 14.0, 0.0};
  double crossingMaxMm = 120.0;
  double sameFingerInChords = 1.0;  // chord to chord: a finger kept on a different key
  // Per second (up to heldFingerCapSec) by which a note is cut short because its finger goes to
  // another key of the next chord while the note still sounds (a teacher keeps a held note's
  // finger on it); also for a note held on over several chords (planner.h: the carried note)
  // whose finger cannot keep it beside a later chord.
  double heldFinger = 0.0;
  double heldFingerCapSec = 1.0;
  // Per finger (2..5) that goes to a key on the far side of a finger (2..5) still holding its
  // note: one long finger crossing over or under another that is down.
  double heldCrossing = 0.0;
  // Per second (up to heldFingerCapSec) by which a note is cut short because another finger goes
  // to a key of the next chord farther from it than the two fingers' widest span (spanMaxMm):
  // the hand cannot keep both down.
  double heldStretch = 0.0;
};

// The defaults used when no file is given; identical to config/costs/speed.toml (tested).
SpeedCostConfig defaultSpeedCostConfig();

// Parses a speed-cost file (TOML) on top of the defaults: keys it leaves out keep the shipped
// values. Errors read "name:line: problem".
Result<SpeedCostConfig> parseSpeedCostConfig(std::string_view text, const std::string& name);
Result<SpeedCostConfig> loadSpeedCostConfig(const std::filesystem::path& path);

}  // namespace kenban
