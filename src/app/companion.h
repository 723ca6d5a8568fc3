// Companion: the live engine behind the window, with no window. It reads and plans pieces off the
// calling thread, keeps the MIDI input open, runs takes (a session fed from the keyboard or from a
// replayed file), journals every event as it arrives and saves each take with its statistics.
// The window calls frame() once per frame on its main thread; nothing there waits on MIDI or a file.
// Sections: settings, state, the companion.
//
// Clocks: live, time is steady_clock. With a stepped clock (screenshots, `kenban render`) time is
// whatever the caller passes, and a replay is fed on a virtual clock: each event when the caller's
// time reaches its stamp, so that a frame at time t shows exactly what had been played by t.
#pragma once
#include <cstdint>
#include <deque>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/common.h"
#include "app/sounder.h"
#include "follow/follower.h"
#include "midi_io/event_ring.h"
#include "midi_io/live_input.h"
#include "midi_io/replay.h"
#include "midi_io/smf.h"
#include "midi_io/take_journal.h"
#include "session/session.h"

namespace kenban::app {

// --- settings ------------------------------------------------------------------------------------
struct CompanionConfig {
  Keyboard keyboard;
  HandModel hand = defaultHandModel();
  midi::MidiApi api = midi::MidiApi::Default;
  std::string input;         // the MIDI input to open (number, name or part); empty: the last used
  bool openInput = true;     // false: no keyboard (render, tests)
  std::string sound;         // a MIDI output for the metronome and the other hand's part; empty: none
  bool steppedClock = false; // see the header comment
  bool journal = true;       // record takes (the window always does; render does not)
  std::filesystem::path takesDir;  // empty: the user's (midi::userDirs().takes())
};

// What a take is started with; what is not set here keeps its default.
struct TakeSettings {
  follow::FollowMode mode = follow::FollowMode::Follow;
  follow::HandsToPlay hands = follow::HandsToPlay::Both;
  bool otherHandMuted = false;  // with one hand practised: the other hand's part is not sounded
  double tempoPercent = 100.0;
  bool metronome = true;        // clicks on the sound output (play-along and the count-in)
  double leadInBeats = 0.0;
  std::optional<follow::LoopRange> loop;
  double startScoreSec = 0.0;
  double lookAheadSec = 2.5;     // the motion planned ahead (the guide hand leads by up to 2 s)
  std::string replay;           // Demo: this MIDI file is played in as if live; empty: the keyboard
  std::shared_ptr<const midi::SmfFile> replayData;  // ... or this one, already read (named by `replay`)
  double replaySpeed = 1.0;
};

// --- state ---------------------------------------------------------------------------------------
enum class CompanionState {
  NoPiece,   // nothing loaded (free play is still possible)
  Loading,   // a piece is being read and planned
  Ready,     // a piece is loaded; no take
  Starting,  // a take's plan is being made
  Running,   // a take
};
const char* companionStateName(CompanionState s);

// What one frame brought: the keys played (for the keyboard's display) and the session's
// judgements, in order.
struct KeyEvent {
  int pitch = 0;
  bool down = false;
  double perfSec = 0.0;         // performance seconds of the take (0 outside a take)
  std::int64_t stampNs = 0;     // the input's stamp (steady clock, or the virtual clock)
};
struct FrameEvents {
  std::vector<KeyEvent> keys;
  std::vector<session::NoteReport> reports;
  bool takeStarted = false, takeEnded = false;
};

struct InputStatus {
  std::vector<std::string> ports;  // the MIDI inputs there are (as of the last refresh)
  std::string connected;           // the port connected, empty if none
  std::string state;               // in words: "connected", "waiting for Piano", "lost", "no MIDI"
  double eventsPerSecond = 0.0;
  std::uint64_t overflow = 0;      // events lost to a full queue, this run
};

// The take just ended.
struct TakeSummary {
  follow::TakeStats stats;
  std::filesystem::path midi, statsFile;  // empty when not journaled
  double durationSec = 0.0;
  int notesPlayed = 0;
  follow::FollowMode mode = follow::FollowMode::Follow;
};

// --- the companion -------------------------------------------------------------------------------
class Companion {
 public:
  explicit Companion(CompanionConfig config);
  ~Companion();
  Companion(const Companion&) = delete;
  Companion& operator=(const Companion&) = delete;

  // Reads and plans a piece off this thread (nullopt: the embedded default). A take running is
  // ended and saved first.
  void openPiece(const std::optional<std::filesystem::path>& path);
  // Starts a take: its plan is made off this thread (state Starting), then the input is fed to it.
  // Free play needs no piece.
  void start(const TakeSettings& settings, std::int64_t nowNs);
  // Ends the take and saves it (the summary and any error come with the next frames).
  void stop(std::int64_t nowNs);
  // Once per frame: picks up finished background work, drains the inputs into the take (journal
  // first), sounds what is due, and watches the input's connection.
  FrameEvents frame(std::int64_t nowNs);

  CompanionState state() const { return state_; }
  // Loading or Starting: the work's share done (an estimate from the piece's size) and what it is.
  double progress(std::int64_t nowNs) const;
  const std::string& progressText() const { return progressText_; }
  // Messages for the window (a file that could not be read, a device lost, a take saved ...),
  // oldest first; taken once.
  std::vector<std::string> takeMessages();
  std::vector<std::string> takeErrors();

  bool hasPiece() const { return piece_.has_value(); }
  const std::string& pieceName() const { return pieceName_; }
  double pieceLengthSec() const { return pieceLengthSec_; }  // the loaded piece's last note-off
  const std::optional<std::filesystem::path>& piecePath() const { return piecePath_; }
  // The session shown: the take's, else the loaded piece's preview (not started), else none.
  const session::Session* session() const;
  session::SessionSnapshot snapshot(std::int64_t nowNs);
  const TakeSettings& takeSettings() const { return settings_; }
  const std::optional<TakeSummary>& lastTake() const { return lastTake_; }
  bool replaying() const { return replay_ != nullptr; }

  InputStatus inputStatus() const;
  void refreshPorts();
  // Opens another input (or the same one again).
  void selectInput(const std::string& port, std::int64_t nowNs);

  const CompanionConfig& config() const { return config_; }

 private:
  struct Plan;  // a piece and the session planned for it
  void openLiveInput(std::int64_t nowNs);
  void beginTake(std::unique_ptr<session::Session> s, std::int64_t nowNs);
  void endTake(std::int64_t nowNs, const std::string& why);
  void drain(std::int64_t nowNs, FrameEvents& out);
  void feed(const midi::MidiEvent& e, FrameEvents& out);
  std::unique_ptr<session::Session> makeSession(const TakeSettings& s) const;

  CompanionConfig config_;
  CompanionState state_ = CompanionState::NoPiece;
  std::optional<LoadedPiece> piece_;
  std::string pieceName_;
  double pieceLengthSec_ = 0.0;
  std::optional<std::filesystem::path> piecePath_;
  TakeSettings settings_;
  std::unique_ptr<session::Session> preview_, take_;
  std::future<std::unique_ptr<Plan>> loading_;
  std::future<std::unique_ptr<session::Session>> starting_;
  std::int64_t workStartNs_ = 0;
  double workExpectedSec_ = 1.0;
  std::string progressText_;
  std::vector<std::string> messages_, errors_;

  midi::EventRing liveRing_{1 << 14}, replayRing_{1 << 14};
  std::unique_ptr<midi::LiveInput> live_;
  std::unique_ptr<midi::ReplaySource> replay_;
  std::optional<midi::SmfFile> replayFile_;
  std::deque<midi::MidiEvent> pending_;  // stepped clock: replayed events not yet due
  std::vector<midi::MidiEvent> held_;    // played while the take's plan was being made
  std::unique_ptr<midi::TakeJournal> journal_;
  Sounder sounder_;
  bool sounderOpen_ = false;
  std::int64_t takeStartNs_ = 0, takeWallStartNs_ = 0;
  std::size_t takeEvents_ = 0;
  std::optional<TakeSummary> lastTake_;
  std::vector<std::string> ports_;
  std::deque<std::int64_t> recentEventNs_;  // for the events per second
  std::vector<midi::MidiEvent> batch_;
};

}  // namespace kenban::app
