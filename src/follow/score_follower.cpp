// Sections: costs, emission, window, reset and loop, one note.
#include "follow/score_follower.h"

#include <algorithm>
#include <cmath>

namespace kenban::follow {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t bit(int k) { return k >= 0 && k < 64 ? std::uint64_t{1} << k : 0; }
bool played(std::uint64_t mask, int k) { return (mask & bit(k)) != 0; }

}  // namespace

ScoreFollower::ScoreFollower(const ExpectedScore& score, FollowerOptions options)
    : score_(score), options_(options), hyps_(score.chords.size()), stamp_(score.chords.size(), 0) {
  reset(0, 1.0);
}

// --- costs --------------------------------------------------------------------------------------
double ScoreFollower::ioiCost(double playedSec, double expectedSec) const {
  const double soft = options_.ioiSoftSec;
  const double r = std::log((std::max(0.0, playedSec) + soft) / (std::max(0.0, expectedSec) + soft));
  return std::min(options_.timingCapCost, r * r / (2.0 * options_.ioiSigma * options_.ioiSigma));
}

double ScoreFollower::absoluteCost(double deviationSec) const {
  const double s = options_.absoluteSigmaSec;
  return std::min(options_.timingCapCost, deviationSec * deviationSec / (2.0 * s * s));
}

double ScoreFollower::fixedDueSec(int chord, double timeSec) const {
  const FixedTimeline& f = *fixed_;
  const double s = score_.chords[chord].onsetSec;
  double due = f.originPerfSec + (s - f.originScoreSec) * f.tempo;
  if (looping() && s >= loopASec_ && s < loopBSec_ && due < timeSec) {
    // The pass of the loop whose due time is nearest the note.
    const double periodSec = (loopBSec_ - loopASec_) * f.tempo;
    if (periodSec > 0.0) due += std::max(0.0, std::round((timeSec - due) / periodSec)) * periodSec;
  }
  return due;
}

int ScoreFollower::unplayed(int chord, std::uint64_t mask) const {
  const int n = score_.chords[chord].noteCount;
  int count = 0;
  for (int k = 0; k < n; ++k) count += played(mask, k) ? 0 : 1;
  return count;
}

// --- emission -----------------------------------------------------------------------------------
ScoreFollower::Emission ScoreFollower::emit(const Hyp& h, int chord, int pitch) const {
  const ExpectedChord& c = score_.chords[chord];
  bool repeat = false;
  int nearest = -1;
  int nearestDist = 1 << 20;
  for (int k = 0; k < c.noteCount; ++k) {
    const int p = score_.notes[c.firstNote + k].pitch;
    const bool done = played(h.mask, k);
    if (p == pitch) {
      if (!done) return {0.0, NoteMatch::Match, chord, k};
      repeat = true;
    } else if (!done && std::abs(p - pitch) < nearestDist) {
      nearestDist = std::abs(p - pitch);
      nearest = k;
    }
  }
  if (h.prevChord >= 0) {
    const ExpectedChord& pc = score_.chords[h.prevChord];
    const bool near = scoreDelta(h.prevChord, chord) <= options_.nearChordsSec;
    for (int k = 0; k < pc.noteCount; ++k) {
      if (score_.notes[pc.firstNote + k].pitch == pitch && !played(h.prevMask, k)) {
        return {near ? options_.leftoverNearLogP : options_.leftoverLogP, NoteMatch::Leftover, h.prevChord, k};
      }
    }
  }
  for (int i = 0; i < h.olderCount; ++i) {
    const ExpectedNote& n = score_.notes[h.older[i]];
    if (n.pitch == pitch) return {options_.leftoverNearLogP, NoteMatch::Leftover, n.chord, h.older[i] - score_.chords[n.chord].firstNote, i};
  }
  // A wrong pitch is read only where it is likelier than an extra note.
  const double wrong = nearestDist <= 2 ? options_.wrongNearLogP : options_.wrongLogP;
  if (repeat || nearest < 0 || wrong <= options_.extraLogP) return {options_.extraLogP, NoteMatch::Extra, chord, -1};
  return {wrong, NoteMatch::Wrong, chord, nearest};
}

void ScoreFollower::carryOlder(Hyp& to, const Hyp& from, int p, int j, int newPrev) const {
  to.olderCount = 0;
  const auto near = [&](int chord) { return chord != j && scoreDelta(chord, j) <= options_.nearChordsSec; };
  const auto keep = [&](int note) {
    const ExpectedNote& n = score_.notes[note];
    if (n.chord == newPrev || !near(n.chord) || to.olderCount >= kMaxOlder) return;
    to.older[to.olderCount++] = note;
  };
  for (int i = 0; i < from.olderCount; ++i) keep(from.older[i]);
  const auto keepUnplayed = [&](int chord, std::uint64_t mask) {
    if (chord < 0 || chord == newPrev || !near(chord)) return;
    const ExpectedChord& c = score_.chords[chord];
    for (int k = 0; k < c.noteCount; ++k) {
      if (!played(mask, k)) keep(c.firstNote + k);
    }
  };
  if (from.prevChord != p) keepUnplayed(from.prevChord, from.prevMask);
  keepUnplayed(p, from.mask);
  // The chords skipped between p and j, all of whose notes are unplayed.
  int c = nextChord(p);
  for (int k = 0; k < options_.maxSkipChords && c >= 0 && c != j && c != p; ++k, c = nextChord(c)) keepUnplayed(c, 0);
}

void ScoreFollower::applyEmission(Hyp& h, int chord, const Emission& e, double /*timeSec*/) const {
  FollowStep& s = h.step;
  s = FollowStep{};
  s.match = e.match;
  s.chord = chord;
  s.tempo = h.tempo;
  switch (e.match) {
    case NoteMatch::Match:
    case NoteMatch::Wrong:
      if (e.match == NoteMatch::Match) h.mask |= bit(e.k);
      s.expectedNote = score_.chords[chord].firstNote + e.k;
      s.noteChord = chord;
      s.dueSec = h.dueSec;
      s.chordStartSec = h.chordStartSec;
      break;
    case NoteMatch::Leftover:
      s.expectedNote = score_.chords[e.chord].firstNote + e.k;
      s.noteChord = e.chord;
      if (e.older >= 0) {
        // A note of an earlier chord of a rolled or spread group: not timed on its own.
        h.older[e.older] = h.older[--h.olderCount];
        s.dueSec = kNaN;
        s.chordStartSec = kNaN;
      } else {
        h.prevMask |= bit(e.k);
        s.dueSec = h.prevDueSec;
        s.chordStartSec = h.prevStartSec;
      }
      break;
    case NoteMatch::Extra:
      s.dueSec = kNaN;
      break;
  }
}

void ScoreFollower::candidate(Hyp& best, const Hyp& c) const {
  if (c.logp > best.logp) best = c;
}

// --- window -------------------------------------------------------------------------------------
int ScoreFollower::nextChord(int chord) const {
  if (looping() && chord >= loopFirst_ && chord <= loopLast_) return chord == loopLast_ ? loopFirst_ : chord + 1;
  return chord + 1 < score_.chordCount() ? chord + 1 : -1;
}

int ScoreFollower::prevChord(int chord) const {
  if (looping() && chord >= loopFirst_ && chord <= loopLast_) return chord == loopFirst_ ? loopLast_ : chord - 1;
  return chord - 1;
}

double ScoreFollower::scoreDelta(int i, int j) const {
  const double si = score_.chords[i].onsetSec;
  const double sj = score_.chords[j].onsetSec;
  if (looping() && j <= i) return (loopBSec_ - si) + (sj - loopASec_);
  return sj - si;
}

void ScoreFollower::rebuildWindow() {
  const int n = score_.chordCount();
  std::vector<int> w;
  if (n > 0) {
    const int center = bestChord_ >= 0 ? bestChord_ : startChord_;
    const int back = options_.windowBackChords;
    const int ahead = options_.windowAheadChords;
    if (looping()) {
      const int m = loopLast_ - loopFirst_ + 1;
      if (m <= back + ahead + 1) {
        for (int c = loopFirst_; c <= loopLast_; ++c) w.push_back(c);
      } else {
        for (int d = -back; d <= ahead; ++d) w.push_back(loopFirst_ + ((center - loopFirst_ + d) % m + m) % m);
      }
      for (int c = loopFirst_; c < std::min(loopLast_ + 1, loopFirst_ + options_.restartChords); ++c) w.push_back(c);
    } else {
      for (int c = std::max(0, center - back); c <= std::min(n - 1, center + ahead); ++c) w.push_back(c);
      for (int c = 0; c < std::min(n, options_.restartChords); ++c) w.push_back(c);
      for (int c = startChord_; c < std::min(n, startChord_ + options_.restartChords); ++c) w.push_back(c);
    }
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
  }
  ++generation_;
  for (int c : w) stamp_[c] = generation_;
  for (int c : window_) {
    if (stamp_[c] != generation_) hyps_[c].logp = kNone;
  }
  window_ = std::move(w);
}

// --- reset and loop -----------------------------------------------------------------------------
void ScoreFollower::reset(int startChord, double tempo, std::optional<double> startDueSec) {
  for (int c : window_) hyps_[c].logp = kNone;
  window_.clear();
  startChord_ = std::clamp(startChord, 0, std::max(0, score_.chordCount() - 1));
  startDueSec_ = startDueSec;
  start_ = Hyp{};
  start_.logp = 0.0;
  start_.tempo = std::clamp(tempo, options_.minTempo, options_.maxTempo);
  start_.chordStartSec = startDueSec.value_or(0.0);
  bestChord_ = -1;
  rebuildWindow();
}

bool ScoreFollower::setLoop(double aSec, double bSec) {
  const int first = score_.chordAtOrAfter(aSec);
  const int last = score_.chordAtOrAfter(bSec) - 1;
  if (!(bSec > aSec) || last < first) {
    clearLoop();
    return false;
  }
  loopFirst_ = first;
  loopLast_ = last;
  loopASec_ = aSec;
  loopBSec_ = bSec;
  if (bestChord_ >= first && bestChord_ <= last) {
    for (int c : window_) {
      if (c < first || c > last) hyps_[c].logp = kNone;
    }
    if (startChord_ < first || startChord_ > last) start_.logp = kNone;
    rebuildWindow();
  } else {
    reset(first, tempo());
  }
  return true;
}

void ScoreFollower::clearLoop() {
  loopFirst_ = loopLast_ = -1;
  rebuildWindow();
}

int ScoreFollower::settledBefore(int chord) const {
  constexpr int kMaxSteps = 16;
  int d = chord - 2;
  for (int k = 0; k < kMaxSteps && d >= 0 && d < chord && scoreDelta(d, chord) <= options_.nearChordsSec; ++k) --d;
  return d;
}

double ScoreFollower::anchorScoreSec() const {
  return bestChord_ >= 0 ? hyps_[bestChord_].anchorScoreSec : score_.chords[startChord_].onsetSec;
}

double ScoreFollower::anchorSec() const { return bestChord_ >= 0 ? hyps_[bestChord_].anchorSec : start_.chordStartSec; }

double ScoreFollower::chordStartSec() const {
  return bestChord_ >= 0 ? hyps_[bestChord_].chordStartSec : start_.chordStartSec;
}

double ScoreFollower::tempo() const { return bestChord_ >= 0 ? hyps_[bestChord_].tempo : start_.tempo; }

bool ScoreFollower::notePlayedInPath(int expectedNote) const {
  if (bestChord_ < 0 || expectedNote < 0) return false;
  const ExpectedNote& n = score_.notes[expectedNote];
  const Hyp& h = hyps_[bestChord_];
  const int k = expectedNote - score_.chords[n.chord].firstNote;
  if (n.chord == bestChord_) return played(h.mask, k);
  if (n.chord == h.prevChord) return played(h.prevMask, k);
  return false;
}

// --- one note -----------------------------------------------------------------------------------
FollowStep ScoreFollower::noteOn(double timeSec, int pitch) {
  const double t = timeSec;
  const double wt = options_.timingWeight;
  FollowStep none;
  none.chord = none.previousChord = bestChord_;
  none.dueSec = kNaN;
  if (window_.empty()) return none;

  const Hyp* bestOld = start_.logp > kNone ? &start_ : nullptr;
  int bestOldChord = -1;
  for (int c : window_) {
    if (hyps_[c].logp > (bestOld ? bestOld->logp : kNone)) {
      bestOld = &hyps_[c];
      bestOldChord = c;
    }
  }
  const int loopSize = looping() ? loopLast_ - loopFirst_ + 1 : 0;

  scratch_.assign(window_.size(), Hyp{});
  for (std::size_t w = 0; w < window_.size(); ++w) {
    const int j = window_[w];
    Hyp& best = scratch_[w];

    // Stay: another note of the chord, or an extra one.
    if (const Hyp& h = hyps_[j]; h.logp > kNone) {
      const Emission e = emit(h, j, pitch);
      Hyp c = h;
      // An extra note may come at any time; the chord's own notes should come together, and
      // closer than the interval to the next chord (in a fast run a late note is the next one).
      double spread = options_.chordSpreadSec;
      double scale = options_.chordSpreadScaleSec;
      if (const int next = nextChord(j); next >= 0 && next != j) {
        const double ioi = h.tempo * scoreDelta(j, next);
        spread = std::min(spread, 0.4 * ioi);
        scale = std::max(1e-3, std::min(scale, 0.5 * ioi));
      }
      const double late = e.match == NoteMatch::Extra ? 0.0 : std::max(0.0, t - h.chordStartSec - spread) / scale;
      Emission use = e;
      double timing = std::min(options_.timingCapCost, late * late);
      if (e.match == NoteMatch::Wrong && e.logp - wt * timing < options_.extraLogP) {
        use = Emission{options_.extraLogP, NoteMatch::Extra, j, -1};  // too late for a note of the chord
        timing = 0.0;
      }
      c.logp = h.logp + use.logp - wt * timing;
      applyEmission(c, j, use, t);
      c.step.move = Move::Stay;
      candidate(best, c);
    }

    // Advance from the chord before, or skip the chords between.
    int p = j;
    double skipLogP = 0.0;  // of the chords skipped between p and j
    double anchorScore = score_.chords[j].onsetSec;  // the earliest near chord skipped, else j
    for (int k = 1; k <= options_.maxSkipChords + 1; ++k) {
      if (k > 1) {
        const bool near = scoreDelta(p, j) <= options_.nearChordsSec;
        skipLogP += near ? options_.skipNearLogP : options_.skipLogP;
        if (near) anchorScore = score_.chords[p].onsetSec;
      }
      p = prevChord(p);
      if (p < 0 || p == j) break;
      const Hyp& s = hyps_[p];
      if (!(s.logp > kNone)) continue;
      const int skipped = k - 1;
      const double ds = scoreDelta(p, j);
      Hyp c;
      c.tempo = s.tempo;
      double timing = 0.0;
      double due = 0.0;
      if (fixed_) {
        due = fixedDueSec(j, t);
        timing = absoluteCost(t - due);
      } else {
        due = s.chordStartSec + s.tempo * ds;
        timing = ioiCost(t - s.chordStartSec, s.tempo * ds);
      }
      c.chordStartSec = t;
      c.dueSec = due;
      c.prevChord = skipped == 0 ? p : prevChord(j);
      c.prevMask = skipped == 0 ? s.mask : 0;
      c.prevDueSec = skipped == 0 ? s.dueSec : kNaN;
      c.prevStartSec = skipped == 0 ? s.chordStartSec : t;
      carryOlder(c, s, p, j, c.prevChord);
      const Emission e = emit(c, j, pitch);
      c.logp = s.logp + skipLogP + unplayed(p, s.mask) * options_.unplayedLogP - wt * timing + e.logp;
      // Near chords played together are one gesture: its start stays the anchor, and the tiny
      // interval between them says nothing of the tempo.
      const bool together = ds <= options_.nearChordsSec && t - s.chordStartSec <= options_.chordSpreadSec;
      c.anchorScoreSec = together ? s.anchorScoreSec : anchorScore;
      c.anchorSec = together ? s.anchorSec : t;
      if (options_.adaptTempo && !fixed_ && e.match == NoteMatch::Match && ds > 1e-6 && !together) {
        const double inst = std::clamp((t - s.chordStartSec) / ds, s.tempo * 0.5, s.tempo * 2.0);
        const double alpha = std::min(0.5, ds / options_.tempoMemoryScoreSec);
        c.tempo = std::clamp(s.tempo + alpha * (inst - s.tempo), options_.minTempo, options_.maxTempo);
      }
      applyEmission(c, j, e, t);
      c.step.move = j <= p ? Move::Wrap : skipped > 0 ? Move::Skip : Move::Advance;
      candidate(best, c);
    }

    // From before the start.
    if (start_.logp > kNone) {
      int d = j - startChord_;
      if (looping() && startChord_ >= loopFirst_ && startChord_ <= loopLast_) d = ((d % loopSize) + loopSize) % loopSize;
      if (d >= 0 && d <= options_.maxSkipChords) {
        Hyp c;
        c.tempo = start_.tempo;
        double timing = 0.0;
        double due = kNaN;
        if (fixed_) {
          due = fixedDueSec(j, t);
          timing = absoluteCost(t - due);
        } else if (startDueSec_) {
          due = *startDueSec_ + start_.tempo * (score_.chords[j].onsetSec - score_.chords[startChord_].onsetSec);
          timing = absoluteCost(t - due);
        }
        c.chordStartSec = t;
        c.anchorScoreSec = score_.chords[j].onsetSec;
        c.anchorSec = t;
        c.dueSec = due;
        c.prevChord = j != startChord_ ? prevChord(j) : -1;
        c.prevDueSec = kNaN;
        c.prevStartSec = t;
        const Emission e = emit(c, j, pitch);
        c.logp = start_.logp + d * options_.skipLogP - wt * timing + e.logp;
        applyEmission(c, j, e, t);
        c.step.move = d > 0 ? Move::Skip : Move::Advance;
        candidate(best, c);
      }
    }

    // A jump from the best path to anywhere in the window, landing on a right note (a jump that
    // lands on a wrong one never explains the notes better than staying).
    if (bestOld && bestOldChord != j && emit(Hyp{}, j, pitch).match == NoteMatch::Match) {
      Hyp c;
      c.tempo = bestOld->tempo;
      double timing = options_.timingCapCost;
      double due = kNaN;
      if (fixed_) {
        due = fixedDueSec(j, t);
        timing = absoluteCost(t - due);
      }
      c.chordStartSec = t;
      c.anchorScoreSec = score_.chords[j].onsetSec;
      c.anchorSec = t;
      c.dueSec = due;
      c.prevDueSec = kNaN;
      c.prevStartSec = t;
      const Emission e = emit(c, j, pitch);
      const bool restart = j - (looping() ? loopFirst_ : 0) < options_.restartChords || j - startChord_ < options_.restartChords;
      const int length = restart ? 0 : std::abs(j - (bestOldChord >= 0 ? bestOldChord : startChord_));
      c.logp = bestOld->logp + options_.jumpLogP + length * options_.jumpPerChordLogP - wt * timing + e.logp;
      applyEmission(c, j, e, t);
      c.step.move = Move::Jump;
      candidate(best, c);
    }
  }

  // The start state keeps only extra notes (played before the piece begins).
  if (start_.logp > kNone) {
    start_.logp += options_.extraLogP;
    start_.step = FollowStep{};
    start_.step.dueSec = kNaN;
    start_.step.move = Move::Stay;
  }
  double maxLogp = start_.logp;
  for (std::size_t w = 0; w < window_.size(); ++w) {
    hyps_[window_[w]] = scratch_[w];
    maxLogp = std::max(maxLogp, scratch_[w].logp);
  }
  if (!(maxLogp > kNone)) return none;  // cannot happen: staying at the start or a jump is always possible

  // Normalise (so that log-probabilities stay small), prune, and pick the best.
  const int previous = bestChord_;
  const Hyp* best = nullptr;
  if (start_.logp > kNone) {
    start_.logp -= maxLogp;
    if (start_.logp < options_.pruneLogP) start_.logp = kNone;
    else best = &start_;
  }
  bestChord_ = -1;
  for (int c : window_) {
    Hyp& h = hyps_[c];
    if (!(h.logp > kNone)) continue;
    h.logp -= maxLogp;
    if (h.logp < options_.pruneLogP) {
      h.logp = kNone;
      continue;
    }
    if (!best || h.logp > best->logp) {
      best = &h;
      bestChord_ = c;
    }
  }
  FollowStep step = best->step;
  step.chord = bestChord_;
  step.previousChord = previous;
  rebuildWindow();
  return step;
}

}  // namespace kenban::follow
