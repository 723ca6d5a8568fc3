// Scene: what one frame of the window shows, as plain data. The scene model (render/model/scene_model.h) fills
// it from the session's snapshot; the renderer (render/gl/scene_renderer.h) draws it and nothing else, so
// what is drawn is exactly the motion the core produced. No GL here.
// Coordinates are the keyboard frame of keyboard/keyboard.h, in mm: x along the keys from the left
// edge of the lowest white key, y away from the player from the white keys' front edge, z up from
// the white-key top.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hand/kinematics.h"
#include "music/piece.h"

namespace kenban::render {

// How a key is lit by the player's last note on it.
enum class KeyLight : std::uint8_t {
  None,
  Correct,  // green
  Wrong,    // red (a wrong or an extra note)
  Timing,   // amber: right note, early or late
  Missed,   // flashes: the note was due and not played
};

struct KeyState {
  int pitch = 60;
  bool playerDown = false;   // the player holds the key (drawn fully down)
  float planDownMm = 0.0f;   // how far the planned hand presses it now (drawn down, dimmed), 0..travel
  KeyLight light = KeyLight::None;
  float lightAlpha = 0.0f;   // 0..1: fades after the note
  float errorMs = 0.0f;      // Timing: played minus due
  bool showError = false;    // Timing: the ms is shown briefly
};

// A coming note: a bar that approaches the keyboard. Its near end is onsetInSec from the keys and
// its length durationSec (both in timeline seconds; the scene's barMmPerSec scales them).
struct NoteBar {
  int pitch = 60;
  float onsetInSec = 0.0f;   // time until due (negative while it sounds)
  float durationSec = 0.0f;
  Hand hand = Hand::Right;
  int finger = 0;            // planned finger 1..5, 0 = none yet
  bool expected = true;      // false: the other hand's part, with one hand practised (drawn faded)
  int note = -1;             // the piece's note (Piece::notes index), -1 where none
};

// One hand as drawn: capsules from its forward kinematics (wrist, knuckles, finger chains).
struct HandDraw {
  bool visible = false;
  Hand side = Hand::Right;
  HandGeometry geometry;     // forward kinematics of the pose (hand/kinematics.h)
  float alpha = 1.0f;        // the guide hand is translucent
};

// A text label drawn at a point of the scene (a fingertip number, a bar's finger, a key's ms).
struct Label3d {
  float xMm = 0, yMm = 0, zMm = 0;
  std::string text;
  std::uint32_t rgba = 0xffffffffu;  // 0xAABBGGRR, as Dear ImGui's IM_COL32
};

struct Scene {
  double positionSec = 0.0;  // the timeline's position (score seconds)
  int lowestPitch = 21, highestPitch = 108;
  std::vector<KeyState> keys;  // lowest..highest, one per key
  std::vector<NoteBar> bars;   // the notes ahead (and sounding), any order
  float barMmPerSec = 120.0f;  // bar length and distance per timeline second
  float barHorizonSec = 4.0f;  // bars are drawn up to this far ahead
  // [0] the guide hands (right, left): the plan lookAhead ahead, translucent;
  // [1] the hands now (right, left): where the plan says the player's hands are, solid.
  std::array<std::array<HandDraw, 2>, 2> hands{};
  bool fingerNumbers = true;   // fingertip numbers 1-5 on the hands and finger numbers on the bars
  std::vector<Label3d> labels; // the scene model's labels (the ms on keys); the renderer adds its own
};

}  // namespace kenban::render
