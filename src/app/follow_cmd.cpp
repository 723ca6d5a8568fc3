// `kenban follow` (see follow_cmd.h). Sections: options, checking the arguments, the take's files,
// printing, the report and the trace, the loop.
//
// The loop runs on the main thread: it drains the event ring (journaling every event first), feeds
// the session, polls the input for connection changes and prints what the session says. When the
// ring is empty it waits 2 ms in sigtimedwait with INT, TERM and HUP blocked, so a signal ends the
// take at once, with no handler and no global flag. On a virtual clock (--replay --speed 0) the
// session's time is that of the events, not the clock's, and the wait is a short one while the
// replay thread fills the ring.
#include "app/follow_cmd.h"

#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/common.h"
#include "app/stop_signals.h"
#include "follow/expected_score.h"
#include "app/sounder.h"
#include "app/take_files.h"
#include "midi_io/live_input.h"
#include "midi_io/replay.h"
#include "midi_io/smf.h"
#include "midi_io/take_journal.h"
#include "midi_io/user_dirs.h"
#include "music/pitch.h"
#include "session/session.h"

namespace kenban::app {

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// --- checking the arguments ---------------------------------------------------------------------
struct Checked {
  midi::MidiApi api = midi::MidiApi::Default;
  std::optional<std::filesystem::path> report, trace;
  follow::FollowMode mode = follow::FollowMode::Follow;
  follow::HandsToPlay hands = follow::HandsToPlay::Both;
  follow::WaitStrictness strictness = follow::WaitStrictness::AllowOneWrong;
  std::optional<follow::LoopRange> loop;
  std::optional<LoadedPiece> piece;
  std::optional<midi::SmfFile> replay;  // the pianist's part (app/common.h)
  int replayLeftOut = 0;                 // accompaniment notes left out of it
  midi::ReplayOptions replayOptions;
};

// An output file named by `option`: its folder must exist and be writable, and it must not be a
// folder itself, so that the take never starts when its report could not be written.
std::filesystem::path checkOutput(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(option + ": give a file name");
  const fs::path p(path);
  fs::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw InputError(option + " " + path + ": is a folder, not a file");
  if (!fs::is_directory(dir, ec)) throw InputError(option + " " + path + ": the folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw InputError(option + " " + path + ": cannot write in " + dir.string());
  return p;
}

Checked check(const FollowArgs& a) {
  Checked c;
  const std::optional<midi::MidiApi> api = midi::parseMidiApi(a.api);
  if (!api) throw InputError("--api " + a.api + ": must be default, alsa or jack");
  c.api = *api;
  if (a.quiet && a.json) throw InputError("--quiet and --json: give one of them");
  if (!a.replay.empty() && !a.input.empty()) throw InputError("--replay and --input: give one input, not both");
  if (a.replay.empty() && (a.speed || a.fromSec)) throw InputError("--speed and --from need --replay FILE");
  const double speed = a.speed.value_or(1.0), fromSec = a.fromSec.value_or(0.0);
  if (!(std::isfinite(speed) && speed >= 0.0 && speed <= 1000.0)) {
    throw InputError("--speed " + num("%g", speed) +
                     ": must be 0 (as fast as possible) or above 0 and at most 1000");
  }
  if (!(std::isfinite(fromSec) && fromSec >= 0.0)) {
    throw InputError("--from " + num("%g", fromSec) + ": must be 0 seconds or more");
  }
  if (!(std::isfinite(a.tempoPercent) && a.tempoPercent >= 10.0 && a.tempoPercent <= 400.0)) {
    throw InputError("--tempo " + num("%g", a.tempoPercent) + ": must be between 10 and 400 (percent)");
  }
  if (!(std::isfinite(a.seconds) && a.seconds >= 0.0 && a.seconds <= 86400.0)) {
    throw InputError("--seconds " + num("%g", a.seconds) + ": must be between 0 (no limit) and 86400");
  }
  if (!a.loop.empty()) {
    if (a.loop.size() != 2 || !std::isfinite(a.loop[0]) || !std::isfinite(a.loop[1]) || a.loop[0] < 0.0 ||
        a.loop[1] <= a.loop[0]) {
      throw InputError("--loop: give A B, two score times in seconds with 0 <= A < B");
    }
    c.loop = follow::LoopRange{a.loop[0], a.loop[1]};
  }
  if (!(std::isfinite(a.leadInBeats) && a.leadInBeats >= 0.0 && a.leadInBeats <= 64.0)) {
    throw InputError("--lead-in " + num("%g", a.leadInBeats) + ": must be between 0 and 64 beats");
  }
  if (!a.sound.empty() && a.speed && *a.speed == 0.0) {
    throw InputError("--sound with --speed 0: sound needs the replay in real time");
  }
  if (a.strictness == "any") c.strictness = follow::WaitStrictness::AnyNote;
  else if (a.strictness == "all") c.strictness = follow::WaitStrictness::AllNotes;
  else if (a.strictness == "one-wrong") c.strictness = follow::WaitStrictness::AllowOneWrong;
  else throw InputError("--strictness '" + a.strictness + "': must be any, all or one-wrong");
  if (a.hands == "both") c.hands = follow::HandsToPlay::Both;
  else if (a.hands == "right") c.hands = follow::HandsToPlay::Right;
  else if (a.hands == "left") c.hands = follow::HandsToPlay::Left;
  else throw InputError("--hands " + a.hands + ": must be both, right or left");
  const std::string mode = a.mode.empty() ? (a.piece.empty() ? "free" : "follow") : a.mode;
  if (mode == "wait") c.mode = follow::FollowMode::Wait;
  else if (mode == "follow") c.mode = follow::FollowMode::Follow;
  else if (mode == "play-along") c.mode = follow::FollowMode::PlayAlong;
  else if (mode == "free") c.mode = follow::FollowMode::FreePlay;
  else throw InputError("--mode " + a.mode + ": must be wait, follow, play-along or free");
  if (a.piece.empty() && c.mode != follow::FollowMode::FreePlay) {
    throw InputError("--mode " + mode + " needs a piece (--piece FILE); without one kenban listens in free play");
  }
  if (!a.trace.empty() && c.mode == follow::FollowMode::FreePlay) {
    throw InputError("--trace " + a.trace + ": a score position needs a piece (--piece FILE) and a score mode");
  }
  if (!a.report.empty()) c.report = checkOutput("--report", a.report);
  if (!a.trace.empty()) c.trace = checkOutput("--trace", a.trace);
  if (c.report && c.trace && std::filesystem::absolute(*c.report) == std::filesystem::absolute(*c.trace)) {
    throw InputError("--report and --trace: give two different files");
  }
  if (!a.piece.empty()) c.piece = loadPiece(std::filesystem::path(a.piece), false);
  if (!a.replay.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(a.replay, ec)) throw InputError("--replay " + a.replay + ": no such file");
    Result<midi::SmfFile> f = midi::readSmfFile(a.replay, midi::SmfMode::Lenient);
    if (!f) throw InputError("--replay " + f.error().toString());
    c.replay = pianistsPart(f.value(), &c.replayLeftOut);
    c.replayOptions.speed = speed > 0.0 ? speed : 1.0;
    c.replayOptions.virtualClock = speed == 0.0;
    c.replayOptions.fromSec = fromSec;
    if (midi::Status s = midi::checkReplayOptions(c.replayOptions); !s) throw InputError(s.message());
  }
  return c;
}

// --- printing -----------------------------------------------------------------------------------
std::string reportLine(const session::NoteReport& r) {
  char line[160];
  const std::string finger = r.finger ? "finger " + std::to_string(r.finger) : "finger -";
  const std::string timing = r.timed ? num("%+.0f ms", r.errorMs) : "";
  std::snprintf(line, sizeof line, "%9.3f s  %-4s %-6s %-8s %-9s %s", r.timeSec, spellPitch(r.pitch).c_str(),
                r.hand == Hand::Unknown ? "-" : handName(r.hand), session::verdictName(r.verdict),
                finger.c_str(), timing.c_str());
  std::string s = line;
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::string pct(double v) { return std::isfinite(v) ? num("%.1f %%", 100.0 * v) : "-"; }

json countsJson(const follow::AccuracyCounts& c) {
  return json{{"judged", c.judged()}, {"pitch_correct", c.pitchCorrect()}, {"correct", c.correct},
              {"early", c.early},     {"late", c.late},                    {"wrong_pitch", c.wrongPitch},
              {"missed", c.missed},   {"extra", c.extra},                  {"accuracy", number(c.accuracy())},
              {"on_time_rate", number(c.onTimeRate())}};
}

// --- the report and the trace ------------------------------------------------------------------
const char* handWord(Hand h) { return h == Hand::Unknown ? "unknown" : handName(h); }

const char* resultName(follow::MatchKind k) {
  switch (k) {
    case follow::MatchKind::Correct: return "correct";
    case follow::MatchKind::Early: return "early";
    case follow::MatchKind::Late: return "late";
    case follow::MatchKind::WrongPitch: return "wrong";
    case follow::MatchKind::Extra: return "extra";
    case follow::MatchKind::Missed: return "missed";
  }
  return "?";
}

// What the loop noted per played note (note-on fed to the session), in order.
struct PlayedStamp {
  std::int64_t receivedNs = 0;  // the event's stamp (steady clock; on a virtual clock, its due time)
  std::int64_t verdictNs = 0;   // steady clock just after the session judged it
};

// Every played note with its verdict and the score note it matched, every score note with its
// result, from the follower's final judgements (a judgement revised later is reported as revised).
json reportJson(const session::Session& session, const std::vector<PlayedStamp>& stamps) {
  const follow::Follower& f = session.follower();
  const std::vector<follow::PlayedNote>& played = f.played();
  const std::vector<follow::MatchResult>& results = f.results();
  const follow::ExpectedScore& score = f.score();
  const Piece& piece = session.piece();
  const auto fingerOf = [&](int pieceNote) -> json {
    if (pieceNote < 0) return nullptr;
    const auto& committed = session.committedFingers();
    const auto& planned = session.fingers();
    int finger = pieceNote < static_cast<int>(committed.size()) ? committed[pieceNote] : 0;
    if (finger == 0 && pieceNote < static_cast<int>(planned.size())) finger = planned[pieceNote];
    return finger > 0 ? json(finger) : json(nullptr);
  };
  // The played notes' judgements: in score modes one per note-on, in order (Missed ones apart).
  std::vector<const follow::MatchResult*> judged;
  for (const follow::MatchResult& r : results) {
    if (r.kind != follow::MatchKind::Missed) judged.push_back(&r);
  }
  const bool free = session.freePlay() || judged.size() != played.size();
  struct ScoreResult {
    const follow::MatchResult* r = nullptr;
    int playedIndex = -1;
  };
  std::vector<ScoreResult> byExpected(score.notes.size());
  json playedJson = json::array();
  for (std::size_t i = 0; i < played.size(); ++i) {
    const follow::PlayedNote& p = played[i];
    json n{{"index", i},
           {"time_s", p.onsetSec},
           {"pitch", p.pitch},
           {"name", spellPitch(p.pitch)},
           {"velocity", p.velocity},
           {"released_s", p.offsetSec >= 0.0 ? json(p.offsetSec) : json(nullptr)}};
    if (i < stamps.size()) {
      n["received_ns"] = stamps[i].receivedNs;
      n["verdict_ns"] = stamps[i].verdictNs;
    }
    if (free) {
      n["verdict"] = "played";
      n["error_ms"] = nullptr;
      n["score_note"] = nullptr;
      n["hand"] = i < piece.notes.size() ? handWord(piece.notes[i].hand) : "unknown";
      n["finger"] = session.freePlay() ? fingerOf(static_cast<int>(i)) : json(nullptr);
    } else {
      const follow::MatchResult& r = *judged[i];
      n["verdict"] = resultName(r.kind);
      n["error_ms"] = r.timed ? json(r.errorMs) : json(nullptr);
      n["hand"] = handWord(r.hand);
      n["revised"] = r.revised;
      if (r.expectedNote >= 0) {
        const follow::ExpectedNote& e = score.notes[r.expectedNote];
        n["score_note"] = json{{"index", e.pieceNote}, {"pitch", e.pitch}, {"score_time_s", e.onsetSec}};
        n["finger"] = fingerOf(e.pieceNote);
      } else {
        n["score_note"] = nullptr;
        n["score_time_s"] = r.scoreSec;  // where the follower was
        n["finger"] = nullptr;
      }
    }
    playedJson.push_back(std::move(n));
  }
  if (!free) {
    // The latest judgement of each score note (a loop's later pass wins).
    std::size_t playedIndex = 0;
    for (const follow::MatchResult& r : results) {
      const bool isPlayed = r.kind != follow::MatchKind::Missed;
      if (r.expectedNote >= 0 && r.kind != follow::MatchKind::Extra) {
        byExpected[r.expectedNote] = {&r, isPlayed ? static_cast<int>(playedIndex) : -1};
      }
      if (isPlayed) ++playedIndex;
    }
  }
  std::vector<int> expectedOf(session.freePlay() ? 0 : piece.notes.size(), -1);
  for (std::size_t k = 0; k < score.notes.size(); ++k) {
    const int pn = score.notes[k].pieceNote;
    if (pn >= 0 && pn < static_cast<int>(expectedOf.size())) expectedOf[pn] = static_cast<int>(k);
  }
  json scoreJson = json::array();
  for (std::size_t i = 0; i < expectedOf.size(); ++i) {
    const Note& note = piece.notes[i];
    json n{{"index", i},
           {"pitch", note.pitch},
           {"name", spellPitch(note.pitch)},
           {"hand", handWord(note.hand)},
           {"score_time_s", note.onsetSec},
           {"finger", fingerOf(static_cast<int>(i))}};
    const int k = expectedOf[i];
    if (k < 0) {
      n["result"] = "not practised";  // the other hand's note, with one hand practised
      n["played_note"] = nullptr;
    } else if (const ScoreResult& sr = byExpected[k]; sr.r) {
      n["result"] = resultName(sr.r->kind);
      n["played_note"] = sr.playedIndex >= 0 ? json(sr.playedIndex) : json(nullptr);
      n["error_ms"] = sr.r->timed ? json(sr.r->errorMs) : json(nullptr);
    } else {
      n["result"] = "not reached";  // the take ended before the player came to it
      n["played_note"] = nullptr;
    }
    scoreJson.push_back(std::move(n));
  }
  return json{{"played_notes", std::move(playedJson)}, {"score_notes", std::move(scoreJson)}};
}

// One trace row: where the follower thinks the player is at perfSec, and the tempo of the piece's
// beat there.
void traceRow(std::string& out, const follow::Follower& f, double perfSec) {
  const follow::FollowState st = f.state(perfSec);
  const double beatSec = f.score().beatLengthAt(st.followerSec);
  const double bpm = beatSec > 0.0 && st.tempo > 0.0 ? 60.0 / (beatSec * st.tempo) : NAN;
  char line[96];
  std::snprintf(line, sizeof line, "%.6f,%.6f,%.3f\n", perfSec, st.followerSec, bpm);
  out += line;
}

}  // namespace

// --- options ------------------------------------------------------------------------------------
CLI::App* addFollowCommand(CLI::App& app, FollowArgs& a) {
  CLI::App* sub = app.add_subcommand(
      "follow", "Follow a player at a MIDI keyboard (or a MIDI file replayed as if played live) through "
                "a piece, with no window: a verdict and the planned finger for every note, the take "
                "recorded with its statistics");
  sub->add_option("--piece", a.piece, "The piece practised (MIDI, MusicXML or PIG file); without it, free play");
  sub->add_option("--input", a.input,
                  "MIDI input port: its number, its name or part of it; default the one used last "
                  "(JACK: our own port kenban:in is open as well, for a sender to connect to)");
  sub->add_option("--api", a.api, "MIDI system: default (ALSA, else JACK), alsa or jack");
  sub->add_option("--replay", a.replay, "Play this MIDI file into the session instead of a keyboard");
  sub->add_option("--speed", a.speed,
                  "With --replay: speed factor (2 = twice as fast); 0 = as fast as possible, timed as at "
                  "speed 1; default 1");
  sub->add_option("--from", a.fromSec, "With --replay: start this many seconds into the file; default 0");
  sub->add_option("--mode", a.mode,
                  "wait (the timeline waits for each chord), follow (it follows the player), play-along "
                  "(it runs at the set tempo) or free (no piece); default follow with a piece, else free");
  sub->add_option("--hands", a.hands, "Hands practised: both, right or left; default both");
  sub->add_option("--tempo", a.tempoPercent, "Tempo in percent of the score's; default 100");
  sub->add_option("--seconds", a.seconds, "End the take after this many seconds (0: no limit)");
  sub->add_option("--loop", a.loop, "A B: practise the score seconds from A to B in a loop")->expected(2);
  sub->add_option("--lead-in", a.leadInBeats, "A count-in of this many beats before the first note is due");
  sub->add_option("--sound", a.sound,
                  "Sound out to this MIDI port (a synthesiser, or the piano): the metronome (play-along, "
                  "and the count-in) and, with one hand practised, the other hand's part");
  sub->add_option("--strictness", a.strictness,
                  "Wait mode: when a chord counts as played: any (one right note), all (every note) or "
                  "one-wrong (all but one); default one-wrong");
  sub->add_option("--report", a.report,
                  "Write every played note (verdict, matched score note, finger) and every score note "
                  "(result, the played note that matched it) with the take's statistics, as JSON");
  sub->add_option("--trace", a.trace,
                  "Write perf_time_s,score_time_s,tempo_bpm for every event received: where the "
                  "follower thinks the player is in the score (CSV)");
  sub->add_flag("--quiet", a.quiet, "No line per note: the input's messages and the summary only");
  sub->add_flag("--json", a.json, "Print only the summary, as JSON");
  return sub;
}

// --- the loop -----------------------------------------------------------------------------------
int runFollow(const FollowArgs& a) {
  namespace fs = std::filesystem;
  const Checked c = check(a);
  const midi::UserDirs dirs = midi::userDirs();
  const fs::path takes = dirs.takes();
  std::string port = a.input;
  if (!c.replay && port.empty()) {
    const std::optional<std::string> last = midi::loadLastPort(dirs);
    if (!last) {
      throw InputError("no MIDI input: give --input PORT (or --replay FILE); no port is remembered in " +
                       midi::midiConfigFile(dirs).string());
    }
    port = *last;
  }
  const bool text = !a.json && !a.quiet;
  const bool virtualClock = c.replay && c.replayOptions.virtualClock;
  std::ostream& os = std::cout;
  json out;  // --json: everything in one document
  json messages = json::array();
  const auto say = [&](const std::string& line) {
    if (a.json) {
      messages.push_back(line);
    } else {
      os << "kenban follow: " << line << "\n" << std::flush;
    }
  };

  // Takes that a killed process left behind become MIDI files first.
  const midi::RecoveryReport recovery = midi::recoverTakes(takes);
  json recovered = json::array();
  for (const midi::RecoveredTake& r : recovery.recovered) {
    recovered.push_back(json{{"journal", r.journal.string()}, {"midi", r.midi.string()}, {"events", r.events}});
  }
  for (const std::string& line : recovery.lines()) say(line);

  // The session.
  session::SessionSettings settings;
  settings.follow.mode = c.mode;
  settings.follow.hands = c.hands;
  settings.follow.tempoPercent = a.tempoPercent;
  settings.follow.loop = c.loop;
  settings.follow.leadInBeats = a.leadInBeats;
  settings.follow.strictness = c.strictness;
  // The console shows no motion; planning it would only cost time on this thread.
  settings.planMotion = false;
  const HandModel hand = loadHand("");
  const Keyboard keyboard = loadKeyboard("");
  std::optional<Piece> piece;
  if (c.piece) piece = c.piece->piece;
  session::Session session(piece, settings, keyboard, hand);

  StopSignals signals;  // before the MIDI threads start, so that they inherit it
  midi::EventRing ring(1 << 14);
  // Sound out, opened before the take's files so that a port that is not there writes nothing.
  Sounder sounder;
  if (!a.sound.empty()) {
    if (midi::Status s = sounder.open(a.sound, c.api); !s) throw InputError("--sound " + a.sound + ": " + s.message());
    say("sound out to " + a.sound);
  }
  std::unique_ptr<midi::ReplaySource> replay;
  std::unique_ptr<midi::LiveInput> live;
  const std::int64_t wallStartNs = midi::LiveInput::nowNs();
  const std::int64_t startNs = wallStartNs + 20'000'000;  // a moment to get going
  if (c.replay) {
    replay = std::make_unique<midi::ReplaySource>(ring);
    if (midi::Status s = replay->start(*c.replay, c.replayOptions, startNs); !s) throw InputError("--replay " + a.replay + ": " + s.message());
    say("replaying " + a.replay +
        (virtualClock ? " as fast as possible (timed as at speed " + num("%g", c.replayOptions.speed) + ")"
         : c.replayOptions.speed != 1.0 ? " at speed " + num("%g", c.replayOptions.speed)
                                        : "") +
        (c.replayLeftOut > 0 ? "; its accompaniment (" + std::to_string(c.replayLeftOut) + " notes) left out" : ""));
  } else {
    midi::LiveInputConfig cfg;
    cfg.api = c.api;
    cfg.source = port;
    // JACK: our port is there from the start, so that a sender or a patchbay can connect to it
    // before (and whether or not) the source named appears.
    cfg.listen = c.api == midi::MidiApi::Jack;
    live = std::make_unique<midi::LiveInput>(ring, cfg);
    if (midi::Status s = live->start(midi::LiveInput::nowNs()); !s) throw InputError(s.message());
    if (live->state() == midi::InputState::Waiting) say("waiting for MIDI input " + port);
  }
  midi::TakeJournal journal;
  if (midi::Status s = journal.open(takes, startNs); !s) {
    throw InputError("cannot record the take in " + takes.string() + ": " + s.message());
  }
  session.start(startNs);
  say(std::string(follow::followModeName(session.settings().follow.mode)) +
      (c.piece ? ", " + c.piece->name + ", " + follow::handsToPlayName(c.hands) + " hands" : "") +
      "; the take is journaled to " + journal.journalPath().string());

  std::vector<midi::MidiEvent> batch(512);
  std::vector<PlayedStamp> stamps;
  std::string trace;
  if (c.trace) trace = "perf_time_s,score_time_s,tempo_bpm\n";
  json inputEvents = json::array();
  std::size_t events = 0;
  bool journalFailed = false;
  bool timeUp = false;
  std::int64_t sessionNowNs = startNs;  // the session's clock: steady, or the events' on a virtual clock
  const std::int64_t limitNs = a.seconds > 0.0 ? static_cast<std::int64_t>(a.seconds * 1e9) : 0;
  std::string ended;
  const auto drain = [&](std::int64_t now) {
    for (;;) {
      std::size_t n = ring.popInto(batch);
      if (n == 0) break;
      if (virtualClock && limitNs > 0) {
        // The take ends at --seconds of its own time: what the replay would have played later is
        // not part of it.
        for (std::size_t i = 0; i < n; ++i) {
          if (batch[i].timeNs - startNs >= limitNs) {
            n = i;
            timeUp = true;
            break;
          }
        }
      }
      if (midi::Status s = journal.append(std::span(batch).first(n), now); !s && !journalFailed) {
        journalFailed = true;
        std::cerr << "kenban follow: the take's journal: " << s.message() << "\n";
      }
      events += n;
      for (std::size_t i = 0; i < n; ++i) {
        const midi::MidiEvent& e = batch[i];
        if (virtualClock) {
          // Time passes up to the event, as it does between events on the clock.
          sessionNowNs = std::max(sessionNowNs, e.timeNs);
          session.tick(e.timeNs);
        }
        const int before = session.playedNotes();
        session.feed(session::SessionInput{e.timeNs, e.bytes[0], e.size > 1 ? e.bytes[1] : std::uint8_t{0},
                                           e.size > 2 ? e.bytes[2] : std::uint8_t{0}});
        if (session.playedNotes() != before) stamps.push_back({e.timeNs, midi::LiveInput::nowNs()});
        if (c.trace) traceRow(trace, session.follower(), session.secondsAt(e.timeNs));
      }
      // On a virtual clock the ring is never empty for long: one batch per round, so that the
      // loop still prints, syncs the journal and looks for signals as it goes.
      if (timeUp || virtualClock) break;
    }
  };
  const auto printReports = [&] {
    for (const session::NoteReport& r : session.takeReports()) {
      if (text) os << reportLine(r) << "\n";
    }
    if (text) os << std::flush;
  };
  std::optional<std::int64_t> lostNs;
  for (;;) {
    const std::int64_t now = midi::LiveInput::nowNs();
    if (!virtualClock) sessionNowNs = now;
    drain(now);
    if (midi::Status s = journal.poll(now); !s && !journalFailed) {
      journalFailed = true;
      std::cerr << "kenban follow: the take's journal: " << s.message() << "\n";
    }
    if (live) {
      for (const midi::InputEvent& e : live->poll(now)) {
        // Each connection change with its time in the take (performance seconds).
        // (A connection made while the take was being set up counts as at its start.)
        const double atSec = session.secondsAt(e.timeNs);
        std::string line = num("%.3f s: ", std::max(0.0, atSec)) + e.message;
        if (e.kind == midi::InputEvent::Kind::Disconnected) lostNs = e.timeNs;
        if (e.kind == midi::InputEvent::Kind::Reconnected && lostNs) {
          line += num(" (%.3f s after it was lost)", static_cast<double>(e.timeNs - *lostNs) * 1e-9);
        }
        say(line);
        const char* kind = e.kind == midi::InputEvent::Kind::Connected      ? "connected"
                           : e.kind == midi::InputEvent::Kind::Reconnected  ? "reconnected"
                           : e.kind == midi::InputEvent::Kind::Disconnected ? "disconnected"
                                                                           : "error";
        inputEvents.push_back(json{{"kind", kind}, {"port", e.port}, {"time_s", atSec}, {"steady_ns", e.timeNs},
                                   {"message", e.message}});
        if (e.kind == midi::InputEvent::Kind::Connected || e.kind == midi::InputEvent::Kind::Reconnected) {
          if (midi::Status s = midi::saveLastPort(dirs, midi::stablePortName(e.port)); !s) {
            say("could not remember the port: " + s.message());
          }
        }
      }
    }
    session.tick(sessionNowNs);
    sounder.update(session, session.secondsAt(sessionNowNs));
    printReports();
    if (timeUp) {
      ended = "time up";
      break;
    }
    if (replay && replay->finished() && ring.sizeApprox() == 0) {
      ended = "replay finished";
      break;
    }
    if (!virtualClock && limitNs > 0 && now - startNs >= limitNs) {
      ended = "time up";
      break;
    }
    // No waiting while there are events (only a look for a stop signal); on a virtual clock only
    // a short one while the replay thread catches up.
    const long waitNs = ring.sizeApprox() > 0 ? 0 : virtualClock ? 100'000 : 2'000'000;
    if (!signals.sleep(waitNs)) {
      ended = "stopped by a signal";
      break;
    }
  }
  if (replay) replay->stop();
  if (live) live->stop();
  sounder.stop();
  if (!a.sound.empty()) {
    say("sound: " + std::to_string(sounder.clicksSent()) + " clicks, " + std::to_string(sounder.notesSent()) +
        " notes of the other hand");
  }
  const std::int64_t wallEndNs = midi::LiveInput::nowNs();
  while (!timeUp && ring.sizeApprox() > 0) drain(wallEndNs);
  const std::int64_t endNs = virtualClock ? sessionNowNs : wallEndNs;
  session.finish(endNs);
  printReports();
  const double durationSec = session.secondsAt(endNs);
  const double wallSec = static_cast<double>(wallEndNs - wallStartNs) * 1e-9;

  // The take and its statistics, side by side.
  // What the input dropped or lost, counted, never silent.
  json inputCounts{{"ring_overflow", ring.overflowCount()}};
  if (live) {
    const midi::LiveInputStats ls = live->stats();
    inputCounts["malformed"] = ls.malformed;
    inputCounts["clock"] = ls.clock;
    inputCounts["active_sensing"] = ls.activeSensing;
    inputCounts["sysex_cut"] = ls.truncated;
  }
  TakeInfo info;
  if (c.piece) {
    std::error_code ec;
    info.piece = fs::weakly_canonical(fs::absolute(a.piece), ec);
    if (ec) info.piece = fs::absolute(a.piece);
  }
  info.hands = c.hands;
  info.setTempoPercent = a.tempoPercent;
  info.durationSec = durationSec;
  info.wallSec = wallSec;
  info.events = events;
  info.ended = ended;
  info.inputCounts = inputCounts;
  Result<TakeFiles> saved = saveTake(journal, session, info);
  if (!saved) {
    std::cerr << "kenban follow: the take could not be written (its journal stays, to be recovered at the "
                 "next start): " << saved.error().toString() << "\n";
    return kExitInternal;
  }
  const fs::path midiPathValue = saved.value().midi;
  const fs::path statsPath = saved.value().stats;
  const json& statsJson = saved.value().statsJson;
  const follow::TakeStats stats = session.stats();
  const double tempoPct = medianTempoPercent(stats.tempoCurve);

  // The report and the trace (checked before the take began).
  if (c.report) {
    json report = reportJson(session, stamps);
    report["kenban_follow_report"] = 1;
    report["piece"] = statsJson["piece"];
    report["mode"] = statsJson["mode"];
    report["hands"] = statsJson["hands"];
    report["input"] = c.replay ? json{{"replay", a.replay},
                                      {"speed", virtualClock ? 0.0 : c.replayOptions.speed},
                                      {"virtual_clock", virtualClock}}
                               : json{{"port", port}, {"api", midi::midiApiName(live ? live->api() : c.api)}};
    report["input_events"] = inputEvents;
    report["start_steady_ns"] = startNs;  // performance time 0
    report["ended"] = ended;
    report["duration_s"] = durationSec;
    report["wall_s"] = wallSec;
    report["events"] = events;
    report["take"] = midiPathValue.string();
    report["stats"] = statsJson;
    writeFileAtomic(*c.report, report.dump(1) + "\n");
  }
  if (c.trace) writeFileAtomic(*c.trace, trace);

  // The summary.
  const follow::AccuracyCounts& all = stats.overall.counts;
  const follow::TimingHistogram& tm = stats.overall.timing;
  if (a.json) {
    out["ended"] = ended;
    out["duration_s"] = durationSec;
    out["wall_s"] = wallSec;
    out["events"] = events;
    out["notes_played"] = session.playedNotes();
    out["mode"] = statsJson["mode"];
    out["hands"] = statsJson["hands"];
    out["piece"] = statsJson["piece"];
    out["recovered"] = recovered;
    out["recovery_problems"] = recovery.problems;
    out["messages"] = messages;
    out["accuracy"] = json{{"overall", countsJson(all)},
                           {"right", countsJson(stats.right.counts)},
                           {"left", countsJson(stats.left.counts)}};
    out["timing"] = json{{"n", tm.n}, {"median_ms", number(tm.medianMs)}, {"mean_ms", number(tm.meanMs)},
                         {"mean_abs_ms", number(tm.meanAbsMs)}};
    out["tempo_percent"] = number(tempoPct);
    out["reanchors"] = session.reanchorCount();
    out["input_counts"] = inputCounts;
    out["take"] = midiPathValue.string();
    out["stats"] = statsPath.string();
    out["report"] = c.report ? json(c.report->string()) : json(nullptr);
    out["trace"] = c.trace ? json(c.trace->string()) : json(nullptr);
    os << out.dump(2) << "\n";
    return kExitOk;
  }
  os << "kenban follow: take ended (" << ended << ") after " << num("%.1f", durationSec) << " s: " << events
     << " events, " << session.playedNotes() << " notes played";
  if (virtualClock) os << " (replayed in " << num("%.2f", wallSec) << " s)";
  os << "\n";
  os << "  input: " << inputCounts["ring_overflow"].get<std::uint64_t>() << " lost to a full queue";
  if (live) {
    os << "; dropped and counted: " << inputCounts["malformed"].get<std::uint64_t>() << " malformed, "
       << inputCounts["clock"].get<std::uint64_t>() << " clock, " << inputCounts["active_sensing"].get<std::uint64_t>()
       << " active sensing; " << inputCounts["sysex_cut"].get<std::uint64_t>() << " SysEx cut short";
  }
  os << "\n";
  if (!session.freePlay()) {
    os << "  accuracy: " << pct(all.accuracy()) << " right notes (" << all.pitchCorrect() << " of " << all.judged()
       << " judged: " << all.correct << " on time, " << all.early << " early, " << all.late << " late, "
       << all.wrongPitch << " wrong, " << all.missed << " missed; " << all.extra << " extra)\n";
    os << "    right hand " << pct(stats.right.counts.accuracy()) << " (" << stats.right.counts.pitchCorrect() << " of "
       << stats.right.counts.judged() << "), left hand " << pct(stats.left.counts.accuracy()) << " ("
       << stats.left.counts.pitchCorrect() << " of " << stats.left.counts.judged() << ")\n";
    if (tm.n > 0) {
      os << "  timing: median " << num("%+.0f", tm.medianMs) << " ms, mean " << num("%+.0f", tm.meanMs)
         << " ms, mean absolute error " << num("%.0f", tm.meanAbsMs) << " ms (" << tm.n << " timed notes)\n";
    }
    if (std::isfinite(tempoPct)) os << "  tempo: " << num("%.0f", tempoPct) << " % of the score's (median)\n";
    if (session.reanchorCount() > 0) {
      os << "  fingering re-planned from where the hand was " << session.reanchorCount() << " times\n";
    }
  }
  os << "  take: " << midiPathValue.string() << "\n";
  os << "  statistics: " << statsPath.string() << "\n";
  if (c.report) os << "  report: " << c.report->string() << "\n";
  if (c.trace) os << "  trace: " << c.trace->string() << "\n";
  return kExitOk;
}

}  // namespace kenban::app
