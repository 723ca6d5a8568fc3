// SceneModel: turns the session's snapshot into the Scene of one frame (render/model/scene.h).
// Pure: no GL, no window, no clock; it is given the times and keeps only what a frame cannot
// recompute from the snapshot (the keys the player holds and the lights of the last judgements).
// Sections: options, the model.
//
// What comes from where:
//  - keys down under the planned hand: from the motion itself (forward kinematics of the frame
//    at the timeline's position, each pad against the key under it), never from the notes, so
//    that what is drawn is what the motion really does;
//  - the hands: the frame at the position (solid) and the frame guideLeadSec ahead (the guide);
//  - bars: the piece's notes within the horizon and those still sounding, with the planned finger;
//  - lights: the judgements reported (performance seconds), held then faded against nowSec.
#pragma once

#include <span>
#include <vector>

#include "follow/expected_score.h"
#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "music/piece.h"
#include "render/model/scene.h"
#include "session/session.h"

namespace kenban::render {

// --- options -------------------------------------------------------------------------------------
struct SceneOptions {
  double guideLeadSec = 0.4;    // the guide hands show the plan this far ahead (timeline seconds)
  bool showGuide = true;
  bool showNowHand = true;
  bool fingerNumbers = true;
  float barHorizonSec = 4.0f;   // bars up to this far ahead
  float barMmPerSec = 120.0f;
  double lightHoldSec = 0.5;    // a key's light stays full this long after the note ...
  double lightFadeSec = 0.3;    // ... then fades out over this
  double errorShowSec = 1.0;    // an early or late note's ms is shown this long
  double missedFlashSec = 0.8;  // a missed note's key flashes this long
  double missedFlashHz = 4.0;
  float guideAlpha = 0.35f;
};

// --- the model -----------------------------------------------------------------------------------
class SceneModel {
 public:
  SceneModel(const Keyboard& keyboard, const HandModel& hand);

  // The player pressed (down) or released a key at nowSec (performance seconds). Pitches off the
  // keyboard are ignored.
  void playerKey(int pitch, bool down, double nowSec);
  // A judgement from the session: lights the key it names (a revised one replaces the light).
  void report(const session::NoteReport& report);
  // Forgets the held keys and the lights (a new take).
  void clear();

  // The scene at the snapshot. `fingers` per piece note (0 = not planned); `practised` says whose
  // notes the player plays (the others' bars are drawn faded). In free play (the piece is what was
  // played) the timeline is snapshot.nowSec, no bars lie ahead and there is no guide hand.
  Scene build(const session::SessionSnapshot& snapshot, const Piece& piece,
              std::span<const int> fingers, const SceneOptions& options,
              follow::HandsToPlay practised = follow::HandsToPlay::Both, bool freePlay = false);
  // The same with the session's piece, fingers, hands and mode.
  Scene build(const session::SessionSnapshot& snapshot, const session::Session& session,
              const SceneOptions& options);

  const Keyboard& keyboard() const { return keyboard_; }
  const HandModel& hand() const { return hand_; }

 private:
  struct Light {
    KeyLight light = KeyLight::None;
    double timeSec = 0.0;
    float errorMs = 0.0f;
  };
  void indexPiece(const Piece& piece);
  void fillKeys(Scene& scene, const session::SessionSnapshot& snapshot, double pos,
                const SceneOptions& o) const;
  void fillHands(Scene& scene, const session::SessionSnapshot& snapshot, double pos,
                 const SceneOptions& o, bool freePlay) const;
  void fillBars(Scene& scene, double pos, const Piece& piece,
                std::span<const int> fingers, const SceneOptions& o, follow::HandsToPlay practised,
                bool freePlay) const;

  Keyboard keyboard_;
  HandModel hand_;
  std::vector<bool> down_;     // per key, lowest..highest
  std::vector<Light> lights_;  // per key
  // The piece's notes by onset, rebuilt when the piece changes (free play appends to it).
  const Piece* indexed_ = nullptr;
  std::size_t indexedCount_ = 0;
  std::vector<int> byOnset_;
  std::vector<double> onsets_;     // onsets of byOnset_, for the binary search
  double longestSec_ = 0.0;        // the longest note, so that sounding notes are found too
  bool anyHeld_ = false;           // a note without an end yet (free play)
};

// The frame of `motion` nearest to timeline time t (clamped to the frames), -1 when there is none.
int nearestFrame(const MotionSnapshot& motion, double t);

}  // namespace kenban::render
