// Sections: names, construction and start, notes, decisions, wait holds, state and beats.
#include "follow/follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kenban::follow {

// --- names --------------------------------------------------------------------------------------
const char* followModeName(FollowMode mode) {
  switch (mode) {
    case FollowMode::Wait: return "wait";
    case FollowMode::Follow: return "follow";
    case FollowMode::PlayAlong: return "play-along";
    case FollowMode::FreePlay: return "free play";
  }
  return "follow";
}

const char* matchKindName(MatchKind kind) {
  switch (kind) {
    case MatchKind::Correct: return "correct";
    case MatchKind::Early: return "early";
    case MatchKind::Late: return "late";
    case MatchKind::WrongPitch: return "wrong";
    case MatchKind::Extra: return "extra";
    case MatchKind::Missed: return "missed";
  }
  return "extra";
}

const char* phaseName(Phase phase) {
  switch (phase) {
    case Phase::Idle: return "idle";
    case Phase::LeadIn: return "lead-in";
    case Phase::Playing: return "playing";
    case Phase::Finished: return "finished";
  }
  return "idle";
}

// --- construction and start ---------------------------------------------------------------------
Follower::Follower(const Piece& piece, FollowSettings settings)
    : settings_(std::move(settings)),
      score_(settings_.mode == FollowMode::FreePlay ? ExpectedScore{} : buildExpectedScore(piece, settings_.hands)),
      hmm_(score_, settings_.follower) {
  status_.assign(score_.notes.size(), NoteStatus::Pending);
  wrongResult_.assign(score_.notes.size(), -1);
  const double s0 = settings_.loop ? settings_.loop->aSec : settings_.startScoreSec;
  const double beatSec = score_.beatLengthAt(s0);
  if (settings_.tempoBpm > 0.0) {
    setTempo_ = (60.0 / settings_.tempoBpm) / beatSec;
  } else if (settings_.tempoPercent > 0.0) {
    setTempo_ = 100.0 / settings_.tempoPercent;
  }
  leadInSec_ = settings_.leadInBeats > 0.0 ? settings_.leadInBeats * beatSec * setTempo_
                                           : std::max(0.0, settings_.leadInSec);
  if (settings_.mode == FollowMode::Wait) hmm_.setTimingWeight(0.0);
  if (settings_.mode == FollowMode::PlayAlong) hmm_.setAdaptTempo(false);
  hmm_.reset(score_.chordAtOrAfter(settings_.startScoreSec), setTempo_);
  if (settings_.loop) hmm_.setLoop(settings_.loop->aSec, settings_.loop->bSec);
  frontier_ = chordOfTake();
  held_ = chordOfTake();
}

int Follower::chordOfTake() const { return hmm_.looping() ? hmm_.loopFirstChord() : hmm_.startChord(); }

void Follower::start(double nowSec) {
  startSec_ = nowSec;
  firstDueSec_ = nowSec + leadInSec_;
  finished_ = false;
  if (score_.chords.empty()) return;
  const int first = chordOfTake();
  const double firstSec = score_.chords[first].onsetSec;
  hmm_.reset(first, setTempo_, firstDueSec_);
  if (settings_.mode == FollowMode::PlayAlong) hmm_.setFixedTimeline(FixedTimeline{*firstDueSec_, firstSec, setTempo_});
  frontier_ = first;
  held_ = first;
  holdFromSec_ = nowSec;
  holdFromScoreSec_ = firstSec - leadInSec_ / setTempo_;
}

// --- notes --------------------------------------------------------------------------------------
void Follower::push(const MatchResult& r) {
  judgedAtSec_.push_back(r.kind == MatchKind::Missed ? r.scoreSec : followerPosition(r.timeSec));
  earlierWrong_.push_back(-1);
  results_.push_back(r);
  eventResults_.push_back(r);
}

void Follower::revise(int index, const MatchResult& r) {
  results_[index] = r;
  results_[index].revised = true;
  revisions_.push_back(results_[index]);
  revisions_.back().revisionOf = index;
}

// An extra note counts as the wrong pitch for `expectedNote` when it was played in its place and
// within kWrongSemitones of it (the nearest in pitch wins). Its place: with other notes of its chord
// played, within kWrongSpreadSec of them; else where the follower then stood nearer its group (the
// chords within nearChordsSec, a rolled chord) than the chords beyond, and within a quarter beat.
// Only recent results are looked at, so the work is bounded.
bool Follower::reviseExtraAsWrong(int expectedNote) {
  constexpr int kWrongSemitones = 2;
  constexpr int kLookBack = 64;
  constexpr int kMaxGroup = 16;
  constexpr double kWrongSpreadSec = 0.1;
  const ExpectedNote& n = score_.notes[expectedNote];
  const double near = settings_.follower.nearChordsSec;
  int lo = n.chord;
  int hi = n.chord;
  while (lo > 0 && n.chord - lo < kMaxGroup && n.onsetSec - score_.chords[lo - 1].onsetSec <= near) --lo;
  while (hi + 1 < score_.chordCount() && hi - n.chord < kMaxGroup && score_.chords[hi + 1].onsetSec - n.onsetSec <= near) ++hi;
  const double quarter = 0.25 * score_.beatLengthAt(n.onsetSec);
  const double before = lo > 0 ? std::min(quarter, 0.5 * (score_.chords[lo].onsetSec - score_.chords[lo - 1].onsetSec)) : quarter;
  const double after =
      hi + 1 < score_.chordCount() ? std::min(quarter, 0.5 * (score_.chords[hi + 1].onsetSec - score_.chords[hi].onsetSec)) : quarter;
  const int last = static_cast<int>(results_.size()) - 1;
  const int first = std::max(0, last - kLookBack + 1);
  double playedFrom = 0.0;
  double playedTo = -1.0;
  for (int i = first; i <= last; ++i) {
    const MatchResult& r = results_[i];
    if (!pitchCorrect(r.kind) || r.loopPass != loopPass_ || r.chord != n.chord) continue;
    playedFrom = playedTo < playedFrom ? r.timeSec : std::min(playedFrom, r.timeSec);
    playedTo = std::max(playedTo, r.timeSec);
  }
  const bool chordPlayed = playedTo >= playedFrom;
  int best = -1;
  int bestDist = kWrongSemitones + 1;
  for (int i = last; i >= first; --i) {
    const MatchResult& r = results_[i];
    if (r.kind != MatchKind::Extra || r.loopPass != loopPass_) continue;
    const bool inPlace = chordPlayed ? r.timeSec >= playedFrom - kWrongSpreadSec && r.timeSec <= playedTo + kWrongSpreadSec
                                     : judgedAtSec_[i] >= score_.chords[lo].onsetSec - before &&
                                           judgedAtSec_[i] <= score_.chords[hi].onsetSec + after;
    const int dist = std::abs(r.pitch - n.pitch);
    if (inPlace && dist < bestDist) {
      best = i;
      bestDist = dist;
    }
  }
  if (best < 0) return false;
  MatchResult r = results_[best];
  r.kind = MatchKind::WrongPitch;
  r.expectedNote = expectedNote;
  r.chord = n.chord;
  r.bar = n.bar;
  r.hand = n.hand;
  r.scoreSec = n.onsetSec;
  revise(best, r);
  status_[expectedNote] = NoteStatus::WrongPitch;
  wrongResult_[expectedNote] = best;
  return true;
}

// The pitch of `expectedNote` was played within kTogetherSec of its chord's notes, yet matched
// to the same pitch in one of the two chords before, none of whose other notes came closer to it:
// with a repeated pitch, a note left out makes the next one look late. The match moves here and
// the earlier note is the missed one.
bool Follower::reviseRepeatedNote(int expectedNote, double timeSec) {
  constexpr int kLookBack = 64;
  constexpr double kTogetherSec = 0.1;
  const ExpectedNote& n = score_.notes[expectedNote];
  const int last = static_cast<int>(results_.size()) - 1;
  const int first = std::max(0, last - kLookBack + 1);
  const auto nearestOfChord = [&](int chord, int except, double t) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = first; i <= last; ++i) {
      const MatchResult& r = results_[i];
      if (i != except && pitchCorrect(r.kind) && r.loopPass == loopPass_ && r.chord == chord) {
        best = std::min(best, std::abs(r.timeSec - t));
      }
    }
    return best;
  };
  for (int i = last; i >= first; --i) {
    const MatchResult& r = results_[i];
    if (!pitchCorrect(r.kind) || r.loopPass != loopPass_ || r.pitch != n.pitch || r.expectedNote == expectedNote ||
        r.chord >= n.chord || r.chord < n.chord - 2) {
      continue;
    }
    const double here = nearestOfChord(n.chord, i, r.timeSec);
    if (!(here <= kTogetherSec) || nearestOfChord(r.chord, i, r.timeSec) <= here) continue;
    const int earlier = r.expectedNote;
    MatchResult moved = r;
    moved.kind = MatchKind::Correct;
    moved.expectedNote = expectedNote;
    moved.chord = n.chord;
    moved.bar = n.bar;
    moved.hand = n.hand;
    moved.scoreSec = n.onsetSec;
    moved.errorMs = 0.0;
    moved.timed = false;
    revise(i, moved);
    status_[expectedNote] = NoteStatus::Correct;
    status_[earlier] = NoteStatus::Missed;
    const ExpectedNote& e = score_.notes[earlier];
    MatchResult m;
    m.kind = MatchKind::Missed;
    m.timeSec = timeSec;
    m.pitch = e.pitch;
    m.expectedNote = earlier;
    m.chord = e.chord;
    m.bar = e.bar;
    m.hand = e.hand;
    m.scoreSec = e.onsetSec;
    m.loopPass = loopPass_;
    push(m);
    return true;
  }
  return false;
}

double Follower::toleranceMs(double scoreSec, double tempo) const {
  const double ms = settings_.toleranceBeats * score_.beatLengthAt(scoreSec) * tempo * 1000.0;
  return std::clamp(ms, settings_.minToleranceMs, settings_.maxToleranceMs);
}

std::span<const MatchResult> Follower::noteOn(double timeSec, int pitch, int velocity) {
  eventResults_.clear();
  revisions_.clear();
  played_.push_back(PlayedNote{timeSec, -1.0, pitch, velocity});
  if (!startSec_) {
    const double leadIn = leadInSec_;
    leadInSec_ = 0.0;  // the take starts with this note
    start(timeSec);
    leadInSec_ = leadIn;
  }
  if (settings_.mode == FollowMode::FreePlay || score_.chords.empty()) return eventResults_;

  const FollowStep step = hmm_.noteOn(timeSec, pitch);
  const int prev = step.previousChord;
  const int cur = step.chord;
  if (step.move == Move::Wrap) {
    if (prev >= 0) decideMissed(frontier_, hmm_.loopLastChord(), timeSec);
    resetChords(hmm_.loopFirstChord(), hmm_.loopLastChord());
    ++loopPass_;
    frontier_ = hmm_.loopFirstChord();
  } else if (step.move == Move::Jump && prev >= 0 && cur >= 0 && cur < prev) {
    // A jump back: what was left where the player was is missed; what follows is expected again.
    decideMissed(frontier_, prev, timeSec);
    resetChords(cur, prev);
    frontier_ = cur;
  }
  if (const int settled = cur >= 0 ? hmm_.settledBefore(cur) : -1; settled >= frontier_) {
    decideMissed(frontier_, settled, timeSec);
    frontier_ = settled + 1;
  }

  MatchResult r;
  int earlierWrong = -1;  // a WrongPitch before this one meaning the same note
  r.timeSec = timeSec;
  r.pitch = pitch;
  r.velocity = velocity;
  r.loopPass = loopPass_;
  if (step.match == NoteMatch::Extra) {
    r.kind = MatchKind::Extra;
    r.chord = cur;
    r.scoreSec = followerPosition(timeSec);
    r.bar = score_.barAt(r.scoreSec);
    if (cur >= 0) {
      // The hand of the nearest expected pitch: what the extra note most likely belongs to.
      const ExpectedChord& c = score_.chords[cur];
      int bestDist = 1 << 20;
      for (int k = 0; k < c.noteCount; ++k) {
        const ExpectedNote& n = score_.notes[c.firstNote + k];
        if (std::abs(n.pitch - pitch) < bestDist) {
          bestDist = std::abs(n.pitch - pitch);
          r.hand = n.hand;
        }
      }
    }
  } else {
    const ExpectedNote& n = score_.notes[step.expectedNote];
    r.expectedNote = step.expectedNote;
    r.chord = n.chord;
    r.bar = n.bar;
    r.hand = n.hand;
    r.scoreSec = n.onsetSec;
    if (step.match == NoteMatch::Wrong) {
      r.kind = MatchKind::WrongPitch;
      if (status_[step.expectedNote] == NoteStatus::Pending) status_[step.expectedNote] = NoteStatus::WrongPitch;
      earlierWrong = wrongResult_[step.expectedNote];
      wrongResult_[step.expectedNote] = static_cast<int>(results_.size());
    } else {
      status_[step.expectedNote] = NoteStatus::Correct;
      // The notes read as wrong in its place were extra ones: the meant note came after all.
      for (int w = wrongResult_[step.expectedNote]; w >= 0; w = earlierWrong_[w]) {
        if (results_[w].kind != MatchKind::WrongPitch || results_[w].expectedNote != step.expectedNote) break;
        MatchResult x = results_[w];
        x.kind = MatchKind::Extra;
        x.expectedNote = -1;
        revise(w, x);
      }
      wrongResult_[step.expectedNote] = -1;
      r.kind = MatchKind::Correct;
      const double due = settings_.mode == FollowMode::Wait ? step.chordStartSec : step.dueSec;
      if (std::isfinite(due)) {
        r.errorMs = (timeSec - due) * 1000.0;
        r.timed = true;
        const double tempo = settings_.mode == FollowMode::PlayAlong ? setTempo_ : step.tempo;
        const double tol = toleranceMs(n.onsetSec, tempo);
        if (r.errorMs < -tol) r.kind = MatchKind::Early;
        if (r.errorMs > tol) r.kind = MatchKind::Late;
      }
    }
  }
  push(r);
  earlierWrong_.back() = earlierWrong;
  if (step.match == NoteMatch::Match && cur >= 0 &&
      (step.move == Move::Advance || step.move == Move::Skip || step.move == Move::Wrap)) {
    tempoCurve_.push_back(TempoPoint{timeSec, score_.chords[cur].onsetSec, step.tempo});
  }
  if (settings_.mode == FollowMode::Wait) updateHold(timeSec);
  return eventResults_;
}

void Follower::noteOff(double timeSec, int pitch) {
  // The latest held note of that pitch.
  for (auto it = played_.rbegin(); it != played_.rend(); ++it) {
    if (it->pitch == pitch && it->offsetSec < 0.0) {
      it->offsetSec = timeSec;
      return;
    }
  }
}

std::span<const MatchResult> Follower::finish(double nowSec) {
  eventResults_.clear();
  revisions_.clear();
  const int c = hmm_.chord();
  if (c >= 0 && c >= frontier_) decideMissed(frontier_, c, nowSec);
  frontier_ = std::max(frontier_, c + 1);
  finished_ = true;
  return eventResults_;
}

void Follower::setLoop(std::optional<LoopRange> loop) {
  settings_.loop = loop;
  const int before = hmm_.chord();
  if (loop) {
    hmm_.setLoop(loop->aSec, loop->bSec);
  } else {
    hmm_.clearLoop();
  }
  if (hmm_.chord() != before || hmm_.chord() < 0) {
    frontier_ = chordOfTake();
    held_ = chordOfTake();
    loopPass_ = 0;
  }
}

// --- decisions ----------------------------------------------------------------------------------
void Follower::decideMissed(int fromChord, int toChord, double timeSec) {
  for (int c = std::max(0, fromChord); c <= toChord && c < score_.chordCount(); ++c) {
    const ExpectedChord& ch = score_.chords[c];
    for (int k = 0; k < ch.noteCount; ++k) {
      const int i = ch.firstNote + k;
      if (status_[i] != NoteStatus::Pending || reviseExtraAsWrong(i) || reviseRepeatedNote(i, timeSec)) continue;
      status_[i] = NoteStatus::Missed;
      const ExpectedNote& n = score_.notes[i];
      MatchResult r;
      r.kind = MatchKind::Missed;
      r.timeSec = timeSec;
      r.pitch = n.pitch;
      r.expectedNote = i;
      r.chord = c;
      r.bar = n.bar;
      r.hand = n.hand;
      r.scoreSec = n.onsetSec;
      r.loopPass = loopPass_;
      push(r);
    }
  }
}

void Follower::resetChords(int fromChord, int toChord) {
  for (int c = std::max(0, fromChord); c <= toChord && c < score_.chordCount(); ++c) {
    const ExpectedChord& ch = score_.chords[c];
    std::fill_n(status_.begin() + ch.firstNote, ch.noteCount, NoteStatus::Pending);
    std::fill_n(wrongResult_.begin() + ch.firstNote, ch.noteCount, -1);
  }
}

// --- wait holds ---------------------------------------------------------------------------------
bool Follower::chordSatisfied(int chord) const {
  if (chord < 0 || chord >= score_.chordCount()) return false;
  const ExpectedChord& ch = score_.chords[chord];
  int correct = 0;
  for (int k = 0; k < ch.noteCount; ++k) correct += status_[ch.firstNote + k] == NoteStatus::Correct ? 1 : 0;
  switch (settings_.strictness) {
    case WaitStrictness::AnyNote: return correct >= 1;
    case WaitStrictness::AllNotes: return correct == ch.noteCount;
    case WaitStrictness::AllowOneWrong: return correct >= 1 && correct >= ch.noteCount - 1;
  }
  return false;
}

int Follower::heldChord() const {
  if (score_.chords.empty()) return -1;
  int h = hmm_.chord() >= 0 ? hmm_.chord() : chordOfTake();
  // Bounded: chords ahead of the follower are unplayed, so this stops within a step or two.
  for (int i = 0; i <= settings_.follower.windowAheadChords; ++i) {
    if (!chordSatisfied(h)) return h;
    const int next = hmm_.nextChord(h);
    if (next < 0) return -1;
    h = next;
  }
  return h;
}

void Follower::updateHold(double timeSec) {
  const int h = heldChord();
  if (h == held_) return;
  // Released: the timeline goes on from the player's chord, at the set tempo, to the next hold.
  held_ = h;
  holdFromSec_ = timeSec;
  holdFromScoreSec_ = hmm_.chord() >= 0 ? score_.chords[hmm_.chord()].onsetSec : holdFromScoreSec_;
}

// --- state and beats ----------------------------------------------------------------------------
double Follower::followerPosition(double nowSec) const {
  if (score_.chords.empty()) return 0.0;
  const int c = hmm_.chord();
  const double tempo = hmm_.tempo();
  if (c < 0) {
    const double first = score_.chords[chordOfTake()].onsetSec;
    if (firstDueSec_) return first - std::max(0.0, *firstDueSec_ - nowSec) / tempo;
    return first;
  }
  // From where the player's current group of notes began (a rolled chord from its first chord),
  // at their tempo, up to the next chord.
  const double onset = score_.chords[c].onsetSec;
  const double anchor = std::min(onset, hmm_.anchorScoreSec());
  const int next = hmm_.nextChord(c);
  const double limit = next < 0 ? std::max(onset, score_.endSec)
                       : next <= c ? hmm_.loopBSec()
                                   : score_.chords[next].onsetSec;
  return std::clamp(anchor + (nowSec - hmm_.anchorSec()) / tempo, anchor, limit);
}

double Follower::timelinePosition(double nowSec) const {
  if (score_.chords.empty() || !firstDueSec_) return settings_.startScoreSec;
  const double first = score_.chords[chordOfTake()].onsetSec;
  double pos = first + (nowSec - *firstDueSec_) / setTempo_;
  if (settings_.loop && settings_.loop->bSec > settings_.loop->aSec && pos >= settings_.loop->bSec) {
    const double a = settings_.loop->aSec;
    pos = a + std::fmod(pos - a, settings_.loop->bSec - a);
  }
  return pos;
}

FollowState Follower::state(double nowSec) const {
  FollowState st;
  st.chord = hmm_.chord();
  st.tempo = settings_.mode == FollowMode::PlayAlong ? setTempo_ : hmm_.tempo();
  st.loopPass = loopPass_;
  if (!startSec_) {
    st.phase = Phase::Idle;
  } else if (finished_) {
    st.phase = Phase::Finished;
  } else if (firstDueSec_ && nowSec < *firstDueSec_ && st.chord < 0) {
    st.phase = Phase::LeadIn;
  } else {
    st.phase = Phase::Playing;
  }
  if (settings_.mode == FollowMode::FreePlay || score_.chords.empty()) {
    st.positionSec = st.followerSec = startSec_ ? nowSec - *startSec_ : 0.0;
    return st;
  }
  st.followerSec = followerPosition(nowSec);
  st.bar = score_.barAt(st.followerSec);
  switch (settings_.mode) {
    case FollowMode::Wait: {
      st.heldChord = heldChord();
      const double from = holdFromScoreSec_;
      double pos = from + std::max(0.0, nowSec - holdFromSec_) / setTempo_;
      if (st.heldChord >= 0) {
        const double target = score_.chords[st.heldChord].onsetSec;
        const bool wraps = hmm_.looping() && target < from;
        const double dist = wraps ? (hmm_.loopBSec() - from) + (target - hmm_.loopASec()) : target - from;
        pos = from + std::clamp(pos - from, 0.0, std::max(0.0, dist));
        if (wraps && pos >= hmm_.loopBSec()) pos -= hmm_.loopBSec() - hmm_.loopASec();
      } else {
        pos = std::min(pos, score_.endSec);
      }
      st.positionSec = pos;
      break;
    }
    case FollowMode::PlayAlong: {
      st.positionSec = timelinePosition(nowSec);
      if (settings_.loop && firstDueSec_ && settings_.loop->bSec > settings_.loop->aSec) {
        const double first = score_.chords[chordOfTake()].onsetSec;
        const double raw = first + (nowSec - *firstDueSec_) / setTempo_;
        st.loopPass = std::max(0, static_cast<int>(std::floor((raw - settings_.loop->aSec) /
                                                              (settings_.loop->bSec - settings_.loop->aSec))));
      }
      if (!settings_.loop && st.phase == Phase::Playing && st.positionSec > score_.endSec) st.phase = Phase::Finished;
      break;
    }
    default:
      st.positionSec = st.followerSec;
      break;
  }
  if (st.phase == Phase::Playing && !hmm_.looping() && settings_.mode != FollowMode::PlayAlong &&
      st.chord == score_.chordCount() - 1) {
    const ExpectedChord& last = score_.chords.back();
    bool done = true;
    for (int k = 0; k < last.noteCount; ++k) done = done && status_[last.firstNote + k] != NoteStatus::Pending;
    if (done) st.phase = Phase::Finished;
  }
  return st;
}

std::vector<double> Follower::beatTimes(double fromSec, double toSec) const {
  std::vector<double> out;
  if (!firstDueSec_ || !(toSec > fromSec)) return out;
  const auto emit = [&](double t) {
    if (t >= fromSec && t < toSec) out.push_back(t);
  };
  const std::vector<double>& beats = score_.beatStartsSec;
  const double firstDue = *firstDueSec_;
  if (settings_.mode == FollowMode::FreePlay || score_.chords.empty()) {
    const double period = score_.beatLengthAt(0.0) * setTempo_;
    for (double t = firstDue + std::max(0.0, std::ceil((fromSec - firstDue) / period)) * period; t < toSec; t += period) emit(t);
    return out;
  }
  const double first = score_.chords[chordOfTake()].onsetSec;
  // The count-in: whole beats before the first chord is due.
  const double beatPerf = score_.beatLengthAt(first) * setTempo_;
  const int countIn = static_cast<int>(std::lround(leadInSec_ / beatPerf));
  for (int k = countIn; k >= 1; --k) emit(firstDue - k * beatPerf);

  const auto mapRange = [&](double fromScore, double toScore, double perfAtFrom, double tempo) {
    // Beats in [fromScore, toScore) at perfAtFrom + (b - fromScore) * tempo, up to toSec.
    auto it = std::lower_bound(beats.begin(), beats.end(), fromScore - 1e-9);
    for (; it != beats.end() && *it < toScore; ++it) {
      const double t = perfAtFrom + (*it - fromScore) * tempo;
      if (t >= toSec) break;
      emit(t);
    }
  };
  const bool loop = settings_.loop && settings_.loop->bSec > settings_.loop->aSec;
  if (settings_.mode == FollowMode::PlayAlong) {
    if (!loop) {
      const double fromScore = std::max(first, first + (fromSec - firstDue) / setTempo_);
      mapRange(fromScore, score_.endSec + 1e-9, firstDue + (fromScore - first) * setTempo_, setTempo_);
      return out;
    }
    const double a = settings_.loop->aSec;
    const double b = settings_.loop->bSec;
    const double period = (b - a) * setTempo_;
    mapRange(first, b, firstDue, setTempo_);  // the first pass, from where the take starts
    const double pass1 = firstDue + (b - first) * setTempo_;
    for (int k = std::max(0, static_cast<int>(std::floor((fromSec - pass1) / period)));; ++k) {
      const double passStart = pass1 + k * period;
      if (passStart >= toSec) break;
      mapRange(a, b, passStart, setTempo_);
    }
    return out;
  }
  // Follow and wait: predicted from the player's latest chord and tempo.
  const int c = hmm_.chord();
  if (c < 0) {
    mapRange(first, score_.endSec + 1e-9, firstDue, setTempo_);
  } else {
    const double onset = score_.chords[c].onsetSec;
    const double until = hmm_.looping() ? hmm_.loopBSec() : score_.endSec + 1e-9;
    const double fromScore = std::max(onset, onset + (fromSec - hmm_.chordStartSec()) / hmm_.tempo());
    mapRange(fromScore, until, hmm_.chordStartSec() + (fromScore - onset) * hmm_.tempo(), hmm_.tempo());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace kenban::follow
