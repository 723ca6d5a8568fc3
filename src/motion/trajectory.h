// Hand trajectories through feasible ranges (seed method, section 2): per-note intervals of hand
// positions, a path that keeps inside every interval, and the strike point of each note.
//
// Sections: interval constraints; the contained spline; lateral constraints; front-back
// constraints and strike points.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "music/piece.h"

namespace kenban {

// --- interval constraints ----------------------------------------------------------------------
// The path must lie in [lo, hi] at every time in [t0, t1] (t0 == t1: at one instant).
struct IntervalConstraint {
  double t0 = 0.0;
  double t1 = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  int note = -1;  // the note that asks for it (index into Piece::notes), -1 if none
};

// --- the contained spline ----------------------------------------------------------------------
// A C1 piecewise cubic Hermite curve x(t) through knots chosen inside the constraints.
//
// Knot values: the shortest path (a "taut string") through the corridor the constraints make in
// the (t, x) plane, so the hand travels no further than it must and does not move at all while
// the corridor allows it to stand still (no jitter). Where constraints that overlap in time have
// no common value, the later one wins from its start and the conflict is reported.
// Slopes: monotone (Fritsch-Carlson) so that between two knots the curve stays between their
// values: no overshoot, and containment between knots inside one interval follows.
//
// Details. Time spans are closed: a held constraint that ends at the instant another starts
// overlaps it there. "Later" is by start time, then by input order; from its start the later one
// replaces every active constraint it has no common value with (those stop applying there).
// Knots lie at the constraints' start and end times (a replaced one ends where it is replaced);
// the string bends only there. Where one constant fits the whole corridor, the curve is that
// constant, in the middle of the common range. No constraints: value() is 0 everywhere.
// Cost: O(n log n) to build for n constraints, O(log n) per value() or slope().
//
// Settling (optional): a string that crosses a long stretch of one unchanging corridor in a
// straight line drifts all the way; a hand that holds a chord stays where it struck and moves
// on shortly before the next notes instead. With settle.moveSec > 0, a knot step longer than its
// move time, max(moveSec, |dx| / speedPerSec), keeps the first value until that long before the
// second knot (one more knot there). Both knots lie in the corridor between them (the active
// constraints do not change between knots), so the curve stays contained.
struct SettleOptions {
  double moveSec = 0.0;      // 0: no settling (the taut string as it is)
  double speedPerSec = 0.0;  // the move takes at least |dx| / this (0: no such bound)
};

class ContainedSpline {
 public:
  ContainedSpline() = default;
  // Constraints in any order; lo <= hi and t0 <= t1 for each (asserted).
  explicit ContainedSpline(std::span<const IntervalConstraint> constraints,
                           const SettleOptions& settle = {});

  double value(double t) const;       // constant before the first and after the last knot
  double slope(double t) const;       // dx/dt
  const std::vector<double>& knotTimes() const { return t_; }
  const std::vector<double>& knotValues() const { return x_; }
  // Constraints that could not be met together with an earlier one (indices into the input).
  const std::vector<int>& conflicts() const { return conflicts_; }

 private:
  std::vector<double> t_, x_, m_;  // knots: time, value, slope
  std::vector<int> conflicts_;
};

// --- lateral constraints -----------------------------------------------------------------------
// The hand's lateral position h is the x of the middle fingertip in the reference posture (see
// HandModel::refOffsetMm): in that posture finger f's tip is at h + refOffsetMm[f] for the right
// hand and h - refOffsetMm[f] for the left. Playing key k with finger f (1..5) the hand may stand
// where the finger reaches the key's strike x within its spread: for the right hand
//   h in [x_k - ref_f - reachOutward_f, x_k - ref_f + reachInward_f]
// and for the left, whose thumb side is +x,
//   h in [x_k + ref_f - reachInward_f, x_k + ref_f + reachOutward_f].
// A chord gives the intersection over its notes (over the notes whose onsets are within 30 ms),
// held from the onset to the earliest release of its notes.
// `fingers` is per note of the piece (1..5, 0 = not fingered: no constraint). `strikeXMm` is per
// note of the piece (e.g. from strikePoints) or empty for the keys' centre lines. A chord whose
// notes no one hand position reaches gives each note's own constraint instead (over the same
// time span), so that the spline reports the conflict. Each constraint's `note` is the chord's
// lowest fingered note (or, split, its own note); constraints come in onset order.
std::vector<IntervalConstraint> lateralConstraints(const Piece& piece, std::span<const int> fingers,
                                                   Hand side, const Keyboard& keyboard,
                                                   const HandModel& hand,
                                                   std::span<const double> strikeXMm);

// --- front-back constraints and strike points ------------------------------------------------
// Each finger has an ideal strike depth on a key (y from the white keys' front edge; the thumb
// nearer the front) and a forward pad offset in the reference posture (padForwardMm[f] = pad y -
// wrist y, one per finger). A key can be struck over its strikable depth range [depthFrontMm,
// depthBackMm] (keyboard.h: black keys only on their own length; white keys on the wide front
// part or the narrow part between the black keys, taken as one range from the front to the back
// of the narrow part: strikePoints moves x onto the narrow part where the depth needs it).
// For a note with finger f on key k, with p = clamp(idealDepth_f, front_k, back_k), the nearest
// point of the key to the finger's ideal:
//   strike (an instant at the chord's onset): the pad in the reference posture within +-slackMm
//     of p and on the key:  wrist y in [max(front, p - slack) - pf, min(back, p + slack) - pf]
//     (a white key whose p lies on its wide front part: back = the wide part's end minus
//     kStrikeEdgeMm, since its narrow part leaves two neighbouring fingers no room side by side);
//   hold (onset to the chord's earliest release): the pad stays where it struck and the finger
//     reaches +-slackMm from its reference posture by flexing: the strike range widened by slack.
// Chords take the intersection over their notes, as the lateral constraints do. A chord whose
// fingers cannot all strike near their ideals together strikes anywhere on its keys instead (the
// pad window [p - slack, p + slack] above becomes [front, back], for the strike and the hold),
// and where even that has nothing in common it splits per note as the lateral constraints do.
// So does a chord struck while earlier chords are held, where near its ideals it would leave
// their hold ranges (those having a common part) and anywhere on its keys it would not.
// Notes outside the keyboard get no constraint. A note of a chord held more than longerHoldSec
// beyond the chord's earliest release also keeps its own hold range until its release (before
// its chord's constraints, which win where they conflict, as later ones do; none where
// longerHoldSec < 0).
struct DepthModel {
  std::array<double, kFingers> idealDepthMm{25.0, 45.0, 50.0, 45.0, 40.0};
  double slackMm = 20.0;
  double longerHoldSec = 0.05;
};

std::vector<IntervalConstraint> depthConstraints(const Piece& piece, std::span<const int> fingers,
                                                 Hand side, const Keyboard& keyboard,
                                                 const DepthModel& model,
                                                 std::span<const double> padForwardMm);

// The strike point of each note of `side` with the wrist at y = wristY(onset): depth =
// clamp(wristY + padForward_f, front + e, back - e) on the key's strikable range (e =
// kStrikeEdgeMm; a depth within e of a white key's step moves to e in front of it), and x on the key: the
// centre line (the front part's centre for white keys), or the narrow part's centre where a white
// key's depth is beyond its wide front part. Notes of the other hand, unfingered notes and notes
// outside the keyboard keep (0, 0).
// Strike points keep this far inside a key's depth range and off a white key's step from its
// wide part to its narrow part (a pad on an edge sits half on the neighbour as the hand moves).
inline constexpr double kStrikeEdgeMm = 3.0;
struct StrikePoint {
  double xMm = 0.0;
  double yMm = 0.0;
};
// With fingerGapMm (per finger 1..5, the least lateral distance between its pad and the next
// finger's, 0 for none), two notes held together by neighbouring fingers (a semitone or a close
// chord) move apart on their keys, each half of what is missing as far as its key allows: pads
// as close as the knuckles are apart keep the fingers parallel, where closer pads would make the
// two fingers lean into each other.
std::vector<StrikePoint> strikePoints(const Piece& piece, std::span<const int> fingers, Hand side,
                                      const Keyboard& keyboard, const ContainedSpline& wristY,
                                      std::span<const double> padForwardMm,
                                      std::span<const double> fingerGapMm = {});

}  // namespace kenban
