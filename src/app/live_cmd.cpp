// `kenban live` (see live_cmd.h). Sections: options, checking the arguments, the take's files,
// printing, the loop.
//
// The loop runs on the main thread: it drains the event ring (journaling every event first), feeds
// the session, polls the input for connection changes and prints what the session says. Between
// rounds it waits 2 ms in sigtimedwait with INT, TERM and HUP blocked, so a signal ends the take
// at once, with no handler and no global flag.
#include "app/live_cmd.h"

#include <signal.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/common.h"
#include "app/take_stats_json.h"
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

std::string num(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Blocks the stop signals for this thread (and the MIDI threads started after it); restores the
// old mask when it goes.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~StopSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Waits up to `ns`; false when a stop signal came.
  bool sleep(long ns) {
    timespec ts{0, ns};
    return sigtimedwait(&set_, nullptr, &ts) <= 0;
  }

 private:
  sigset_t set_{};
  sigset_t old_{};
};

// --- checking the arguments ---------------------------------------------------------------------
struct Checked {
  midi::MidiApi api = midi::MidiApi::Default;
  follow::FollowMode mode = follow::FollowMode::Follow;
  follow::HandsToPlay hands = follow::HandsToPlay::Both;
  std::optional<LoadedPiece> piece;
  std::optional<midi::SmfFile> replay;
  midi::ReplayOptions replayOptions;
};

Checked check(const LiveArgs& a) {
  Checked c;
  const std::optional<midi::MidiApi> api = midi::parseMidiApi(a.api);
  if (!api) throw InputError("--api " + a.api + ": must be default, alsa or jack");
  c.api = *api;
  if (a.quiet && a.json) throw InputError("--quiet and --json: give one of them");
  if (!a.replay.empty() && !a.port.empty()) throw InputError("--replay and --port: give one input, not both");
  if (a.replay.empty() && (a.speed || a.fromSec)) throw InputError("--speed and --from need --replay FILE");
  const double speed = a.speed.value_or(1.0), fromSec = a.fromSec.value_or(0.0);
  if (!(std::isfinite(speed) && speed > 0.0 && speed <= 1000.0)) {
    throw InputError("--speed " + num("%g", speed) + ": must be above 0 and at most 1000");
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
  if (!a.piece.empty()) c.piece = loadPiece(std::filesystem::path(a.piece), false);
  if (!a.replay.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(a.replay, ec)) throw InputError("--replay " + a.replay + ": no such file");
    Result<midi::SmfFile> f = midi::readSmfFile(a.replay, midi::SmfMode::Lenient);
    if (!f) throw InputError("--replay " + f.error().toString());
    c.replay = std::move(f.value());
    c.replayOptions.speed = speed;
    c.replayOptions.fromSec = fromSec;
    if (midi::Status s = midi::checkReplayOptions(c.replayOptions); !s) throw InputError(s.message());
  }
  return c;
}

// --- the take's files ---------------------------------------------------------------------------
std::string localDate(std::time_t t) {
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

double medianTempoPercent(const std::vector<follow::TempoPoint>& curve) {
  std::vector<double> v;
  for (const follow::TempoPoint& p : curve) {
    if (p.tempo > 0.0) v.push_back(100.0 / p.tempo);
  }
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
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

}  // namespace

// --- options ------------------------------------------------------------------------------------
CLI::App* addLiveCommand(CLI::App& app, LiveArgs& a) {
  CLI::App* sub = app.add_subcommand(
      "live", "Follow a player at a MIDI keyboard (or a MIDI file replayed as if played live) through "
              "a piece: a verdict and the planned finger for every note, the take recorded with its "
              "statistics");
  sub->add_option("--piece", a.piece, "The piece practised (MIDI or PIG file); without it, free play");
  sub->add_option("--port", a.port,
                  "MIDI input port: its number, its name or part of it; default the one used last");
  sub->add_option("--api", a.api, "MIDI system: default (ALSA, else JACK), alsa or jack");
  sub->add_option("--replay", a.replay, "Play this MIDI file into the session instead of a keyboard");
  sub->add_option("--speed", a.speed, "With --replay: speed factor (2 = twice as fast); default 1");
  sub->add_option("--from", a.fromSec, "With --replay: start this many seconds into the file; default 0");
  sub->add_option("--mode", a.mode,
                  "wait (the timeline waits for each chord), follow (it follows the player), play-along "
                  "(it runs at the set tempo) or free (no piece); default follow with a piece, else free");
  sub->add_option("--hands", a.hands, "Hands practised: both, right or left; default both");
  sub->add_option("--tempo", a.tempoPercent, "Tempo in percent of the score's; default 100");
  sub->add_option("--seconds", a.seconds, "End the take after this many seconds (0: no limit)");
  sub->add_flag("--quiet", a.quiet, "No line per note: the input's messages and the summary only");
  sub->add_flag("--json", a.json, "Print only the summary, as JSON");
  return sub;
}

// --- the loop -----------------------------------------------------------------------------------
int runLive(const LiveArgs& a) {
  namespace fs = std::filesystem;
  const Checked c = check(a);
  const midi::UserDirs dirs = midi::userDirs();
  const fs::path takes = dirs.takes();
  std::string port = a.port;
  if (!c.replay && port.empty()) {
    const std::optional<std::string> last = midi::loadLastPort(dirs);
    if (!last) {
      throw InputError("no MIDI input: give --port NAME (or --replay FILE); no port is remembered in " +
                       midi::midiConfigFile(dirs).string());
    }
    port = *last;
  }
  const bool text = !a.json && !a.quiet;
  std::ostream& os = std::cout;
  json out;  // --json: everything in one document
  json messages = json::array();
  const auto say = [&](const std::string& line) {
    if (a.json) {
      messages.push_back(line);
    } else {
      os << "kenban live: " << line << "\n" << std::flush;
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
  // The console shows no motion; planning it would only cost time on this thread.
  settings.planMotion = false;
  const HandModel hand = loadHand("");
  const Keyboard keyboard = loadKeyboard("");
  std::optional<Piece> piece;
  if (c.piece) piece = c.piece->piece;
  session::Session session(piece, settings, keyboard, hand);

  StopSignals signals;  // before the MIDI threads start, so that they inherit it
  midi::EventRing ring(1 << 14);
  std::unique_ptr<midi::ReplaySource> replay;
  std::unique_ptr<midi::LiveInput> live;
  const std::int64_t startNs = midi::LiveInput::nowNs() + 20'000'000;  // a moment to get going
  if (c.replay) {
    replay = std::make_unique<midi::ReplaySource>(ring);
    if (midi::Status s = replay->start(*c.replay, c.replayOptions, startNs); !s) throw InputError("--replay " + a.replay + ": " + s.message());
    say("replaying " + a.replay + (c.replayOptions.speed != 1.0 ? " at speed " + num("%g", c.replayOptions.speed) : ""));
  } else {
    midi::LiveInputConfig cfg;
    cfg.api = c.api;
    cfg.source = port;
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
  std::size_t events = 0;
  bool journalFailed = false;
  std::string ended;
  const auto drain = [&](std::int64_t now) {
    for (;;) {
      const std::size_t n = ring.popInto(batch);
      if (n == 0) break;
      if (midi::Status s = journal.append(std::span(batch).first(n), now); !s && !journalFailed) {
        journalFailed = true;
        std::cerr << "kenban live: the take's journal: " << s.message() << "\n";
      }
      events += n;
      for (std::size_t i = 0; i < n; ++i) {
        const midi::MidiEvent& e = batch[i];
        session.feed(session::SessionInput{e.timeNs, e.bytes[0], e.size > 1 ? e.bytes[1] : std::uint8_t{0},
                                           e.size > 2 ? e.bytes[2] : std::uint8_t{0}});
      }
    }
  };
  const auto printReports = [&] {
    for (const session::NoteReport& r : session.takeReports()) {
      if (text) os << reportLine(r) << "\n";
    }
    if (text) os << std::flush;
  };
  for (;;) {
    const std::int64_t now = midi::LiveInput::nowNs();
    drain(now);
    if (midi::Status s = journal.poll(now); !s && !journalFailed) {
      journalFailed = true;
      std::cerr << "kenban live: the take's journal: " << s.message() << "\n";
    }
    if (live) {
      for (const midi::InputEvent& e : live->poll(now)) {
        say(e.message);
        if (e.kind == midi::InputEvent::Kind::Connected || e.kind == midi::InputEvent::Kind::Reconnected) {
          if (midi::Status s = midi::saveLastPort(dirs, midi::stablePortName(e.port)); !s) {
            say("could not remember the port: " + s.message());
          }
        }
      }
    }
    session.tick(now);
    printReports();
    if (replay && replay->finished() && ring.sizeApprox() == 0) {
      ended = "replay finished";
      break;
    }
    if (a.seconds > 0.0 && now - startNs >= static_cast<std::int64_t>(a.seconds * 1e9)) {
      ended = "time up";
      break;
    }
    if (!signals.sleep(2'000'000)) {
      ended = "stopped by a signal";
      break;
    }
  }
  if (replay) replay->stop();
  if (live) live->stop();
  const std::int64_t endNs = midi::LiveInput::nowNs();
  drain(endNs);
  session.finish(endNs);
  printReports();
  const double durationSec = session.secondsAt(endNs);

  // The take and its statistics, side by side.
  Result<fs::path> midiPath = journal.finish();
  if (!midiPath) {
    std::cerr << "kenban live: the take could not be written (its journal stays, to be recovered at the "
                 "next start): " << midiPath.error().toString() << "\n";
    return kExitInternal;
  }
  const follow::TakeStats stats = session.stats();
  const double tempoPct = medianTempoPercent(stats.tempoCurve);
  json statsJson = takeStatsJson(stats);
  fs::path piecePath;
  if (c.piece) {
    std::error_code ec;
    piecePath = fs::weakly_canonical(fs::absolute(a.piece), ec);
    if (ec) piecePath = fs::absolute(a.piece);
  }
  statsJson["kenban_take"] = 1;
  statsJson["date"] = localDate(std::time(nullptr) - static_cast<std::time_t>(durationSec));
  statsJson["piece"] = c.piece ? json(piecePath.string()) : json(nullptr);
  statsJson["mode"] = follow::followModeName(session.settings().follow.mode);
  statsJson["hands"] = follow::handsToPlayName(c.hands);
  statsJson["set_tempo_percent"] = a.tempoPercent;
  statsJson["tempo_percent"] = number(tempoPct);
  statsJson["take"] = midiPath.value().filename().string();
  statsJson["events"] = events;
  statsJson["notes_played"] = session.playedNotes();
  statsJson["duration_s"] = durationSec;
  statsJson["reanchors"] = session.reanchorCount();
  statsJson["ended"] = ended;
  fs::path statsPath = midiPath.value();
  statsPath.replace_extension(".json");
  writeFileAtomic(statsPath, statsJson.dump(1) + "\n");

  // The summary.
  const follow::AccuracyCounts& all = stats.overall.counts;
  const follow::TimingHistogram& tm = stats.overall.timing;
  if (a.json) {
    out["ended"] = ended;
    out["duration_s"] = durationSec;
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
    out["take"] = midiPath.value().string();
    out["stats"] = statsPath.string();
    os << out.dump(2) << "\n";
    return kExitOk;
  }
  os << "kenban live: take ended (" << ended << ") after " << num("%.1f", durationSec) << " s: " << events
     << " events, " << session.playedNotes() << " notes played\n";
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
  os << "  take: " << midiPath.value().string() << "\n";
  os << "  statistics: " << statsPath.string() << "\n";
  return kExitOk;
}

}  // namespace kenban::app
