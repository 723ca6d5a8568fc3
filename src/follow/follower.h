// The follower a practice session drives: modes, hands, loop, lead-in, and the judgement of every
// played and expected note. Pure: it is given timestamped note events and the time, and answers
// with plain data. Sections: settings, results and state, the follower.
//
// Modes (FollowMode):
//  - Wait: the timeline runs at the set tempo up to the next chord and holds there until that chord
//    is played as `strictness` asks. The follower underneath is the same HMM with timing ignored,
//    so a wrong note is read as wrong or extra and the next right notes are right again: a slip
//    never cascades, and a player who goes on regardless takes the hold along.
//  - Follow: the timeline follows the player's position and smoothed tempo.
//  - PlayAlong: the timeline runs at a fixed tempo (tempoPercent, or tempoBpm); notes are judged
//    against it, and beatTimes() gives the clicks of a metronome.
//  - FreePlay: no piece; the notes are only recorded.
// Timing: a matched note is Early or Late when its distance from its due time exceeds
// toleranceBeats of a beat, clamped to [minToleranceMs, maxToleranceMs] (±¼ beat within 80..250 ms).
// Due times: Follow predicts each chord from the player's own tempo; PlayAlong from the timeline;
// Wait measures a chord's notes from its first played note (the player may wait freely).
// A note is Missed once the player has moved two chords past it, and past the chords near it in
// the score whose notes may come in any order (or jumped away, or finish()).
// Wrong and extra are told apart by what follows, so a judgement may be revised once: a note read
// as a wrong pitch for a note that is then played after all was an extra note; an extra note
// played where a note then goes missed, and near its pitch, was that note played wrong (it is not
// reported Missed); a note about to be Missed whose pitch was played, among the notes of its chord,
// but taken for the same pitch in the chord before, was that note (the one before is then the
// missed one). results() always holds the latest judgements; revisions() the changes.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "follow/expected_score.h"
#include "follow/score_follower.h"
#include "music/piece.h"

namespace kenban::follow {

// --- settings -----------------------------------------------------------------------------------
enum class FollowMode : std::uint8_t { Wait, Follow, PlayAlong, FreePlay };
const char* followModeName(FollowMode mode);  // "wait", "follow", "play-along", "free play"

// When a held chord counts as played in wait mode.
enum class WaitStrictness : std::uint8_t {
  AnyNote,        // one right note of it
  AllNotes,       // all of its notes, right
  AllowOneWrong,  // all but one of its notes right (the one wrong or left out)
};

struct LoopRange {
  double aSec = 0.0;  // score seconds; the loop is [aSec, bSec)
  double bSec = 0.0;
};

struct FollowSettings {
  FollowMode mode = FollowMode::Follow;
  HandsToPlay hands = HandsToPlay::Both;
  WaitStrictness strictness = WaitStrictness::AllowOneWrong;
  double tempoPercent = 100.0;  // of the score's tempo: play-along, wait's pacing, follow's first guess
  double tempoBpm = 0.0;        // > 0: beats per minute of the piece's beat at the start; wins over %
  double leadInBeats = 0.0;     // count-in before the first note is due, in beats (wins if > 0) ...
  double leadInSec = 0.0;       // ... or in seconds
  double startScoreSec = 0.0;   // where the take begins in the score
  std::optional<LoopRange> loop;
  double toleranceBeats = 0.25;
  double minToleranceMs = 80.0;
  double maxToleranceMs = 250.0;
  FollowerOptions follower;     // the HMM's options (wait mode sets its timing weight to 0)
};

// --- results and state --------------------------------------------------------------------------
enum class MatchKind : std::uint8_t { Correct, Early, Late, WrongPitch, Extra, Missed };
const char* matchKindName(MatchKind kind);  // "correct", "early", "late", "wrong", "extra", "missed"
inline bool pitchCorrect(MatchKind k) { return k == MatchKind::Correct || k == MatchKind::Early || k == MatchKind::Late; }

// The judgement of one played note (Correct .. Extra) or one expected note (Missed).
struct MatchResult {
  MatchKind kind = MatchKind::Extra;
  double timeSec = 0.0;     // the played note's onset; for Missed, when it was decided
  int pitch = 0;            // the played pitch; for Missed, the expected one
  int velocity = 0;         // 0 for Missed
  int expectedNote = -1;    // ExpectedScore::notes index (matched, meant or missed); -1 for Extra
  int chord = -1;           // the expected note's chord; for Extra the follower's chord (may be -1)
  int bar = 0;
  Hand hand = Hand::Unknown;  // the expected note's hand; for Extra the nearest expected note's
  double scoreSec = 0.0;    // the expected note's onset; for Extra the follower's position
  double errorMs = 0.0;     // onset minus due time, for pitch-correct notes with a due time, else 0
  bool timed = false;       // errorMs is meaningful
  int loopPass = 0;         // how many times the loop had wrapped
  bool revised = false;     // changed after it was first reported (see Follower::revisions())
  int revisionOf = -1;      // in Follower::revisions(): the index in results() it replaces
};

enum class NoteStatus : std::uint8_t { Pending, Correct, WrongPitch, Missed };

enum class Phase : std::uint8_t { Idle, LeadIn, Playing, Finished };
const char* phaseName(Phase phase);

struct FollowState {
  Phase phase = Phase::Idle;
  double positionSec = 0.0;  // the timeline's score position in this mode (what a display shows)
  double followerSec = 0.0;  // where the player is, estimated from their notes and tempo
  int chord = -1;            // the follower's chord (-1 before the first)
  int heldChord = -1;        // wait mode: the chord the timeline waits for
  double tempo = 1.0;        // performance seconds per score second (the player's; fixed in play-along)
  int bar = 0;               // of followerSec
  int loopPass = 0;
};

struct TempoPoint {
  double timeSec = 0.0;   // performance time
  double scoreSec = 0.0;
  double tempo = 1.0;     // performance seconds per score second
};

struct PlayedNote {
  double onsetSec = 0.0;
  double offsetSec = -1.0;  // -1 while held
  int pitch = 0;
  int velocity = 0;
};

// --- the follower -------------------------------------------------------------------------------
class Follower {
 public:
  // Builds the expected score from `piece` (which need not outlive the follower).
  explicit Follower(const Piece& piece, FollowSettings settings = {});
  Follower(const Follower&) = delete;  // the HMM refers to score_
  Follower& operator=(const Follower&) = delete;

  const ExpectedScore& score() const { return score_; }
  const FollowSettings& settings() const { return settings_; }

  // Starts the take at performance time nowSec: the lead-in runs, then the first chord is due.
  // Without a call the take starts with the first note, and the first chord has no due time.
  void start(double nowSec);
  // A note-on; returns the judgements it produced (its own, and notes now decided Missed).
  // Valid until the next call.
  std::span<const MatchResult> noteOn(double timeSec, int pitch, int velocity);
  void noteOff(double timeSec, int pitch);
  // Ends the take: the unplayed notes of the chords passed become Missed. Returns those.
  std::span<const MatchResult> finish(double nowSec);
  // Sets or clears the A-B loop (score seconds); the follower goes to A unless it is inside.
  void setLoop(std::optional<LoopRange> loop);

  FollowState state(double nowSec) const;
  // Performance times in [fromSec, toSec) of the beats: the count-in, then the piece's beats on
  // the timeline (play-along) or as predicted from the player's position and tempo.
  std::vector<double> beatTimes(double fromSec, double toSec) const;
  double leadInSec() const { return leadInSec_; }
  double setTempo() const { return setTempo_; }  // performance s per score s of tempoPercent/Bpm
  std::optional<double> firstDueSec() const { return firstDueSec_; }

  const std::vector<NoteStatus>& noteStatus() const { return status_; }  // per expected note
  bool chordSatisfied(int chord) const;  // by the wait strictness
  const std::vector<MatchResult>& results() const { return results_; }   // the whole take
  // Earlier judgements that the latest noteOn() or finish() revised (each with revisionOf set);
  // results() already holds them. Valid until the next call.
  std::span<const MatchResult> revisions() const { return revisions_; }
  const std::vector<TempoPoint>& tempoCurve() const { return tempoCurve_; }
  const std::vector<PlayedNote>& played() const { return played_; }
  const ScoreFollower& hmm() const { return hmm_; }

 private:
  void push(const MatchResult& r);
  void revise(int index, const MatchResult& r);
  bool reviseExtraAsWrong(int expectedNote);  // for a note about to be Missed
  bool reviseRepeatedNote(int expectedNote, double timeSec);  // for a note about to be Missed
  void decideMissed(int fromChord, int toChord, double timeSec);  // inclusive, in playing order
  void resetChords(int fromChord, int toChord);
  int chordOfTake() const;  // the first chord of the take (loop A, or startScoreSec)
  int heldChord() const;
  void updateHold(double timeSec);
  double toleranceMs(double scoreSec, double tempo) const;
  double followerPosition(double nowSec) const;
  double timelinePosition(double nowSec) const;  // play-along

  FollowSettings settings_;
  ExpectedScore score_;
  ScoreFollower hmm_;
  double setTempo_ = 1.0;
  double leadInSec_ = 0.0;
  std::optional<double> startSec_;
  std::optional<double> firstDueSec_;
  bool finished_ = false;
  int frontier_ = 0;   // chords before it (in playing order) are decided
  int loopPass_ = 0;
  int held_ = -1;      // wait mode: the chord held
  double holdFromSec_ = 0.0;       // wait mode: the timeline left holdFromScoreSec at this time
  double holdFromScoreSec_ = 0.0;
  std::vector<NoteStatus> status_;
  std::vector<MatchResult> results_;
  std::vector<MatchResult> eventResults_;
  std::vector<MatchResult> revisions_;
  std::vector<int> wrongResult_;  // per expected note: the results_ index of the latest WrongPitch meaning it
  std::vector<int> earlierWrong_;  // per result: the WrongPitch before it meaning the same note, or -1
  std::vector<double> judgedAtSec_;  // per result: the follower's score position when it was made
  std::vector<TempoPoint> tempoCurve_;
  std::vector<PlayedNote> played_;
};

}  // namespace kenban::follow
