// Companion (see companion.h). Sections: background work, the companion, takes, the frame, input.
#include "app/companion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/common.h"
#include "app/take_files.h"
#include "midi_io/user_dirs.h"

namespace kenban::app {

const char* companionStateName(CompanionState s) {
  switch (s) {
    case CompanionState::NoPiece: return "no piece";
    case CompanionState::Loading: return "loading";
    case CompanionState::Ready: return "ready";
    case CompanionState::Starting: return "starting";
    case CompanionState::Running: return "running";
  }
  return "?";
}

namespace {
// The clock the MIDI input stamps its events with.
std::int64_t steadyNs() { return midi::LiveInput::nowNs(); }
// Planning costs about this much per note on a modest machine (fingering and the whole piece's
// motion); the progress bar's estimate, never a promise.
constexpr double kPlanSecPerNote = 0.0003;

template <class T>
bool ready(const std::future<T>& f) {
  return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

session::SessionSettings sessionSettings(const TakeSettings& t) {
  session::SessionSettings s;
  s.follow.mode = t.mode;
  s.follow.hands = t.hands;
  s.follow.tempoPercent = t.tempoPercent;
  s.follow.leadInBeats = t.leadInBeats;
  s.follow.loop = t.loop;
  s.follow.startScoreSec = t.startScoreSec;
  s.lookAheadSec = t.lookAheadSec;
  return s;
}
// The session of a take (or a preview) with these settings; free play takes no piece.
std::unique_ptr<session::Session> newSession(const Piece* piece, const TakeSettings& t, const Keyboard& keyboard,
                                             const HandModel& hand) {
  std::optional<Piece> p;
  if (piece && t.mode != follow::FollowMode::FreePlay) p = *piece;
  return std::make_unique<session::Session>(p, sessionSettings(t), keyboard, hand);
}
}  // namespace

// --- background work -------------------------------------------------------------------------------
struct Companion::Plan {
  LoadedPiece piece;
  std::unique_ptr<session::Session> preview;
};

// --- the companion ---------------------------------------------------------------------------------
Companion::Companion(CompanionConfig config) : config_(std::move(config)), batch_(512) {
  if (config_.takesDir.empty()) config_.takesDir = midi::userDirs().takes();
  if (config_.journal) {
    // Takes a killed process left behind become MIDI files first.
    const midi::RecoveryReport r = midi::recoverTakes(config_.takesDir);
    for (const std::string& line : r.lines()) messages_.push_back(line);
  }
  if (!config_.sound.empty()) {
    if (midi::Status s = sounder_.open(config_.sound, config_.api); !s) {
      errors_.push_back("sound out to " + config_.sound + ": " + s.message());
    } else {
      sounderOpen_ = true;
    }
  }
  if (config_.openInput) openLiveInput(steadyNs());
}

Companion::~Companion() {
  if (take_) endTake(config_.steppedClock ? takeStartNs_ : steadyNs(), "window closed");
  if (live_) live_->stop();
  sounder_.stop();
}

std::unique_ptr<session::Session> Companion::makeSession(const TakeSettings& s) const {
  return newSession(piece_ ? &piece_->piece : nullptr, s, config_.keyboard, config_.hand);
}

void Companion::openPiece(const std::optional<std::filesystem::path>& path) {
  const std::int64_t now = steadyNs();
  if (take_) endTake(now, "a new piece was opened");
  starting_ = {};
  state_ = CompanionState::Loading;
  workStartNs_ = now;
  workExpectedSec_ = 0.5;
  progressText_ = "reading " + (path ? path->filename().string() : std::string("the default piece"));
  const Keyboard keyboard = config_.keyboard;
  const HandModel hand = config_.hand;
  TakeSettings preview = settings_;
  preview.mode = follow::FollowMode::Follow;
  loading_ = std::async(std::launch::async, [path, keyboard, hand, preview]() {
    auto plan = std::make_unique<Plan>();
    plan->piece = loadPiece(path, false);  // throws InputError: the future carries it
    plan->preview = newSession(&plan->piece.piece, preview, keyboard, hand);
    return plan;
  });
  piecePath_ = path;
}

void Companion::start(const TakeSettings& settings, std::int64_t nowNs) {
  if (take_) endTake(nowNs, "a new take was started");
  if (state_ == CompanionState::Loading || state_ == CompanionState::Starting) {
    errors_.push_back("wait until the piece is planned");
    return;
  }
  if (settings.mode != follow::FollowMode::FreePlay && !piece_) {
    errors_.push_back(std::string(follow::followModeName(settings.mode)) + " needs a piece: open one first");
    return;
  }
  replayFile_.reset();
  if (settings.replayData) {
    replayFile_ = *settings.replayData;
  } else if (!settings.replay.empty()) {
    Result<midi::SmfFile> f = midi::readSmfFile(settings.replay, midi::SmfMode::Lenient);
    if (!f) {
      errors_.push_back("cannot replay " + f.error().toString());
      return;
    }
    replayFile_ = pianistsPart(f.value());
  }
  settings_ = settings;
  state_ = CompanionState::Starting;
  workStartNs_ = nowNs;
  const std::size_t notes = piece_ ? piece_->piece.notes.size() : 0;
  workExpectedSec_ = 0.05 + kPlanSecPerNote * static_cast<double>(notes);
  progressText_ = "planning " + std::to_string(notes) + " notes";
  if (config_.steppedClock) {
    // Screenshots and render: the same plan, made at once, so that frame times are exact.
    beginTake(makeSession(settings), nowNs);
    return;
  }
  // The worker gets its own copies: a piece opened meanwhile does not touch them.
  const Keyboard keyboard = config_.keyboard;
  const HandModel hand = config_.hand;
  std::optional<Piece> piece;
  if (piece_) piece = piece_->piece;
  starting_ = std::async(std::launch::async, [piece, settings, keyboard, hand]() {
    return newSession(piece ? &*piece : nullptr, settings, keyboard, hand);
  });
}

void Companion::stop(std::int64_t nowNs) {
  if (state_ == CompanionState::Starting) {
    starting_ = {};
    held_.clear();
    state_ = piece_ ? CompanionState::Ready : CompanionState::NoPiece;
    return;
  }
  if (take_) endTake(nowNs, "stopped");
}

double Companion::progress(std::int64_t nowNs) const {
  if (state_ != CompanionState::Loading && state_ != CompanionState::Starting) return 1.0;
  const double elapsed = static_cast<double>(nowNs - workStartNs_) * 1e-9;
  return std::clamp(elapsed / std::max(0.05, workExpectedSec_), 0.0, 0.95);
}

std::vector<std::string> Companion::takeMessages() { return std::exchange(messages_, {}); }
std::vector<std::string> Companion::takeErrors() { return std::exchange(errors_, {}); }

const session::Session* Companion::session() const { return take_ ? take_.get() : preview_.get(); }

session::SessionSnapshot Companion::snapshot(std::int64_t nowNs) {
  if (take_) return take_->snapshot(nowNs);
  if (preview_) return preview_->snapshot(nowNs);
  return {};
}

// --- takes -----------------------------------------------------------------------------------------
void Companion::beginTake(std::unique_ptr<session::Session> s, std::int64_t nowNs) {
  take_ = std::move(s);
  std::int64_t startNs = nowNs + (config_.steppedClock ? 0 : 20'000'000);  // a moment to get going
  // Notes played while the take's plan was being made belong to it: it starts with the first.
  if (!held_.empty()) startNs = std::min(startNs, held_.front().timeNs);
  takeStartNs_ = startNs;
  takeWallStartNs_ = steadyNs();
  takeEvents_ = 0;
  pending_.clear();
  if (config_.journal) {
    journal_ = std::make_unique<midi::TakeJournal>();
    if (midi::Status st = journal_->open(config_.takesDir, startNs); !st) {
      errors_.push_back("cannot record the take in " + config_.takesDir.string() + ": " + st.message());
      journal_.reset();
    }
  }
  if (replayFile_) {
    replay_ = std::make_unique<midi::ReplaySource>(replayRing_);
    midi::ReplayOptions o;
    o.speed = settings_.replaySpeed > 0.0 ? settings_.replaySpeed : 1.0;
    o.virtualClock = config_.steppedClock;
    if (midi::Status st = replay_->start(*replayFile_, o, startNs); !st) {
      errors_.push_back("cannot replay " + settings_.replay + ": " + st.message());
      replay_.reset();
    }
  }
  take_->start(startNs);
  state_ = CompanionState::Running;
  progressText_.clear();
  FrameEvents shown;  // (their keys were shown as they came)
  for (const midi::MidiEvent& e : held_) feed(e, shown);
  held_.clear();
}

void Companion::endTake(std::int64_t nowNs, const std::string& why) {
  if (!take_) return;
  if (replay_) {
    replay_->stop();
    replay_.reset();
  }
  FrameEvents ignored;
  drain(nowNs, ignored);
  pending_.clear();
  take_->finish(nowNs);
  sounder_.stop();
  TakeSummary summary;
  summary.stats = take_->stats();
  summary.durationSec = take_->secondsAt(nowNs);
  summary.notesPlayed = take_->playedNotes();
  summary.mode = take_->settings().follow.mode;
  if (journal_) {
    TakeInfo info;
    if (piecePath_ && summary.mode != follow::FollowMode::FreePlay) {
      std::error_code ec;
      info.piece = std::filesystem::weakly_canonical(std::filesystem::absolute(*piecePath_), ec);
    }
    info.hands = settings_.hands;
    info.setTempoPercent = settings_.tempoPercent;
    info.durationSec = summary.durationSec;
    info.wallSec = static_cast<double>(steadyNs() - takeWallStartNs_) * 1e-9;
    info.events = takeEvents_;
    info.ended = why;
    info.inputCounts = nlohmann::json{{"ring_overflow", liveRing_.overflowCount() + replayRing_.overflowCount()}};
    try {
      Result<TakeFiles> saved = saveTake(*journal_, *take_, info);
      if (saved) {
        summary.midi = saved.value().midi;
        summary.statsFile = saved.value().stats;
        messages_.push_back("take saved: " + summary.midi.string());
      } else {
        errors_.push_back("the take could not be written (its journal stays, to be recovered at the next start): " +
                          saved.error().toString());
      }
    } catch (const std::exception& e) {
      errors_.push_back(std::string("the take's statistics could not be written: ") + e.what());
    }
    journal_.reset();
  }
  lastTake_ = std::move(summary);
  take_.reset();
  state_ = piece_ ? CompanionState::Ready : CompanionState::NoPiece;
}

// --- the frame -------------------------------------------------------------------------------------
FrameEvents Companion::frame(std::int64_t nowNs) {
  FrameEvents out;
  if (ready(loading_)) {
    try {
      std::unique_ptr<Plan> plan = loading_.get();
      piece_ = std::move(plan->piece);
      pieceName_ = piece_->name;
      pieceLengthSec_ = 0.0;
      for (const Note& n : piece_->piece.notes) pieceLengthSec_ = std::max(pieceLengthSec_, n.offsetSec);
      preview_ = std::move(plan->preview);
      state_ = CompanionState::Ready;
      messages_.push_back("opened " + pieceName_ + " (" + std::to_string(piece_->piece.notes.size()) + " notes)");
    } catch (const std::exception& e) {
      errors_.push_back(std::string("cannot open the piece: ") + e.what());
      state_ = piece_ ? CompanionState::Ready : CompanionState::NoPiece;
    }
    loading_ = {};
  }
  if (ready(starting_)) {
    try {
      beginTake(starting_.get(), nowNs);
      out.takeStarted = true;
    } catch (const std::exception& e) {
      errors_.push_back(std::string("cannot start the take: ") + e.what());
      state_ = piece_ ? CompanionState::Ready : CompanionState::NoPiece;
    }
    starting_ = {};
  }
  if (live_) {
    for (const midi::InputEvent& e : live_->poll(nowNs)) {
      if (e.kind == midi::InputEvent::Kind::Disconnected || e.kind == midi::InputEvent::Kind::Error) {
        errors_.push_back(e.message + (take_ ? " (the take goes on recording)" : ""));
      } else {
        messages_.push_back(e.message);
        if (e.kind == midi::InputEvent::Kind::Connected || e.kind == midi::InputEvent::Kind::Reconnected) {
          const midi::UserDirs dirs = midi::userDirs();
          (void)midi::saveLastPort(dirs, midi::stablePortName(e.port));
        }
      }
    }
  }
  drain(nowNs, out);
  if (take_) {
    take_->tick(nowNs);
    if (sounderOpen_ && !(settings_.otherHandMuted && settings_.hands != follow::HandsToPlay::Both)) {
      sounder_.update(*take_, take_->secondsAt(nowNs));
    }
    for (session::NoteReport& r : take_->takeReports()) out.reports.push_back(r);
    if (journal_) {
      if (midi::Status s = journal_->poll(nowNs); !s) errors_.push_back("the take's journal: " + s.message());
    }
    // A replay ends its take when it has played everything (a keyboard's take ends on stop).
    if (replay_ && replay_->finished() && replayRing_.sizeApprox() == 0 && pending_.empty()) {
      endTake(nowNs, "replay finished");
      out.takeEnded = true;
    }
  }
  while (!recentEventNs_.empty() && recentEventNs_.front() < nowNs - 1'000'000'000) recentEventNs_.pop_front();
  return out;
}

void Companion::drain(std::int64_t nowNs, FrameEvents& out) {
  // The keyboard's events, then the replay's; each ring is in time order.
  for (;;) {
    const std::size_t n = liveRing_.popInto(batch_);
    if (n == 0) break;
    for (std::size_t i = 0; i < n; ++i) feed(batch_[i], out);
  }
  for (;;) {
    const std::size_t n = replayRing_.popInto(batch_);
    if (n == 0) {
      // On a stepped clock every event due by now must be here before the frame goes on: the
      // replay pushes in time order, so that is when one beyond now has come, or it has finished.
      const bool waiting = config_.steppedClock && replay_ && !replay_->finished() &&
                           (pending_.empty() || pending_.back().timeNs <= nowNs);
      if (!waiting) break;
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      continue;
    }
    pending_.insert(pending_.end(), batch_.begin(), batch_.begin() + static_cast<long>(n));
  }
  // Live, every replayed event is due when it arrives; on a stepped clock when the time reaches it.
  while (!pending_.empty() && (!config_.steppedClock || pending_.front().timeNs <= nowNs)) {
    feed(pending_.front(), out);
    pending_.pop_front();
  }
}

void Companion::feed(const midi::MidiEvent& e, FrameEvents& out) {
  if (state_ == CompanionState::Starting) {
    // The take's plan is being made: its first notes wait for it (shown on the keys already).
    const bool on = e.isNoteOn() && e.bytes[2] > 0;
    const bool off = e.isNoteOff() || (e.isNoteOn() && e.bytes[2] == 0);
    if (on || off) out.keys.push_back({e.bytes[1] & 0x7F, on, 0.0, e.timeNs});
    if (held_.size() < 100000) held_.push_back(e);
    return;
  }
  recentEventNs_.push_back(e.timeNs);
  if (recentEventNs_.size() > 100000) recentEventNs_.pop_front();
  const bool on = e.isNoteOn() && e.bytes[2] > 0;
  const bool off = e.isNoteOff() || (e.isNoteOn() && e.bytes[2] == 0);
  if (on || off) {
    out.keys.push_back({e.bytes[1] & 0x7F, on, take_ ? take_->secondsAt(e.timeNs) : 0.0, e.timeNs});
  }
  if (!take_) return;
  ++takeEvents_;
  if (journal_) {
    if (midi::Status s = journal_->append(e, e.timeNs); !s) errors_.push_back("the take's journal: " + s.message());
  }
  take_->feed(session::SessionInput{e.timeNs, e.bytes[0], e.size > 1 ? e.bytes[1] : std::uint8_t{0},
                                    e.size > 2 ? e.bytes[2] : std::uint8_t{0}});
}

// --- input -----------------------------------------------------------------------------------------
void Companion::openLiveInput(std::int64_t nowNs) {
  std::string port = config_.input;
  if (port.empty()) {
    if (std::optional<std::string> last = midi::loadLastPort(midi::userDirs())) port = *last;
  }
  if (live_) live_->stop();
  midi::LiveInputConfig cfg;
  cfg.api = config_.api;
  cfg.source = port;
  cfg.listen = config_.api == midi::MidiApi::Jack || port.empty();
  live_ = std::make_unique<midi::LiveInput>(liveRing_, cfg);
  if (midi::Status s = live_->start(nowNs); !s) {
    errors_.push_back("no MIDI input: " + s.message());
    live_.reset();
  }
  refreshPorts();
}

void Companion::refreshPorts() {
  const midi::PortList l = midi::listPorts(midi::PortDirection::Source, config_.api);
  ports_ = l.status ? l.names : std::vector<std::string>{};
}

void Companion::selectInput(const std::string& port, std::int64_t nowNs) {
  config_.input = port;
  openLiveInput(nowNs);
}

InputStatus Companion::inputStatus() const {
  InputStatus s;
  s.ports = ports_;
  s.overflow = liveRing_.overflowCount() + replayRing_.overflowCount();
  if (replay_) {
    s.state = "replaying " + std::filesystem::path(settings_.replay).filename().string();
  } else if (!live_) {
    s.state = "no MIDI input";
  } else {
    s.connected = live_->connectedPort();
    switch (live_->state()) {
      case midi::InputState::Connected: s.state = "connected"; break;
      case midi::InputState::Waiting:
        s.state = config_.input.empty() ? "listening (no input chosen)" : "waiting for " + config_.input;
        break;
      case midi::InputState::Lost: s.state = "lost: waiting for it to come back"; break;
      case midi::InputState::Closed: s.state = "closed"; break;
    }
  }
  s.eventsPerSecond = static_cast<double>(recentEventNs_.size());
  return s;
}

}  // namespace kenban::app
