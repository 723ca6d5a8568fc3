// Session: the companion. It is fed timestamped MIDI events and asked for snapshots; it follows
// the player through the piece, keeps the fingering planned a window ahead of them and fixed
// behind them, plans the hand motion for the moments ahead, and judges what was played. Pure: no
// device, no thread, no file, so it runs in tests exactly as it runs live.
// Sections: input, settings, reports and snapshots, the session.
//
// Score modes (wait, follow, play-along): per hand an IncrementalPlanner over the piece's columns.
// After each note the columns the player has reached are committed (a finger shown as played never
// changes) and the window from there is planned again. A note played where the planned hand cannot
// reach (a wrong or extra note away from the plan) says where the hand really is: the next open
// column is re-anchored there (IncrementalPlanner::reanchorHandAt) and the rest planned from it.
// Free play (no piece, or mode free play): notes below splitPitch go to the left hand, chords are
// grouped within chordWindowSec and pushed into an online planner per hand; the motion is that of
// what was played.
// Times: events carry steady-clock nanoseconds; the session counts performance seconds from
// start() (or the first event). Motion frames are on the timeline (score seconds; in free play
// performance seconds).
#pragma once
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "fingering/incremental.h"
#include "fingering/planner.h"
#include "follow/follower.h"
#include "follow/take_stats.h"
#include "hand/hand_model.h"
#include "keyboard/keyboard.h"
#include "motion/motion_window.h"
#include "music/piece.h"

namespace kenban::session {

// --- input ---------------------------------------------------------------------------------------
// One MIDI message as a live source delivers it (the session does not depend on midi_io).
struct SessionInput {
  std::int64_t timeNs = 0;  // steady clock
  std::uint8_t status = 0;
  std::uint8_t data1 = 0;
  std::uint8_t data2 = 0;
};

// --- settings ------------------------------------------------------------------------------------
struct SessionSettings {
  follow::FollowSettings follow;  // mode, hands, tempo, loop, tolerances (FreePlay: no piece needed)
  int windowColumns = 32;         // fingering planned this many columns ahead of the player (per hand)
  double lookAheadSec = 2.0;      // motion planned for [position, position + this] (timeline seconds)
  double motionStepSec = 0.1;     // the motion is planned again when the timeline moved this far ...
  bool planMotion = true;         // ... or the fingers changed; false: no motion (fingering only)
  bool reanchor = true;           // re-anchor the fingering on notes played out of the plan's reach
  double reanchorToleranceMm = 12.0;  // states within this of the observed hand position are kept
  double chordWindowSec = 0.030;  // free play: notes within this of a chord's first note are one chord
  int splitPitch = 60;            // free play: notes below it are the left hand's
  int freePlayLag = 16;           // free play: the online planner's lag bound (columns)
  int upcomingNotes = 8;          // notes ahead per hand in a snapshot
  int recentJudgements = 16;      // judgements kept for a snapshot
  MotionConfig motion;
  MotionWindowConfig motionWindow;
};

// --- reports and snapshots -----------------------------------------------------------------------
enum class Verdict : std::uint8_t { Correct, Early, Late, Wrong, Extra, Missed, Played };
const char* verdictName(Verdict v);  // "correct", "early", "late", "wrong", "extra", "missed", "played"

// What the session says about one note: a played note's judgement (Played in free play), or an
// expected note decided Missed.
struct NoteReport {
  Verdict verdict = Verdict::Played;
  double timeSec = 0.0;   // performance seconds (Missed: when it was decided)
  int pitch = 0;
  Hand hand = Hand::Unknown;
  int finger = 0;         // the planned finger of the expected note (free play: the planned one), 0 = none
  double errorMs = 0.0;   // played minus due, when timed
  bool timed = false;
  int note = -1;          // the piece's note (free play: the played note's index), -1 for Extra
  double scoreSec = 0.0;  // where in the score
  bool revised = false;   // replaces an earlier report of the same note (see Follower::revisions())
};

// One note ahead of the player with its planned finger.
struct UpcomingNote {
  int note = -1;  // Piece::notes index
  int pitch = 0;
  double onsetSec = 0.0;  // timeline (score) seconds
  double durationSec = 0.0;
  int finger = 0;          // planned, 0 where not planned yet
  bool committed = false;  // the finger is fixed
  bool expected = true;    // the player plays it (false: the other hand's, with one hand practised)
};

struct HandCounts {
  follow::AccuracyCounts counts;
  double accuracy() const { return counts.accuracy(); }
};

struct SessionSnapshot {
  double nowSec = 0.0;       // performance seconds
  double positionSec = 0.0;  // the timeline's position (score seconds; free play: performance seconds)
  follow::FollowMode mode = follow::FollowMode::Follow;
  follow::Phase phase = follow::Phase::Idle;
  int chord = -1;            // the follower's chord
  int heldChord = -1;        // wait mode
  int bar = 0;
  double tempo = 1.0;        // performance seconds per score second
  double tempoPercent = 100.0;  // of the score's tempo
  std::vector<UpcomingNote> right, left;  // the next notes per hand, in onset order
  std::vector<NoteReport> recent;         // the latest judgements, oldest first
  HandCounts overall, rightCounts, leftCounts;  // running accuracy
  MotionSnapshot motion;     // [position, position + lookAhead] (free play: the last lookAhead)
  std::vector<int> committedFingers;  // per piece note (free play: per played note), 0 = open
  int reanchors = 0;
};

// --- the session ---------------------------------------------------------------------------------
class Session {
 public:
  // `piece` empty (or settings.follow.mode FreePlay): free play. The piece's hands must be assigned.
  Session(std::optional<Piece> piece, SessionSettings settings, const Keyboard& keyboard,
          const HandModel& hand, const PlanOptions& plan = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Starts the take at nowNs: performance time 0. Play-along and wait start their timeline (and
  // lead-in) here; follow waits for the first note. Without a call the first event starts it.
  void start(std::int64_t nowNs);
  // One MIDI message; note-ons and note-offs are used, the rest ignored.
  void feed(const SessionInput& event);
  // Time passes: free-play chords are closed, the motion is planned again when due.
  void tick(std::int64_t nowNs);
  // Ends the take: unplayed notes passed become Missed, free-play fingers are all committed.
  void finish(std::int64_t nowNs);

  // The reports made since the last call, in order (what a console prints as it goes).
  std::vector<NoteReport> takeReports();
  // Ticks, then the state at nowNs as plain data.
  SessionSnapshot snapshot(std::int64_t nowNs);

  bool freePlay() const { return freePlay_; }
  const follow::Follower& follower() const { return *follower_; }
  // The take's statistics (score modes; empty counts in free play).
  follow::TakeStats stats() const;
  const Piece& piece() const { return piece_; }         // the score (free play: what was played)
  const std::vector<int>& fingers() const { return fingers_; }           // planned, per note
  const std::vector<int>& committedFingers() const { return committed_; }  // 0 = not committed
  int reanchorCount() const { return reanchors_; }
  int playedNotes() const { return playedNotes_; }
  double secondsAt(std::int64_t nowNs) const;  // performance seconds
  const SessionSettings& settings() const { return settings_; }
  const MotionWindow* motion() const { return motion_.get(); }

 private:
  struct HandPlan;  // one hand's planner and columns
  void ensureStarted(std::int64_t nowNs);
  void noteOn(double t, int pitch, int velocity);
  void noteOff(double t, int pitch);
  void onResults(std::span<const follow::MatchResult> results, int playedPitch, double t);
  void maybeReanchor(const follow::MatchResult& r);
  void commitAndPlan();
  void replan(HandPlan& hp);
  void freeNoteOn(double t, int pitch, int velocity);
  void flushFreeChords(double t, bool all);
  void pushFreeChord(HandPlan& hp, int nextPitch);  // nextPitch: the note that closed it, -1 if none
  bool opensPhrase(const HandPlan& hp) const;
  void updateMotion(double nowSec, bool force);
  void addReport(const NoteReport& r);
  HandPlan& plan(Hand h);
  const HandPlan& plan(Hand h) const;
  NoteReport reportOf(const follow::MatchResult& r) const;

  SessionSettings settings_;
  Keyboard keyboard_;
  HandModel hand_;
  PlanOptions planOptions_;
  bool freePlay_ = false;
  Piece piece_;
  std::unique_ptr<follow::Follower> follower_;
  std::unique_ptr<HandPlan> right_, left_;
  std::unique_ptr<MotionWindow> motion_;
  std::vector<int> fingers_;    // per note: the latest plan
  std::vector<int> committed_;  // per note: committed fingers
  std::vector<std::vector<int>> notesByHand_;  // per hand (0 right, 1 left): piece notes by onset
  std::optional<std::int64_t> originNs_;
  bool finished_ = false;
  bool fingersDirty_ = true;
  double lastMotionPos_ = -1e9;
  double lastMotionNow_ = -1e9;
  double freeSeamSec_ = 1e300;  // free play: the earliest onset whose motion changed since the update
  std::vector<int> motionFingers_;  // score modes: the fingers the motion was planned with
  std::vector<std::pair<follow::MatchKind, Hand>> counted_;  // per Follower::results(): what was counted
  int reanchors_ = 0;
  int playedNotes_ = 0;
  follow::AccuracyCounts overall_, rightCounts_, leftCounts_;
  std::vector<NoteReport> outbox_;
  std::deque<NoteReport> recent_;
};

}  // namespace kenban::session
