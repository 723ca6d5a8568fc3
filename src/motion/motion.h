// Motion: a fingered piece turned into frames of 26 parameters per hand (seed method, sections 2
// and 3): lateral and front-back wrist trajectories through the notes' feasible ranges, striking
// postures by inverse kinematics, the following fingers by the seed's formula, four keyframes per
// note, and smooth interpolation between them.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "hand/hand_model.h"
#include "hand/kinematics.h"
#include "keyboard/keyboard.h"
#include "motion/trajectory.h"
#include "music/piece.h"

namespace kenban {

struct MotionConfig {
  double fps = 120.0;
  // The frames made: those of the grid k / fps in [framesFromSec, framesToSec] (framesToSec < 0:
  // to the end of the piece). A window of a live session asks for a part only.
  double framesFromSec = 0.0;
  double framesToSec = -1.0;
  // Keyframes per note: the finger starts moving up to leadSec before the onset (never before
  // its previous release is over), is pressed at the onset, released at the offset, and is back
  // in its following posture releaseSec after the offset.
  double leadSec = 0.10;
  double releaseSec = 0.08;
  // Where the finger starts its stroke: this far above the key's top, over the strike point.
  double strikeLiftMm = 12.0;
  // ... except for a key struck again by the same finger soon after its release: the pad rises
  // over its key by this speed times the time between the release and the next onset (at least
  // repeatHopMinMm, at most strikeLiftMm).
  double repeatHopMmPerSec = 250.0;
  double repeatHopMinMm = 1.5;
  // A finger more than this short of the point over its key there (the hand still on its way)
  // comes over the point the hand will carry to the key instead.
  double approachShortMm = 2.0;
  // How deep a pressed key goes, as a share of its travel (the check asks for 80 %).
  double pressFraction = 0.9;
  // The key goes down (and comes back up) over this time: the pad is at the key top this long
  // before the onset and after the release.
  double keyDownSec = 0.004;
  // A key is held at least this long; a finger playing its next note releases at least
  // repeatLiftSec before that onset, to come back up over the key.
  double minPressSec = 0.01;
  double repeatLiftSec = 0.012;
  // ... and one whose next note is on another key releases early enough for its pad to travel
  // there (in the hand's frame) at this speed.
  double fingerTravelMmPerSec = 2000.0;
  // A finger whose held key would touch a neighbour pressing the next key (both down, or the
  // neighbour touching its key top; while the key is held, or up to this long after its
  // release, when the finger is still on its way up) lets go this long before that onset; one
  // that would touch it only on its way up (its pad at its key top) has its key up by then
  // (keyDownSec before). Where the two cross (a finger over the held thumb, the thumb under a
  // held finger) it always lets go crossingLiftSec before: they pass too close on the way.
  double legatoLiftSec = 0.008;
  double crossingLiftSec = 0.012;
  double legatoGapMm = 1.0;  // ... where they would come closer than this
  // A thumb let go after a finger crossed over it (that finger's key at least passUnderMinMm
  // further toward the thumb's side) slides back under it, passUnderBehindMm in front of its
  // pad, to passUnderPastMm beyond it; not where the hand took the thumb off its key more than
  // passUnderLetGoSec before the note's end.
  double passUnderMinMm = 5.0;
  double passUnderLetGoSec = 0.03;
  double passUnderBehindMm = 30.0;
  double passUnderPastMm = 12.0;
  // Fingers that are not playing keep their pads at least this far above the black-key tops.
  double clearanceMm = 2.0;
  // A finger in a stroke whose pad strays off its own key (the hand moving on under a held or
  // released finger, or carrying it toward its key) lifts clear of the keys like a following
  // finger: from offKeyInsideMm inside the key's edge, fully offKeyRampMm further out.
  double offKeyInsideMm = 1.0;
  double offKeyRampMm = 4.0;
  // The wrist stands this much lower than the striking finger's reach allows at the onset, so
  // that the finger still reaches while the hand moves during the hold.
  double reachMarginMm = 6.0;
  // The wrist may stand this much below the height that clears the keys (the following fingers
  // then lift themselves clear), so that a held note's reach and the next note's clearance need
  // not conflict.
  double heightGiveMm = 10;
  // Share of each finger's sideways reach (measured on the kinematics, pressing reachProbeDownMm
  // below its rest height) that the lateral ranges use.
  double lateralReachShare = 0.7;
  double reachProbeDownMm = 8.0;
  // Notes struck while others are held at least keepHeldMinSec longer: the wrist keeps where the
  // held keys are reached too, where there is such a place.
  bool keepHeld = true;
  double keepHeldMinSec = 0.05;
  // Notes of a chord held keepLongerMinSec beyond its earliest release: the wrist keeps where
  // they are reached until they end, while the notes that follow let it (lateral and
  // front-back; this sets depth.longerHoldSec).
  bool keepLonger = true;
  double keepLongerMinSec = 0.05;
  // The lateral ranges where the inverse kinematics reaches a chord (or held keys with new
  // notes) keep this far inside their edges (at most a quarter of their width, at least 1 mm):
  // at an edge a finger is at its spread's limit, and the slightest turn of the hand while it
  // holds its key would take the key from it.
  double reachInsideMm = 3.0;
  // While a chord is held, the wrist keeps within this of where each pad struck (front-back).
  double holdSlackMm = 4.0;
  // Long notes: the striking finger's posture is solved again this often while the key is held
  // and the hand moves (checked every 10 ms, or every 4 ms and more where the wrist moves fast).
  double holdStepSec = 0.05;
  double holdMoveMm = 2.0;
  // The wrist stays where it is while its ranges let it, and moves on this long before it must
  // be elsewhere (longer for a long way: at most settleMmPerSec), rather than drifting across a
  // held chord's range from its strike on (ContainedSpline's settling; lateral and front-back).
  double settleSec = 0.10;
  double settleMmPerSec = 1500.0;
  // The hand may leave a held note's range this long before the note's release.
  double handLeavesSec = 0.025;
  // ... and sooner before a leap: early enough to cover it at this lateral speed (mm/s).
  double leapComfortMmPerSec = 1500.0;
  // A held key is kept by sliding the pad on it, or let go early, where the hand moves on and
  // the finger no longer reaches its strike point (checked at the hold keyframes, the moment
  // found to 4 ms).
  // A held key may be kept down this shallow (a share of its travel; the check counts a key as
  // down from half its travel) where the hand has moved on.
  double holdPressFraction = 0.65;
  // A thumb holding its key lets it go where the hand moves across the keys faster than this
  // (laterally, m/s; not in the first 2 minPressSec): the hand is on its way elsewhere.
  double thumbLetGoMps = 2.0;
  // A thumb holding its key in a chord whose other keys (struck with it, released with it as
  // written) the moving hand has taken from their fingers lets its key go with the first of them,
  // where the hand is then moving toward the thumb's side faster than this (m/s): held on, the
  // thumb is drawn in under the palm, into the fingers beside it.
  double thumbWithChordMps = 1.0;
  // A key let go early, where the hand moves on, is left quickly: the pad is over its key top
  // this soon after the release (else 30 ms), before the hand carries it across the next keys.
  double letGoLiftSec = 0.015;
  double strikePressFraction = 0.82;  // the same for a strike point moved on its key (check: 80 %)
  int holdSlideTries = 16;   // nearest points of the key tried when the pad must slide
  int strikeMoveTries = 40;  // ... and when the strike point is out of reach
  // The hand rolls toward the thumb by this much while the thumb plays (the wrist turns to let
  // the thumb pass under).
  double thumbRollDeg = 6.0;
  // Where a wide chord turns the hand about the vertical, the other notes keep it within this
  // of facing the keyboard square.
  double yawFreeDeg = 2.0;
  // The turn settles as the wrist does (settleSec): the hand keeps its turn while its ranges let
  // it and turns shortly before the notes that ask for another (at most this fast, degrees per
  // second), with the wrist's move there, rather than across the whole time between: turning
  // early, while the wrist still stands where the held keys were struck, takes them from their
  // fingers.
  double yawSettleDegPerSec = 200.0;
  // Share of a striking finger's sideways turn that its following neighbours take (fingers 2-5).
  double spreadCoupling = 0.45;
  // Following fingers turn their spread away from a neighbour closer than collisionMarginMm
  // (capsule to capsule), by at most collisionTurnMaxDeg per step.
  double collisionMarginMm = 2.0;
  double collisionTurnMaxDeg = 15.0;
  // A striking finger makes way too, except within this time of its key being down.
  double collisionFreeSec = 0.006;
  // Corrections that keep the free fingers clear of keys and of each other are eased in and
  // out over this time on either side of the contact.
  double clearEaseSec = 0.03;
  // ... and fade out over this time before a finger's key goes down (and in after it is up).
  // (and longer for a large correction: no joint fades faster than clearFadeDegPerSec).
  double clearFadeSec = 0.006;
  double clearFadeDegPerSec = 1200.0;
  // Contacts the eased corrections leave are cleared by a last small move of the free fingers
  // (no joint more than polishMaxDeg), eased in and out over polishSec either side.
  double polishSec = 0.03;
  double polishMaxDeg = 30.0;
  DepthModel depth;
};

// Where and how one note is struck (both hands, per note of the piece).
struct NoteStrike {
  bool planned = false;     // a finger and a posture were found
  int finger = 0;           // 1..5
  glm::dvec3 targetMm{0.0}; // the pressed pad position (keyboard frame)
  double ikErrorMm = 0.0;   // distance of the pad from the target at the onset
};

struct HandMotion {
  Hand side = Hand::Right;
  bool used = false;  // the hand has notes
  std::vector<std::array<double, kPoseParams>> frames;  // one per Motion::frameTimes entry
};

struct Motion {
  double fps = 120.0;
  std::string handModel;
  std::vector<double> frameTimes;  // seconds, from 0 to the end of the piece
  HandMotion right, left;
  std::vector<NoteStrike> strikes;            // per note of the piece
  std::vector<std::string> notesOfConcern;    // notes the motion could not play as asked
  int heldReleasedEarly = 0;  // held keys let go before their note-off because the hand moved on
};

// `fingers`: per note of the piece, 1..5 or 0 (not played).
Motion planMotion(const Piece& piece, std::span<const int> fingers, const Keyboard& keyboard,
                  const HandModel& hand, const MotionConfig& config = {});

// How long each note's key is held down as the motion plays it (per note of the piece, s): to
// its offset, except where the same key is struck again while the note sounds. Then the key
// comes up repeatLiftSec before the new strike (not sooner than minPressSec after its own), and
// the new strike holds it on to the later of the two ends: a voice held on under a repeated key,
// such as the fugue's pedal point touched by the voice above it, stays down.
std::vector<double> keyHeldUntil(const Piece& piece, const MotionConfig& config = {});

// The hand the motion is planned with: `hand` with each finger's spread range (fingers 2-5)
// narrowed to where it clears its neighbours' capsules, they turned away from it as far as they
// go, all fingers in their reference flexion. The check measures against the model's own ranges.
HandModel withCollisionFreeSpreads(const HandModel& hand);

// The seed's posture for fingers that are not striking: with m the mean normalised spread of
// the striking fingers (0..1 over their spread ranges; 0.5 when none strikes),
//   theta_kj = b_kj * (m * drawnIn_kj + (1 - m) * spreadOut_kj) + (1 - b_kj) * rho_kj,
// where drawnIn/spreadOut are the natural drawn-in and spread-out postures and rho the reference.
std::array<double, kJoints> followingPosture(const HandModel& hand, int finger, double meanSpread);

}  // namespace kenban
