// Hand kinematics: the 26 pose parameters of one hand, forward kinematics to joint, fingertip and
// pad positions in the keyboard frame, and the striking finger's inverse kinematics.
//
// Frames (all mm and degrees):
//   Keyboard frame (keyboard/keyboard.h): x along the keyboard from the left edge of the lowest
//   white key, y away from the player from the white keys' front edge, z up from the white-key top.
//   Hand frame: origin at the wrist (the root, hand_x/y/z_mm in the keyboard frame); with zero
//   yaw, pitch and roll its axes are the keyboard's: the fingers point along +y, the palm faces
//   down (-z), and for the right hand the thumb lies toward -x (the left hand is the mirror image:
//   thumb toward +x; its geometry is the right hand's with x negated about the wrist).
//   Orientation: R = Rz(yaw) * Rx(pitch) * Ry(roll), applied to hand-frame vectors, i.e. yaw about
//   the vertical (positive turns the fingers toward -x, counter-clockwise seen from above), then
//   pitch about the hand's lateral axis (positive tips the fingers down), then roll about the
//   hand's long axis (positive lowers the little-finger side), all for a right hand. A left hand
//   is the exact mirror image in x of a right hand with the same parameters, orientation
//   included: the same value means the same turn of the hand for both (positive yaw turns a left
//   hand's fingers toward +x, its thumb side; positive roll lowers its little-finger side).
//   Joints, per finger (index 0..4 = thumb..little): [0] spread (abduction, positive away from the
//   middle finger, as in config/hands), [1] flexion at the knuckle (thumb: CMC flexion), [2]
//   flexion at the middle joint (thumb: MCP), [3] flexion at the end joint (thumb: IP); flexion
//   positive bends the finger toward the palm (down). The thumb's [0] is CMC spread.
#pragma once

#include <array>
#include <glm/vec3.hpp>
#include <string_view>

#include "hand/hand_model.h"
#include "music/piece.h"

namespace kenban {

inline constexpr int kPoseParams = 26;

// "hand_x_mm", "hand_y_mm", "hand_z_mm", "yaw_deg", "pitch_deg", "roll_deg", then "f1_j0_deg" ..
// "f5_j3_deg" (finger 1 = thumb, joint order as above).
const std::array<std::string_view, kPoseParams>& poseParamNames();

struct HandPose {
  glm::dvec3 rootMm{0.0};  // the wrist, keyboard frame
  double yawDeg = 0.0;
  double pitchDeg = 0.0;
  double rollDeg = 0.0;
  FingerJoints jointDeg{};  // [finger][joint]

  std::array<double, kPoseParams> toParams() const;
  static HandPose fromParams(const std::array<double, kPoseParams>& p);
};

// Radii (mm) of the capsules around each finger's segments, proximal to distal, used by the
// collision and accidental-press checks; the pad lies on the distal capsule's surface, this far
// from the fingertip point (on the palm side of its round end).
struct FingerRadii {
  std::array<double, 3> segmentMm{9.0, 8.0, 7.0};
};

struct FingerGeometry {
  // Chain points in the keyboard frame: [0] the finger's base joint (thumb: CMC; others: the
  // knuckle, MCP), [1] the next joint (thumb: MCP; others: PIP), [2] (thumb: IP; others: DIP),
  // [3] the fingertip (end of the distal segment's axis).
  std::array<glm::dvec3, 4> jointMm{};
  glm::dvec3 padMm{0.0};   // the point of the fingertip pad that touches a key (facing straight
                           // down in the reference posture at zero orientation)
  std::array<double, 3> radiusMm{};  // capsule radius of segments [0]-[1], [1]-[2], [2]-[3]
};

struct HandGeometry {
  glm::dvec3 wristMm{0.0};
  std::array<FingerGeometry, kFingers> fingers{};
};

// Forward kinematics for one hand (side Right or Left; Left mirrors the model).
HandGeometry forwardKinematics(const HandModel& hand, Hand side, const HandPose& pose);

// One finger of forwardKinematics(hand, side, pose), written into g.fingers[finger] (the
// same bits): where a search moves one finger, the others need not be posed again.
void updateFinger(const HandModel& hand, Hand side, const HandPose& pose, int finger, HandGeometry& g);

// The pad of one finger only (cheaper; same result as forwardKinematics(...).fingers[f].padMm).
glm::dvec3 padPosition(const HandModel& hand, Hand side, const HandPose& pose, int finger);

// The reference posture (hand.refPostureDeg) at zero orientation with the wrist at the origin:
// where each pad lies relative to the wrist. The planner's reference offsets describe the same
// posture; these are the exact figures of this kinematic model.
std::array<glm::dvec3, kFingers> referencePadOffsets(const HandModel& hand, Hand side);

struct StrikeIk {
  std::array<double, kJoints> jointDeg{};  // the finger's four joints
  double errorMm = 0.0;                    // |pad - target| at the solution
  bool reached = false;                    // errorMm <= 0.1 and every joint inside its limits
};

// Inverse kinematics of the striking finger: the four joint angles of `finger` (0..4) that put
// its pad at `targetMm` (keyboard frame) with the rest of `pose` fixed, choosing among the
// solutions the one that minimises (theta*_2 - theta*_3)^2, theta* being each angle normalised
// to 0..1 over its joint range (the seed method's criterion), all joints inside their limits.
// Deterministic (fixed start, fixed iteration). Where the target is out of reach the result is
// the nearest pad position found, with reached = false.
StrikeIk solveStrike(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                     const glm::dvec3& targetMm);
// solveStrike where the target is reached in closed form (the same posture, bit for bit); else
// reached is false and the joints mean nothing: no search for the nearest posture is made, so a
// target at the very edge of reach that only that search gets within 0.1 mm of (about 0.4 % of
// those reached) counts as not reached, as in reachesStrike.
StrikeIk solveStrikeIfReached(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                              const glm::dvec3& targetMm);
// solveStrike(...).reached, without the search for the nearest posture when the target is out
// of reach (the cheap test for searches over wrist positions).
bool reachesStrike(const HandModel& hand, Hand side, const HandPose& pose, int finger,
                   const glm::dvec3& targetMm);

// Shortest distance between the segments [p0, p1] and [q0, q1] (capsule tests), and a pair of
// points, one on each, that are that far apart.
struct SegmentClosest {
  double distance = 0.0;
  glm::dvec3 onP{0.0}, onQ{0.0};
};
SegmentClosest segmentClosest(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                              const glm::dvec3& q1);
double segmentDistance(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& q0,
                       const glm::dvec3& q1);

}  // namespace kenban
