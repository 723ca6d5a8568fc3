// Sections: geometry helpers; key-press accuracy; per-frame checks (F1, joints, collisions,
// accidental presses); hand speed.
#include "motion/check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <set>

#include "music/pitch.h"

namespace kenban {

// --- geometry helpers ---------------------------------------------------------------------------
int keyUnder(const Keyboard& kb, double x, double y) {
  const KeyboardConfig& c = kb.config();
  if (y < 0.0 || y > c.whiteKeyLengthMm) return -1;
  // The white key by its slot; then a black key beside it, which lies over the white keys' backs.
  const double pitchMm = c.whiteKeyPitchMm;
  int white = -1;
  const KeyGeometry& lowest = kb.key(kb.lowest());
  const double left = lowest.lateralMm - pitchMm / 2;  // the lowest key is white on every layout
  const int slot = static_cast<int>(std::floor((x - left) / pitchMm));
  // Walk to the slot's white key (few steps from an estimate of 12/7 semitones per slot).
  int p = kb.lowest() + static_cast<int>(slot * 12 / 7);
  p = std::clamp(p, kb.lowest(), kb.highest());
  for (int guard = 0; guard < 24; ++guard) {
    if (Keyboard::isBlack(p)) {
      ++p;
      if (p > kb.highest()) break;
      continue;
    }
    const double l = kb.key(p).lateralMm - pitchMm / 2;
    if (x < l) {
      if (p == kb.lowest()) break;
      --p;
    } else if (x >= l + pitchMm) {
      if (p == kb.highest()) break;
      ++p;
    } else {
      white = p;
      break;
    }
  }
  if (white < 0) return -1;
  for (int b : {white - 1, white + 1}) {
    if (!kb.contains(b) || !Keyboard::isBlack(b)) continue;
    const KeyGeometry& k = kb.key(b);
    if (std::abs(x - k.lateralMm) <= k.widthMm / 2 && y >= c.blackFrontMm &&
        y <= c.blackFrontMm + c.blackKeyLengthMm) {
      return b;
    }
  }
  return white;
}

namespace {

// The pad is on the key's strikable surface (x within its strikable width at that depth).
bool onKey(const KeyGeometry& k, const glm::dvec3& pad, double pitchMm) {
  if (pad.y < k.depthFrontMm - 1e-9 || pad.y > k.depthBackMm + 1e-9) return false;
  const LateralRange r = strikableWidthAt(k, pad.y, pitchMm);
  return pad.x >= r.loMm - 1e-9 && pad.x <= r.hiMm + 1e-9;
}

std::string noteText(const Piece& piece, int i) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "note %d (%s at %.3f s)", i, spellPitch(piece.notes[i].pitch).c_str(),
                piece.notes[i].onsetSec);
  return buf;
}

std::size_t frameAtOrAfter(const Motion& m, double t) {
  const auto it = std::lower_bound(m.frameTimes.begin(), m.frameTimes.end(), t - 1e-9);
  return std::min<std::size_t>(it - m.frameTimes.begin(), m.frameTimes.size() - 1);
}

}  // namespace

MotionCheckReport checkMotion(const Piece& piece, std::span<const int> fingers, const Keyboard& kb,
                              const HandModel& hand, const Motion& motion,
                              const MotionCheckConfig& cfg) {
  MotionCheckReport rep;
  const double pitchMm = kb.config().whiteKeyPitchMm;
  const std::size_t nf = motion.frameTimes.size();
  auto addExample = [&](std::vector<std::string>& list, const std::string& s) {
    if (list.size() < cfg.maxListed) list.push_back(s);
  };

  // --- key-press accuracy ---
  for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
    const Note& n = piece.notes[i];
    if (fingers[i] < 1 || fingers[i] > 5 || (n.hand != Hand::Right && n.hand != Hand::Left)) continue;
    ++rep.notes;
    if (!kb.contains(n.pitch) || nf == 0) {
      addExample(rep.inaccurate, noteText(piece, i) + ": outside the keyboard");
      continue;
    }
    const HandMotion& hm = n.hand == Hand::Right ? motion.right : motion.left;
    const std::size_t fi = frameAtOrAfter(motion, n.onsetSec);
    const HandPose pose = HandPose::fromParams(hm.frames[fi]);
    const glm::dvec3 pad = padPosition(hand, n.hand, pose, fingers[i] - 1);
    const KeyGeometry& k = kb.key(n.pitch);
    const bool lateral = onKey(k, pad, pitchMm);
    const double pressed = (k.topZMm - pad.z) / k.travelMm;
    if (lateral && pressed >= cfg.pressedShare - 1e-9) {
      ++rep.notesAccurate;
    } else {
      char buf[160];
      std::snprintf(buf, sizeof buf, ": finger %d pad at (%.1f, %.1f, %.1f) mm, %s, pressed %.0f %%",
                    fingers[i], pad.x, pad.y, pad.z, lateral ? "on the key" : "off the key",
                    100.0 * pressed);
      addExample(rep.inaccurate, noteText(piece, i) + buf);
    }
  }

  // --- per-frame checks ---
  // Notes sounding per frame, and which key each finger is playing (a stroke owns its key from
  // the frame it starts moving to the frame it is back).
  std::vector<std::vector<int>> sounding(nf);
  for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
    const Note& n = piece.notes[i];
    if (fingers[i] < 1 || !kb.contains(n.pitch)) continue;
    if (n.hand != Hand::Right && n.hand != Hand::Left) continue;
    for (std::size_t f = frameAtOrAfter(motion, n.onsetSec); f < nf && motion.frameTimes[f] < n.offsetSec; ++f) {
      sounding[f].push_back(i);
    }
  }
  // Each finger's own keys over time: from a little before its onset to a little after its
  // offset (the stroke's lead and release), sorted by start.
  struct Window {
    double t0, t1;
    int pitch;
  };
  // (A key struck again while an earlier note on it sounds is held on by the new strike to the
  // later end: keyHeldUntil, motion.h.)
  std::array<std::array<std::vector<Window>, kFingers>, 2> own;
  const std::vector<double> heldUntil = keyHeldUntil(piece);
  for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
    const Note& n = piece.notes[i];
    if (fingers[i] < 1 || fingers[i] > 5 || (n.hand != Hand::Right && n.hand != Hand::Left)) continue;
    own[n.hand == Hand::Left][fingers[i] - 1].push_back(
        {n.onsetSec - 0.2, std::max(n.offsetSec, heldUntil[i]) + 0.2, n.pitch});
  }
  for (auto& h : own) {
    for (auto& v : h) std::sort(v.begin(), v.end(), [](const Window& a, const Window& b) { return a.t0 < b.t0; });
  }
  auto playing = [&](Hand side, int q, int pitch, double t) {
    const std::vector<Window>& v = own[side == Hand::Left][q];
    auto it = std::upper_bound(v.begin(), v.end(), t, [](double x, const Window& w) { return x < w.t0; });
    for (int k = 0; k < 16 && it != v.begin(); ++k) {
      --it;
      if (it->pitch == pitch && it->t1 >= t) return true;
    }
    return false;
  };
  // Per note: the next onset of the same finger (same hand) and of the same key (notes struck
  // together do not count), for the causes of missed key-frames.
  const std::size_t nn = piece.notes.size();
  std::vector<double> nextOfFinger(nn, std::numeric_limits<double>::infinity()), nextOfKey = nextOfFinger;
  {
    std::vector<int> order(nn);
    for (std::size_t i = 0; i < nn; ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return piece.notes[a].onsetSec < piece.notes[b].onsetSec; });
    std::map<std::pair<int, int>, std::vector<int>> byFinger;
    std::map<int, std::vector<int>> byKey;
    for (int i : order) {
      const Note& n = piece.notes[i];
      byFinger[{static_cast<int>(n.hand), fingers[i]}].push_back(i);
      byKey[n.pitch].push_back(i);
    }
    auto fill = [&](const std::vector<int>& v, std::vector<double>& next) {
      for (std::size_t a = 0; a < v.size(); ++a) {
        std::size_t b = a + 1;
        while (b < v.size() && piece.notes[v[b]].onsetSec <= piece.notes[v[a]].onsetSec + 1e-6) ++b;
        next[v[a]] = b < v.size() ? piece.notes[v[b]].onsetSec : std::numeric_limits<double>::infinity();
      }
    };
    for (auto& [k, v] : byFinger) fill(v, nextOfFinger);
    for (auto& [k, v] : byKey) fill(v, nextOfKey);
  }
  std::vector<long> letGoFrames(nn, 0);
  double f1Sum = 0.0, pSum = 0.0, rSum = 0.0;
  double boundSum = 0.0;
  long boundFrames = 0;
  // How many of one hand's sounding keys (lateral positions, sorted) a hand holds at most.
  const double widest = hand.spanMaxMm[0][kFingers - 1] + kb.config().whiteKeyPitchMm;
  auto holdable = [&](const std::vector<double>& xs) {
    std::size_t best = 0;
    for (std::size_t a = 0, b = 0; a < xs.size(); ++a) {
      while (b < xs.size() && xs[b] - xs[a] <= widest) ++b;
      best = std::max(best, std::min<std::size_t>(b - a, kFingers));
    }
    return best;
  };
  // Per note, the last moment any motion could hold its key: its release, or sooner, where its
  // hand strikes a key beyond the widest span from it, or its key again (a key let go sounds
  // again when pressed, so it is not pressed again silently).
  std::vector<double> holdableUntil(nn);
  {
    std::array<std::vector<int>, 2> byOnset;
    for (std::size_t i = 0; i < nn; ++i) {
      holdableUntil[i] = piece.notes[i].offsetSec;
      const Note& n = piece.notes[i];
      if (fingers[i] >= 1 && kb.contains(n.pitch) && (n.hand == Hand::Right || n.hand == Hand::Left)) {
        byOnset[n.hand == Hand::Left].push_back(static_cast<int>(i));
      }
    }
    for (std::vector<int>& v : byOnset) {
      std::sort(v.begin(), v.end(), [&](int a, int b) { return piece.notes[a].onsetSec < piece.notes[b].onsetSec; });
      for (std::size_t a = 0; a < v.size(); ++a) {
        const Note& na = piece.notes[v[a]];
        const double xa = kb.key(na.pitch).lateralMm;
        double& until = holdableUntil[v[a]];
        for (std::size_t b = a + 1; b < v.size() && piece.notes[v[b]].onsetSec < until; ++b) {
          const Note& nb = piece.notes[v[b]];
          if (nb.onsetSec < na.onsetSec + kChordWindowSec) continue;
          if (nb.pitch == na.pitch || std::abs(kb.key(nb.pitch).lateralMm - xa) > widest) until = nb.onsetSec;
        }
      }
    }
  }
  for (std::size_t f = 0; f < nf; ++f) {
    std::set<int> down;      // keys pressed by pads
    std::set<int> expected;  // keys of the notes sounding
    for (int i : sounding[f]) expected.insert(piece.notes[i].pitch);
    {
      std::set<int> ofHand[2], still[2];  // the hand's sounding keys; those it may still hold
      for (int i : sounding[f]) {
        const int h = piece.notes[i].hand == Hand::Left ? 1 : 0;
        ofHand[h].insert(piece.notes[i].pitch);
        if (motion.frameTimes[f] < holdableUntil[i]) still[h].insert(piece.notes[i].pitch);
      }
      std::size_t all = 0, held = 0;
      for (int h = 0; h < 2; ++h) {
        std::vector<double> xs;
        for (int k : still[h]) xs.push_back(kb.key(k).lateralMm);
        all += ofHand[h].size();
        held += holdable(xs);
      }
      if (all > 0) {
        const double r = static_cast<double>(held) / static_cast<double>(all);
        boundSum += 2 * r / (1 + r);
        ++boundFrames;
      }
    }
    for (const HandMotion* hm : {&motion.right, &motion.left}) {
      if (!hm->used) continue;
      if (!std::all_of(hm->frames[f].begin(), hm->frames[f].end(), [](double v) { return std::isfinite(v); })) {
        ++rep.nonFiniteFrames;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s hand, %.3f s", handName(hm->side), motion.frameTimes[f]);
        addExample(rep.nonFiniteExamples, buf);
        continue;
      }
      const HandPose pose = HandPose::fromParams(hm->frames[f]);
      const HandGeometry g = forwardKinematics(hand, hm->side, pose);
      // Joint limits.
      for (int q = 0; q < kFingers; ++q) {
        for (int j = 0; j < kJoints; ++j) {
          const JointRange& r = hand.jointLimits[q][j];
          const double v = pose.jointDeg[q][j];
          if (v < r.minDeg - 1e-6 || v > r.maxDeg + 1e-6) {
            ++rep.jointViolations;
            char buf[128];
            std::snprintf(buf, sizeof buf, "%s hand, %.3f s: finger %d joint %d at %.2f deg (range %.0f..%.0f)",
                          handName(hm->side), motion.frameTimes[f], q + 1, j, v, r.minDeg, r.maxDeg);
            addExample(rep.jointExamples, buf);
          }
        }
      }
      // Collisions between the capsules of different fingers. The thumb passing under a
      // finger (see thumbUnderContacts) is not one.
      for (int a = 0; a < kFingers; ++a) {
        for (int b = a + 1; b < kFingers; ++b) {
          const FingerGeometry& fa = g.fingers[a];
          const FingerGeometry& fb = g.fingers[b];
          bool hit = false, under = false;
          for (int sa = 0; sa < 3 && !hit; ++sa) {
            for (int sb = 0; sb < 3 && !hit; ++sb) {
              const SegmentClosest c = segmentClosest(fa.jointMm[sa], fa.jointMm[sa + 1], fb.jointMm[sb],
                                                      fb.jointMm[sb + 1]);
              if (c.distance >= fa.radiusMm[sa] + fb.radiusMm[sb]) continue;
              if (a == 0 && thumbPassesUnder(c, fa.radiusMm[sa], fb.radiusMm[sb])) {
                under = true;
              } else {
                hit = true;
              }
            }
          }
          if (under && !hit) ++rep.thumbUnderContacts;
          if (hit) {
            ++rep.collisions;
            char buf[128];
            std::snprintf(buf, sizeof buf, "%s hand, %.3f s: fingers %d and %d touch",
                          handName(hm->side), motion.frameTimes[f], a + 1, b + 1);
            addExample(rep.collisionExamples, buf);
          }
        }
      }
      // Pads: keys pressed, and accidental presses.
      for (int q = 0; q < kFingers; ++q) {
        const glm::dvec3& pad = g.fingers[q].padMm;
        const int k = keyUnder(kb, pad.x, pad.y);
        if (k < 0) continue;
        const KeyGeometry& key = kb.key(k);
        if (pad.z >= key.topZMm) continue;
        const double t = motion.frameTimes[f];
        const bool mine = playing(hm->side, q, k, t);
        if (!mine) {
          ++rep.accidentalPresses;
          char buf[128];
          std::snprintf(buf, sizeof buf, "%s hand, %.3f s: finger %d below the top of %s",
                        handName(hm->side), t, q + 1, spellPitch(k).c_str());
          addExample(rep.accidentalExamples, buf);
          continue;
        }
        if ((key.topZMm - pad.z) >= cfg.downShare * key.travelMm) down.insert(k);
      }
    }
    for (int i : sounding[f]) {
      const Note& n = piece.notes[i];
      ++rep.keyFramesExpected;
      if (down.count(n.pitch)) continue;
      const double t = motion.frameTimes[f];
      if (nextOfKey[i] < n.offsetSec + cfg.edgeSec && nextOfKey[i] - t < cfg.fingerMoveSec) {
        ++rep.missedRestrike;
      } else if (nextOfFinger[i] < n.offsetSec || nextOfFinger[i] - t < cfg.fingerMoveSec) {
        ++rep.missedFingerMoves;
      } else if (t - n.onsetSec < cfg.edgeSec || n.offsetSec - t < cfg.edgeSec) {
        ++rep.missedEdges;
      } else {
        ++rep.missedLetGo;
        ++letGoFrames[i];
      }
    }
    if (down.empty() && expected.empty()) continue;
    int both = 0;
    for (int k : down) both += expected.count(k) ? 1 : 0;
    const double p = down.empty() ? 0.0 : static_cast<double>(both) / down.size();
    const double r = expected.empty() ? 0.0 : static_cast<double>(both) / expected.size();
    pSum += p;
    rSum += r;
    f1Sum += (p + r) > 0 ? 2 * p * r / (p + r) : 0.0;
    ++rep.framesScored;
  }
  if (boundFrames > 0) rep.f1Bound = boundSum / static_cast<double>(boundFrames);
  if (rep.framesScored > 0) {
    rep.f1 = f1Sum / rep.framesScored;
    rep.precision = pSum / rep.framesScored;
    rep.recall = rSum / rep.framesScored;
  }

  {
    std::vector<int> order;
    for (std::size_t i = 0; i < nn; ++i) {
      if (letGoFrames[i] > 0) order.push_back(static_cast<int>(i));
    }
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return letGoFrames[a] != letGoFrames[b] ? letGoFrames[a] > letGoFrames[b] : a < b;
    });
    for (std::size_t k = 0; k < order.size() && k < cfg.heldListed; ++k) {
      const int i = order[k];
      const Note& n = piece.notes[i];
      char buf[128];
      std::snprintf(buf, sizeof buf, ", %s hand, finger %d, sounds %.2f s: not held for %.2f s", handName(n.hand),
                    fingers[i], n.offsetSec - n.onsetSec, letGoFrames[i] / motion.fps);
      rep.letGoNotes.push_back(noteText(piece, i) + buf);
    }
  }

  // --- hand speed ---
  for (const HandMotion* hm : {&motion.right, &motion.left}) {
    if (!hm->used || nf < 2) continue;
    double& peak = hm->side == Hand::Right ? rep.peakSpeedRightMps : rep.peakSpeedLeftMps;
    double lastFlag = -1.0;
    for (std::size_t f = 1; f < nf; ++f) {
      const double v = std::abs(hm->frames[f][0] - hm->frames[f - 1][0]) /
                       (motion.frameTimes[f] - motion.frameTimes[f - 1]) / 1000.0;
      peak = std::max(peak, v);
      if (v > cfg.speedFlagMps && motion.frameTimes[f] > lastFlag + 0.25) {
        lastFlag = motion.frameTimes[f];
        // The next note of this hand: the one the hand is hurrying to.
        int best = -1;
        for (int i = 0; i < static_cast<int>(piece.notes.size()); ++i) {
          const Note& n = piece.notes[i];
          if (n.hand != hm->side || n.onsetSec < motion.frameTimes[f]) continue;
          if (best < 0 || n.onsetSec < piece.notes[best].onsetSec) best = i;
        }
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s hand at %.3f s: %.1f m/s", handName(hm->side),
                      motion.frameTimes[f], v);
        addExample(rep.fastNotes, std::string(buf) + (best >= 0 ? ", toward " + noteText(piece, best) : ""));
      }
    }
  }
  return rep;
}

}  // namespace kenban
