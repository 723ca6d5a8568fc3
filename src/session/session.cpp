// The session (see session.h). Sections: setup, events, score mode: commits, plans and
// re-anchoring, free play, motion, reports and snapshots.
#include "session/session.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "fingering/hand_share.h"
#include "music/key.h"

namespace kenban::session {

using follow::FollowMode;
using follow::MatchKind;
using follow::MatchResult;

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Correct: return "correct";
    case Verdict::Early: return "early";
    case Verdict::Late: return "late";
    case Verdict::Wrong: return "wrong";
    case Verdict::Extra: return "extra";
    case Verdict::Missed: return "missed";
    case Verdict::Played: return "played";
  }
  return "?";
}

struct Session::HandPlan {
  Hand hand = Hand::Right;
  std::vector<LineChord> chords;  // the planner's columns (free play: as pushed, made playable)
  std::vector<double> onsets;     // per column
  std::unique_ptr<IncrementalPlanner> planner;
  std::vector<ChordState> path;   // the latest plan: committed states, then the window
  int committedSeen = 0;          // columns whose fingers are in committed_
  // Free play: the chord being gathered.
  std::vector<int> pendingPitches, pendingIds;
  double pendingOnsetSec = 0.0;
};

namespace {

Verdict verdictOf(MatchKind k) {
  switch (k) {
    case MatchKind::Correct: return Verdict::Correct;
    case MatchKind::Early: return Verdict::Early;
    case MatchKind::Late: return Verdict::Late;
    case MatchKind::WrongPitch: return Verdict::Wrong;
    case MatchKind::Extra: return Verdict::Extra;
    case MatchKind::Missed: return Verdict::Missed;
  }
  return Verdict::Extra;
}

// Every note index a column fingers: its notes and its removed duplicates.
template <class F>
void forEachNote(const LineChord& c, F&& f) {
  for (const LineNote& n : c.notes) f(n.noteIndex);
  for (std::size_t k = 0; k + 1 < c.duplicateOf.size(); k += 2) f(c.duplicateOf[k]);
}

// The planner's tonic mark for a played single note in stepwise motion, from the keys of what was
// played before it (the notes after it, which the offline plan also weighs, are not known yet).
void markPlayedTonic(LineChord& lc, const LineChord* previous, const Piece& played, double onsetSec,
                     double windowSec) {
  if (windowSec <= 0.0 || lc.notes.size() != 1) return;
  if (previous && (previous->notes.size() != 1 || std::abs(previous->notes[0].pitch - lc.notes[0].pitch) > 2)) return;
  std::vector<double> weight(12, 0.0);
  for (auto it = played.notes.rbegin(); it != played.notes.rend() && it->onsetSec >= onsetSec - windowSec; ++it) {
    const double end = it->offsetSec < 0.0 ? onsetSec : it->offsetSec;
    weight[static_cast<std::size_t>(((it->pitch % 12) + 12) % 12)] += std::clamp(end - it->onsetSec, 0.05, 2.0);
  }
  const KeyEstimate key = estimateKey(weight);
  lc.notes[0].tonic = key.tonic >= 0 && ((lc.notes[0].pitch % 12) + 12) % 12 == key.tonic;
}

}  // namespace

// --- setup -----------------------------------------------------------------------------------------
Session::Session(std::optional<Piece> piece, SessionSettings settings, const Keyboard& keyboard,
                 const HandModel& hand, const PlanOptions& plan)
    : settings_(std::move(settings)), keyboard_(keyboard), hand_(hand), planOptions_(plan) {
  freePlay_ = !piece || piece->notes.empty() || settings_.follow.mode == FollowMode::FreePlay;
  if (freePlay_) settings_.follow.mode = FollowMode::FreePlay;
  if (!freePlay_) piece_ = std::move(*piece);
  // The other hand takes a note of a chord wider than a hand, where it can, and chords still too
  // wide are rolled (fingering/hand_share.h). The player is judged against the piece as
  // written: a rolled chord is the plan's way for this hand, and one struck at once is played
  // as written.
  const HandShare share = freePlay_ ? HandShare{} : shareAndRoll(piece_, keyboard_, hand_);
  if (share.writtenOnsetSec.empty()) {
    follower_ = std::make_unique<follow::Follower>(piece_, settings_.follow);
  } else {
    Piece written = piece_;
    for (std::size_t i = 0; i < share.writtenOnsetSec.size(); ++i) written.notes[i].onsetSec = share.writtenOnsetSec[i];
    follower_ = std::make_unique<follow::Follower>(written, settings_.follow);
  }
  right_ = std::make_unique<HandPlan>();
  left_ = std::make_unique<HandPlan>();
  right_->hand = Hand::Right;
  left_->hand = Hand::Left;
  if (settings_.planMotion) {
    motion_ = std::make_unique<MotionWindow>(keyboard_, hand_, settings_.motion, settings_.motionWindow);
  }
  notesByHand_.resize(2);
  if (freePlay_) {
    for (HandPlan* hp : {right_.get(), left_.get()}) {
      hp->planner = std::make_unique<IncrementalPlanner>(hand_, planOptions_.speed, settings_.freePlayLag);
    }
    return;
  }
  fingers_.assign(piece_.notes.size(), 0);
  committed_.assign(piece_.notes.size(), 0);
  for (HandPlan* hp : {right_.get(), left_.get()}) {
    hp->chords = playableLineChords(piece_, hp->hand, keyboard_, hand_, planOptions_);
    for (const LineChord& c : hp->chords) hp->onsets.push_back(c.onsetSec);
    if (hp->chords.empty()) continue;
    hp->planner = std::make_unique<IncrementalPlanner>(hp->chords, hand_, planOptions_.speed);
    replan(*hp);
  }
  for (int i = 0; i < static_cast<int>(piece_.notes.size()); ++i) {
    const Hand h = piece_.notes[i].hand;
    if (h == Hand::Right || h == Hand::Left) notesByHand_[h == Hand::Right ? 0 : 1].push_back(i);
  }
  // The motion of the whole piece is planned once, with the offline fingering (which the window
  // plan agrees with almost everywhere); as the player goes, only stretches whose fingers then
  // differ are planned again, so a played note never waits on a motion plan.
  if (motion_) {
    motionFingers_ = planFingering(piece_, keyboard_, hand_, planOptions_).finger;
    double end = 0.0;
    for (const Note& n : piece_.notes) end = std::max(end, n.offsetSec);
    motion_->update(piece_, motionFingers_, 0.0, end + settings_.motion.releaseSec + 0.1, 0.0);
  }
  for (std::vector<int>& v : notesByHand_) {
    std::stable_sort(v.begin(), v.end(), [&](int a, int b) {
      return piece_.notes[a].onsetSec < piece_.notes[b].onsetSec;
    });
  }
}

Session::~Session() = default;

Session::HandPlan& Session::plan(Hand h) { return h == Hand::Left ? *left_ : *right_; }
const Session::HandPlan& Session::plan(Hand h) const { return h == Hand::Left ? *left_ : *right_; }

double Session::secondsAt(std::int64_t nowNs) const {
  return originNs_ ? static_cast<double>(nowNs - *originNs_) * 1e-9 : 0.0;
}

void Session::start(std::int64_t nowNs) {
  if (originNs_) return;
  originNs_ = nowNs;
  // Follow mode starts with the player's first note (its first chord has no due time).
  if (!freePlay_ && settings_.follow.mode != FollowMode::Follow) follower_->start(0.0);
}

void Session::ensureStarted(std::int64_t nowNs) {
  if (!originNs_) start(nowNs);
}

// --- events ----------------------------------------------------------------------------------------
void Session::feed(const SessionInput& e) {
  if (finished_) return;
  const int kind = e.status & 0xF0;
  const bool on = kind == 0x90 && e.data2 > 0;
  const bool off = kind == 0x80 || (kind == 0x90 && e.data2 == 0);
  if (!on && !off) return;
  ensureStarted(e.timeNs);
  const double t = secondsAt(e.timeNs);
  if (on) {
    noteOn(t, e.data1 & 0x7F, e.data2 & 0x7F);
  } else {
    noteOff(t, e.data1 & 0x7F);
  }
}

void Session::noteOn(double t, int pitch, int velocity) {
  ++playedNotes_;
  if (freePlay_) {
    freeNoteOn(t, pitch, velocity);
    return;
  }
  const std::span<const MatchResult> results = follower_->noteOn(t, pitch, velocity);
  for (const MatchResult& r : results) {
    if (r.kind != MatchKind::Missed) maybeReanchor(r);
  }
  commitAndPlan();
  onResults(results, pitch, t);
}

void Session::noteOff(double t, int pitch) {
  follower_->noteOff(t, pitch);
  if (!freePlay_) return;
  for (auto it = piece_.notes.rbegin(); it != piece_.notes.rend(); ++it) {
    if (it->pitch == pitch && it->offsetSec < 0.0) {
      it->offsetSec = std::max(t, it->onsetSec + 0.01);
      freeSeamSec_ = std::min(freeSeamSec_, it->onsetSec);
      fingersDirty_ = true;
      return;
    }
  }
}

void Session::tick(std::int64_t nowNs) {
  if (!originNs_ || finished_) return;
  const double t = secondsAt(nowNs);
  if (freePlay_) flushFreeChords(t, false);
  updateMotion(t, false);
}

void Session::finish(std::int64_t nowNs) {
  if (finished_) return;
  ensureStarted(nowNs);
  const double t = secondsAt(nowNs);
  if (freePlay_) {
    flushFreeChords(t, true);
    for (HandPlan* hp : {right_.get(), left_.get()}) {
      hp->planner->finish();
      const std::span<const ChordState> path = hp->planner->current();
      hp->path.assign(path.begin(), path.end());
      applyPath(hp->chords, hp->path, fingers_);
      for (const LineChord& c : hp->chords) forEachNote(c, [&](int n) { committed_[n] = fingers_[n]; });
      hp->committedSeen = hp->planner->committedColumns();
    }
    for (Note& n : piece_.notes) {
      if (n.offsetSec < 0.0) n.offsetSec = std::max(t, n.onsetSec + 0.01);
    }
    fingersDirty_ = true;
  } else {
    onResults(follower_->finish(t), -1, t);
  }
  updateMotion(t, true);
  finished_ = true;
}

// --- score mode: commits, plans and re-anchoring ---------------------------------------------------
void Session::commitAndPlan() {
  const follow::FollowState st = follower_->state(0.0);
  if (st.chord < 0) return;
  // The chord the player has reached, to its last note (the hands' columns may start a little
  // after the chord's first note).
  const follow::ExpectedScore& score = follower_->score();
  const follow::ExpectedChord& ch = score.chords[st.chord];
  double reached = ch.onsetSec;
  for (int k = 0; k < ch.noteCount; ++k) reached = std::max(reached, score.notes[ch.firstNote + k].onsetSec);
  for (HandPlan* hp : {right_.get(), left_.get()}) {
    if (!hp->planner) continue;
    const int upTo = static_cast<int>(std::upper_bound(hp->onsets.begin(), hp->onsets.end(), reached + 1e-6) -
                                      hp->onsets.begin());
    const bool moved = upTo > hp->planner->committedColumns();
    if (moved) hp->planner->commit(upTo);
    if (moved || static_cast<int>(hp->path.size()) < hp->planner->committedColumns()) replan(*hp);
  }
}

void Session::replan(HandPlan& hp) {
  IncrementalPlanner& inc = *hp.planner;
  const int from = inc.committedColumns();
  int window = settings_.windowColumns;
  if (window != IncrementalPlanner::kUnbounded && from < inc.columns()) {
    // At least the columns the motion will need: the look-ahead and the motion window's context.
    const double need = settings_.lookAheadSec + settings_.motionWindow.contextAfterSec + 0.5;
    window = std::max(window, inc.columnsWithin(from, need));
  }
  const std::span<const ChordState> path = inc.plan(from, std::max(1, window));
  std::vector<int> before;
  const bool track = settings_.planMotion;
  if (track) before = fingers_;
  hp.path.assign(path.begin(), path.end());
  applyPath(std::span<const LineChord>(hp.chords).first(hp.path.size()), hp.path, fingers_);
  for (std::size_t c = hp.path.size(); c < hp.chords.size(); ++c) {
    forEachNote(hp.chords[c], [&](int n) { fingers_[n] = 0; });
  }
  for (int c = hp.committedSeen; c < inc.committedColumns(); ++c) {
    forEachNote(hp.chords[c], [&](int n) { committed_[n] = fingers_[n]; });
  }
  hp.committedSeen = std::max(hp.committedSeen, inc.committedColumns());
  if (track && before != fingers_) fingersDirty_ = true;
}

// A wrong or extra note where the planned hand cannot reach says that the hand is elsewhere: the
// next open column of that hand is planned from a hand standing over the played key (the position
// nearest the plan from which a finger of the reference posture is on it).
void Session::maybeReanchor(const MatchResult& r) {
  if (!settings_.reanchor) return;
  if (r.kind != MatchKind::WrongPitch && r.kind != MatchKind::Extra) return;
  if (r.hand != Hand::Right && r.hand != Hand::Left) return;
  HandPlan& hp = plan(r.hand);
  if (!hp.planner || hp.path.empty()) return;
  const int cur = std::clamp(static_cast<int>(std::upper_bound(hp.onsets.begin(), hp.onsets.end(),
                                                               r.scoreSec + kChordWindowSec) -
                                              hp.onsets.begin()) - 1,
                             0, static_cast<int>(hp.path.size()) - 1);
  const double u = (r.hand == Hand::Left ? -1.0 : 1.0) * keyboard_.lateralMm(r.pitch);
  const double at = hp.path[cur].handMm;
  const double lo = at + hand_.refOffsetMm[0] - hand_.reachInwardMm[0];
  const double hi = at + hand_.refOffsetMm[kFingers - 1] + hand_.reachOutwardMm[kFingers - 1];
  if (u >= lo && u <= hi) return;
  const int next = std::max(cur + 1, hp.planner->committedColumns());
  if (next >= hp.planner->columns()) return;
  const double planned = next < static_cast<int>(hp.path.size()) ? hp.path[next].handMm : at;
  const double observed = std::clamp(planned, u - hand_.refOffsetMm[kFingers - 1], u - hand_.refOffsetMm[0]);
  if (hp.planner->reanchorHandAt(next, observed, settings_.reanchorToleranceMm)) {
    ++reanchors_;
    replan(hp);
  }
}

// --- free play -------------------------------------------------------------------------------------
void Session::freeNoteOn(double t, int pitch, int velocity) {
  follower_->noteOn(t, pitch, velocity);  // records the take
  const Hand h = pitch < settings_.splitPitch ? Hand::Left : Hand::Right;
  HandPlan& hp = plan(h);
  if (!hp.pendingIds.empty() && t - hp.pendingOnsetSec > settings_.chordWindowSec) pushFreeChord(hp, pitch);
  Note n;
  n.onsetSec = t;
  n.offsetSec = -1.0;  // held
  n.pitch = pitch;
  n.velocity = velocity;
  n.hand = h;
  piece_.notes.push_back(n);
  fingers_.push_back(0);
  committed_.push_back(0);
  if (hp.pendingIds.empty()) hp.pendingOnsetSec = t;
  hp.pendingPitches.push_back(pitch);
  hp.pendingIds.push_back(static_cast<int>(piece_.notes.size()) - 1);
}

void Session::flushFreeChords(double t, bool all) {
  for (HandPlan* hp : {right_.get(), left_.get()}) {
    if (hp->pendingIds.empty()) continue;
    // A phrase's first note waits for the next one (or the phrase gap), which says where the line
    // goes and so which end of the hand takes it.
    const double wait = opensPhrase(*hp) ? std::max(settings_.chordWindowSec, planOptions_.speed.phraseGapSec)
                                         : settings_.chordWindowSec;
    if (all || t - hp->pendingOnsetSec > wait) pushFreeChord(*hp, -1);
  }
}

bool Session::opensPhrase(const HandPlan& hp) const {
  return hp.pendingIds.size() == 1 &&
         (hp.onsets.empty() || hp.pendingOnsetSec - hp.onsets.back() >= planOptions_.speed.phraseGapSec);
}

void Session::pushFreeChord(HandPlan& hp, int nextPitch) {
  IncrementalPlanner& inc = *hp.planner;
  const LineChord* previous = hp.chords.empty() ? nullptr : &hp.chords.back();
  const bool opening = opensPhrase(hp);
  LineChord lc = playedLineChord(hp.pendingPitches, hp.pendingIds, hp.pendingOnsetSec, hp.hand, keyboard_, previous);
  markPlayedTonic(lc, previous, piece_, hp.pendingOnsetSec, planOptions_.speed.keyWindowSec);
  if (opening && nextPitch >= 0 && nextPitch != lc.notes[0].pitch && lc.notes.size() == 1) {
    const double sign = hp.hand == Hand::Left ? -1.0 : 1.0;
    lc.phraseDir = sign * (keyboard_.lateralMm(nextPitch) - keyboard_.lateralMm(lc.notes[0].pitch)) > 0.0 ? 1 : -1;
  }
  inc.push(std::move(lc));
  hp.chords.push_back(inc.chord(inc.columns() - 1));
  hp.onsets.push_back(hp.pendingOnsetSec);
  const std::span<const ChordState> path = inc.current();
  hp.path.assign(path.begin(), path.end());
  applyPath(hp.chords, hp.path, fingers_);
  for (int c = hp.committedSeen; c < inc.committedColumns(); ++c) {
    forEachNote(hp.chords[c], [&](int n) { committed_[n] = fingers_[n]; });
  }
  hp.committedSeen = std::max(hp.committedSeen, inc.committedColumns());
  for (int id : hp.pendingIds) {
    const Note& n = piece_.notes[id];
    NoteReport r;
    r.verdict = Verdict::Played;
    r.timeSec = n.onsetSec;
    r.pitch = n.pitch;
    r.hand = hp.hand;
    r.finger = fingers_[id];
    r.note = id;
    r.scoreSec = n.onsetSec;
    addReport(r);
  }
  // The fingers of the open columns may have changed with this chord.
  const int firstOpen = hp.committedSeen > 0 ? hp.committedSeen - 1 : 0;
  freeSeamSec_ = std::min(freeSeamSec_, firstOpen < static_cast<int>(hp.onsets.size()) ? hp.onsets[firstOpen]
                                                                                        : hp.pendingOnsetSec);
  fingersDirty_ = true;
  hp.pendingIds.clear();
  hp.pendingPitches.clear();
}

// --- motion ----------------------------------------------------------------------------------------
void Session::updateMotion(double nowSec, bool force) {
  if (!motion_) return;
  if (freePlay_) {
    if (piece_.notes.empty()) return;
    if (!force && !fingersDirty_ && nowSec - lastMotionNow_ < settings_.motionStepSec) return;
    // Held notes last until now (their release is not known yet).
    Piece shown = piece_;
    for (Note& n : shown.notes) {
      if (n.offsetSec < 0.0) n.offsetSec = std::max(nowSec, n.onsetSec + 0.01);
    }
    const double from = std::max(0.0, nowSec - settings_.lookAheadSec);
    const double changed = freeSeamSec_ - settings_.motion.leadSec - settings_.motionWindow.blendSec;
    const double seam = std::clamp(changed, from, nowSec);
    motion_->update(shown, fingers_, from, nowSec, seam);
    lastMotionNow_ = nowSec;
    freeSeamSec_ = std::numeric_limits<double>::infinity();
    fingersDirty_ = false;
    return;
  }
  const double pos = follower_->state(nowSec).positionSec;
  // Frames behind the player are not shown again.
  const bool moved = pos - lastMotionPos_ >= settings_.motionStepSec;
  if (moved) {
    motion_->forget(pos - 1.0);
    lastMotionPos_ = pos;
  }
  if (!force && !fingersDirty_ && !moved) return;
  fingersDirty_ = false;
  // The notes within the look-ahead whose planned finger now differs from the motion's: their
  // stretch (from their strokes' start to their release) is planned again, from the player's
  // position on. Beyond the look-ahead the window's far end is still unsettled (it is planned
  // without the notes after it); those notes are compared when the player comes near them.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const double horizon = pos + settings_.lookAheadSec;
  for (std::size_t i = 0; i < fingers_.size(); ++i) {
    const Note& n = piece_.notes[i];
    if (fingers_[i] == 0 || fingers_[i] == motionFingers_[i] || n.offsetSec < pos || n.onsetSec > horizon) continue;
    motionFingers_[i] = fingers_[i];
    lo = std::min(lo, n.onsetSec);
    hi = std::max(hi, n.offsetSec);
  }
  if (lo > hi) return;
  const double from = std::max(pos, lo - settings_.motion.leadSec - settings_.motionWindow.blendSec);
  const double to = hi + settings_.motion.releaseSec + settings_.motionWindow.blendSec;
  motion_->update(piece_, motionFingers_, from, to, from);
  lastMotionNow_ = nowSec;
}

// --- reports and snapshots -------------------------------------------------------------------------
NoteReport Session::reportOf(const MatchResult& r) const {
  NoteReport o;
  o.verdict = verdictOf(r.kind);
  o.timeSec = r.timeSec;
  o.pitch = r.pitch;
  o.hand = r.hand;
  o.errorMs = r.errorMs;
  o.timed = r.timed;
  o.scoreSec = r.scoreSec;
  if (r.expectedNote >= 0) {
    o.note = follower_->score().notes[r.expectedNote].pieceNote;
    if (o.note >= 0 && o.note < static_cast<int>(fingers_.size())) o.finger = fingers_[o.note];
  }
  return o;
}

void Session::onResults(std::span<const MatchResult> results, int /*playedPitch*/, double /*t*/) {
  auto count = [&](MatchKind k, Hand h, int sign) {
    for (follow::AccuracyCounts* c : {&overall_, h == Hand::Right ? &rightCounts_
                                                       : h == Hand::Left ? &leftCounts_ : nullptr}) {
      if (!c) continue;
      if (sign > 0) c->add(k);
      else c->remove(k);
    }
  };
  for (const MatchResult& r : results) {
    count(r.kind, r.hand, +1);
    counted_.push_back({r.kind, r.hand});
    addReport(reportOf(r));
  }
  // Judgements the follower revised (a wrong note that later notes show to be an extra one, and
  // the like): the running counts take the new one, and the report says it is a revision.
  for (const MatchResult& r : follower_->revisions()) {
    if (r.revisionOf < 0 || r.revisionOf >= static_cast<int>(counted_.size())) continue;
    auto& [kind, hand] = counted_[static_cast<std::size_t>(r.revisionOf)];
    count(kind, hand, -1);
    count(r.kind, r.hand, +1);
    kind = r.kind;
    hand = r.hand;
    NoteReport rep = reportOf(r);
    rep.revised = true;
    addReport(rep);
  }
}

void Session::addReport(const NoteReport& r) {
  outbox_.push_back(r);
  recent_.push_back(r);
  while (static_cast<int>(recent_.size()) > std::max(0, settings_.recentJudgements)) recent_.pop_front();
}

std::vector<NoteReport> Session::takeReports() {
  std::vector<NoteReport> out;
  out.swap(outbox_);
  return out;
}

follow::TakeStats Session::stats() const { return follow::computeTakeStats(*follower_); }

SessionSnapshot Session::snapshot(std::int64_t nowNs) {
  tick(nowNs);
  SessionSnapshot s;
  s.nowSec = secondsAt(nowNs);
  const follow::FollowState st = follower_->state(s.nowSec);
  s.mode = settings_.follow.mode;
  s.phase = st.phase;
  // Free play has no score: its timeline (the played notes, their motion) is performance time.
  s.positionSec = freePlay_ ? s.nowSec : st.positionSec;
  s.chord = st.chord;
  s.heldChord = st.heldChord;
  s.bar = st.bar;
  s.tempo = st.tempo;
  s.tempoPercent = st.tempo > 0.0 ? 100.0 / st.tempo : 100.0;
  s.recent.assign(recent_.begin(), recent_.end());
  s.overall.counts = overall_;
  s.rightCounts.counts = rightCounts_;
  s.leftCounts.counts = leftCounts_;
  s.committedFingers = committed_;
  s.reanchors = reanchors_;
  if (motion_) {
    s.motion = freePlay_ ? motion_->snapshot(std::max(0.0, s.nowSec - settings_.lookAheadSec), s.nowSec)
                         : motion_->snapshot(s.positionSec, s.positionSec + settings_.lookAheadSec);
  }
  if (freePlay_) return s;
  // The notes ahead: not yet played right, at or after the timeline's position.
  const follow::ExpectedScore& score = follower_->score();
  std::vector<int> expectedOf(piece_.notes.size(), -1);
  for (int i = 0; i < static_cast<int>(score.notes.size()); ++i) expectedOf[score.notes[i].pieceNote] = i;
  const std::vector<follow::NoteStatus>& status = follower_->noteStatus();
  for (int h = 0; h < 2; ++h) {
    std::vector<UpcomingNote>& out = h == 0 ? s.right : s.left;
    const std::vector<int>& notes = notesByHand_[h];
    auto it = std::lower_bound(notes.begin(), notes.end(), s.positionSec - 1e-9,
                               [&](int n, double t) { return piece_.notes[n].onsetSec < t; });
    for (; it != notes.end() && static_cast<int>(out.size()) < settings_.upcomingNotes; ++it) {
      const int e = expectedOf[*it];
      if (e >= 0 && status[e] == follow::NoteStatus::Correct) continue;
      const Note& n = piece_.notes[*it];
      UpcomingNote u;
      u.note = *it;
      u.pitch = n.pitch;
      u.onsetSec = n.onsetSec;
      u.durationSec = n.offsetSec - n.onsetSec;
      u.finger = fingers_[*it];
      u.committed = committed_[*it] != 0;
      u.expected = e >= 0;
      out.push_back(u);
    }
  }
  return s;
}

}  // namespace kenban::session
