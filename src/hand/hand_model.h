// HandModel: one hand's dimensions, joint limits, reference posture and the seed method's posture
// data (spread-out and drawn-in postures, b_kj), loaded from a readable preset in config/hands/.
// Fingers are indexed 0..4 = thumb..little (finger number f = index + 1); joints 0..3 are
// spread (abduction), then the flexion joints from the knuckle outward. For the thumb: CMC spread,
// CMC flexion, MCP, IP. Angles in degrees, lengths in mm. Values describe the right hand; the left
// hand is its mirror image.
#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "config/result.h"

namespace kenban {

inline constexpr int kFingers = 5;
inline constexpr int kJoints = 4;

using FingerJoints = std::array<std::array<double, kJoints>, kFingers>;

struct JointRange {
  double minDeg = 0.0;
  double maxDeg = 0.0;
};

struct HandModel {
  std::string name;                 // preset name, e.g. "adult-medium"
  double handLengthMm = 181.0;      // wrist crease to the middle fingertip
  double handBreadthMm = 80.0;      // across the knuckles

  // Segment lengths (mm), metacarpal, proximal, middle, distal per finger; the thumb has no middle
  // phalanx (its entry is 0). Derived from handLengthMm unless the file overrides them.
  FingerJoints segmentMm{};
  // Knuckle lateral offsets from the middle finger's line (mm, toward the thumb positive).
  std::array<double, kFingers> knuckleLateralMm{};

  std::array<std::array<JointRange, kJoints>, kFingers> jointLimits{};

  // Reference posture: lateral fingertip offsets from the hand's reference point (mm, toward the
  // little finger positive, i.e. toward higher pitch for the right hand), and its joint angles rho.
  std::array<double, kFingers> refOffsetMm{};
  FingerJoints refPostureDeg{};

  // Spread limit angles between neighbouring fingers (thumb-index, index-middle, middle-ring,
  // ring-little), degrees.
  std::array<double, kFingers - 1> spreadLimitDeg{};

  // Lateral reach of each fingertip away from its reference offset (mm): how far the hand can be
  // from pos(key) - refOffset and the finger still reach the key within its spread limits.
  std::array<double, kFingers> reachInwardMm{};   // toward the thumb side
  std::array<double, kFingers> reachOutwardMm{};  // toward the little-finger side

  // Span limits between two fingertips a < b (tip to tip, lateral mm): comfortable and the hard
  // maximum. Entries with a >= b are unused. A fingering never breaks a hard limit.
  std::array<std::array<double, kFingers>, kFingers> spanComfortMm{};
  std::array<std::array<double, kFingers>, kFingers> spanMaxMm{};
  // Within a chord, the least distance between the pads of fingers a < b that have fingers
  // between them: those fingers lie side by side between the two, so the pads are at least
  // their widths apart, at the middle phalanx (capsule radii of the kinematics: half of a and of
  // b, all of each finger between). The thumb slips under the index finger, so with the thumb
  // only the fingers beyond the index count (thumb-ring, thumb-little). 0 for neighbours, the
  // thumb and the index, and the thumb and the middle finger.
  // Derived, not read from the file (withChordMinSpans).
  std::array<std::array<double, kFingers>, kFingers> chordMinSpanMm{};

  // The seed's non-striking finger formula: natural spread-out (theta max) and drawn-in (theta min)
  // postures, and b_kj in [0, 1]: how much finger k's joint j follows the striking fingers.
  FingerJoints spreadOutDeg{};
  FingerJoints drawnInDeg{};
  FingerJoints followB{};
};

// Parses a hand preset (TOML) from text; every field is validated, and errors read
// "name:line: problem" for anything missing, out of range or contradictory.
Result<HandModel> parseHandModel(std::string_view text, const std::string& name);
Result<HandModel> loadHandModel(const std::filesystem::path& path);

// The built-in default (adult medium), identical to config/hands/adult-medium.toml.
const HandModel& defaultHandModel();

// `m` with chordMinSpanMm filled in from its kinematics (the parser and the default do this).
HandModel withChordMinSpans(HandModel m);

// Segment lengths from the hand length by the Buchholz, Armstrong & Goldstein (1992) fractions
// (metacarpal, proximal, middle, distal; the thumb's middle entry is 0). The loader's default.
FingerJoints segmentLengthsFromHandLength(double handLengthMm);
// Knuckle lateral offsets from the hand breadth (toward the thumb positive; middle 0).
std::array<double, kFingers> knuckleOffsetsFromHandBreadth(double handBreadthMm);

// Checks a model built in code with the parser's rules (ranges, postures inside the joint
// limits, b in [0, 1], spans ordered and monotone ...). The first problem in words, or nothing.
std::optional<std::string> checkHandModel(const HandModel& hand);

// The finger's name in preset files and messages: "thumb", "index", "middle", "ring", "little".
const char* fingerKey(int fingerIndex);

}  // namespace kenban
