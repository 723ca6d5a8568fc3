// Keyboard geometry: where each key is, where it can be struck, how high it is, for MIDI 21..108.
// Frame: x along the keyboard (mm, from the left edge of the lowest white key), y away from the
// player (mm, from the white keys' front edge), z up (mm, from the white-key top).
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/result.h"

namespace kenban {

struct KeyboardConfig {
  int lowestPitch = 21;              // A0
  int highestPitch = 108;            // C8
  double whiteKeyPitchMm = 23.5;     // centre to centre
  double whiteKeyLengthMm = 150.0;
  double whiteFrontDepthMm = 50.0;   // full-width front part, from the front edge
  double blackKeyWidthMm = 11.0;     // on top
  double blackKeyLengthMm = 95.0;
  double blackFrontMm = 55.0;        // front edge of a black key behind the white front edge
  double blackHeightMm = 11.0;       // black top above white top
  double whiteTravelMm = 10.0;
  double blackTravelMm = 8.0;
  double backClearanceMm = 5.0;      // margin kept from the end of a key's strikable region
  double whiteNarrowWidthCdeMm = 14.1;
  double whiteNarrowWidthFgabMm = 13.4;
  double sideClearanceMm = 1.0;      // margin kept from each side of a white key's narrow part
};

struct KeyGeometry {
  int pitch = 60;
  bool black = false;
  double lateralMm = 0.0;        // x of the key's centre line (front part for white keys)
  double widthMm = 0.0;          // full width (front part for white keys)
  double narrowLeftMm = 0.0;     // x range of the narrow (back) part, white keys; = key for black
  double narrowRightMm = 0.0;    // (white: strikable, i.e. less sideClearanceMm on each side)
  double depthFrontMm = 0.0;     // strikable y range
  double depthBackMm = 0.0;
  double wideDepthBackMm = 0.0;  // white keys: end of the full-width part (y)
  double topZMm = 0.0;           // key top height above the white-key top (0 white, >0 black)
  double travelMm = 0.0;
};

// The x range a pad may strike the key in at depth y: the narrow part for black keys and beyond a
// white key's wide front part, else the white key's full pitch.
struct LateralRange {
  double loMm = 0.0;
  double hiMm = 0.0;
};
inline LateralRange strikableWidthAt(const KeyGeometry& k, double yMm, double whiteKeyPitchMm) {
  if (k.black || yMm > k.wideDepthBackMm) return {k.narrowLeftMm, k.narrowRightMm};
  return {k.lateralMm - whiteKeyPitchMm / 2, k.lateralMm + whiteKeyPitchMm / 2};
}

class Keyboard {
 public:
  explicit Keyboard(const KeyboardConfig& cfg = {});
  const KeyboardConfig& config() const { return cfg_; }
  int lowest() const { return cfg_.lowestPitch; }
  int highest() const { return cfg_.highestPitch; }
  bool contains(int pitch) const { return pitch >= cfg_.lowestPitch && pitch <= cfg_.highestPitch; }
  // Geometry of a key; pitch must be in range (asserted).
  const KeyGeometry& key(int pitch) const;
  // Lateral centre in mm for any MIDI pitch 0..127 (extrapolated outside the range), strictly
  // increasing in pitch; used by cost models that see notes outside the keyboard.
  double lateralMm(int pitch) const;
  static bool isBlack(int pitch);
  // White-key index from C-1 (black keys share the index of the white key below), for lattices.
  static int whiteIndex(int pitch);

 private:
  KeyboardConfig cfg_;
  std::vector<KeyGeometry> keys_;  // lowest..highest
};

// Checks a config built in code: every field in range and the relations between them (the
// wide part ends before the black keys, the narrow parts fit between them ...). Returns the first
// problem in words, or nothing. The parser below runs the same checks.
std::optional<std::string> checkKeyboardConfig(const KeyboardConfig& cfg);

// Loads a keyboard config (TOML) from text; `name` is used in errors ("name:line: problem").
Result<KeyboardConfig> parseKeyboardConfig(std::string_view text, const std::string& name);
Result<KeyboardConfig> loadKeyboardConfig(const std::filesystem::path& path);

}  // namespace kenban
