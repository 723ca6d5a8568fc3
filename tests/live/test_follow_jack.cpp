// `kenban follow` with real parts over JACK (a private jackd, 64-frame period): `kenban send` plays a
// corpus performance into `kenban follow --input kenban-send --api jack` (the sender connects to
// follow's own port kenban:in, so that no note is lost while follow looks for the sender's port).
//  - Every note arrives and is judged as the same file replayed with --speed 0.
//  - A sender stopped mid-take and started again for the rest (--from): follow reconnects within
//    2 s, says so with the time, and the take holds every note both senders sent.
//  - follow killed (SIGKILL) mid-take: the next start recovers a take holding every event sent up
//    to 100 ms before the kill.
//  - Latency from `kenban send`'s hand-over to RtMidi (its --log) to follow's verdict (its
//    --report), both on the steady clock of this machine.
// Skipped without jackd or the corpus. And the replay's virtual clock (--speed 0) on its own: every
// event stamped with its due time, none lost to a full ring. Sections: helpers, the virtual clock,
// the JACK tests.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "jack_server.h"
#include "live_test_util.h"
#include "midi_io/live_input.h"
#include "midi_io/replay.h"
#include "midi_io/smf.h"
#include "music/hand_split.h"
#include "test_support.h"

namespace kenban::midi {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

// --- helpers -------------------------------------------------------------------------------------
const char* kBach = "performances/asap/Bach/Prelude/bwv_846";

std::string kenbanExe() { return (test::binaryDir() / "kenban").string(); }

// The first `seconds` of a MIDI file (notes still sounding then are released by the player).
void writeFirstSeconds(const fs::path& in, const fs::path& out, double seconds) {
  Result<SmfFile> f = readSmfFile(in, SmfMode::Lenient);
  ASSERT_TRUE(f) << f.error().toString();
  SmfFile cut = f.value();
  for (SmfTrack& t : cut.tracks) {
    std::erase_if(t.events, [&](const SmfEvent& e) { return e.timeSec > seconds; });
  }
  const std::vector<std::uint8_t> bytes = writeSmf(cut);
  std::ofstream(out, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// One row of `kenban send --log`.
struct Sent {
  std::int64_t steadyNs = 0;
  double fileSec = 0.0;
  std::vector<int> bytes;
  bool noteOn() const { return bytes.size() == 3 && (bytes[0] & 0xF0) == 0x90 && bytes[2] > 0; }
};

std::vector<Sent> readSendLog(const fs::path& path) {
  std::vector<Sent> out;
  std::istringstream in(test::readText(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    Sent s;
    long long ns = 0;
    int used = 0;
    if (std::sscanf(line.c_str(), "%lld,%lf,%n", &ns, &s.fileSec, &used) < 2) continue;
    s.steadyNs = ns;
    std::istringstream hex(line.substr(static_cast<std::size_t>(used)));
    std::string b;
    while (hex >> b) s.bytes.push_back(std::stoi(b, nullptr, 16));
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Sent> noteOns(const std::vector<Sent>& log) {
  std::vector<Sent> out;
  for (const Sent& s : log) {
    if (s.noteOn()) out.push_back(s);
  }
  return out;
}

// Pitch -> count of note-ons.
std::map<int, int> pitchCounts(const std::vector<Sent>& ons) {
  std::map<int, int> m;
  for (const Sent& s : ons) ++m[s.bytes[1]];
  return m;
}

std::map<int, int> pitchCounts(const Piece& p) {
  std::map<int, int> m;
  for (const Note& n : p.notes) ++m[n.pitch];
  return m;
}

Piece readTake(const fs::path& path) {
  Result<SmfFile> f = readSmfFile(path, SmfMode::Strict);
  EXPECT_TRUE(f) << f.error().toString();
  return f ? smfToPiece(f.value()) : Piece{};
}

// Per played note: "pitch verdict score-note".
std::vector<std::string> verdicts(const json& report) {
  std::vector<std::string> v;
  for (const json& n : report["played_notes"]) {
    v.push_back(std::to_string(n["pitch"].get<int>()) + " " + n["verdict"].get<std::string>() + " " +
                (n["score_note"].is_null() ? std::string("-") : std::to_string(n["score_note"]["index"].get<int>())));
  }
  return v;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

bool waitFor(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

class FollowJack : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::JackServer::installed()) GTEST_SKIP() << test::JackServer::notInstalledMessage();
    auto corpus = test::corpusDir();
    if (!corpus) GTEST_SKIP() << test::corpusMissingMessage();
    bach_ = *corpus / kBach;
    std::string error;
    ASSERT_TRUE(server_.start(error)) << error;
    dir_ = test::freshTempDir("follow-jack");
  }
  void TearDown() override {
    server_.stop();
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

  // kenban with its data and config folders in dir_.
  std::vector<std::string> kenban(std::vector<std::string> args) const {
    std::vector<std::string> argv = {"env", "XDG_DATA_HOME=" + (dir_ / "data").string(),
                                     "XDG_CONFIG_HOME=" + (dir_ / "config").string(), kenbanExe()};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  std::vector<std::string> followArgs(const fs::path& report) const {
    return kenban({"follow", "--piece", (bach_ / "midi_score.mid").string(), "--input", "kenban-send", "--api",
                   "jack", "--quiet", "--report", report.string()});
  }
  // Starts follow and waits until its own port is there for the sender to connect to.
  void startFollow(test::ChildProcess& follow, const fs::path& report, const std::string& outName) {
    ASSERT_TRUE(follow.start(followArgs(report), dir_ / outName));
    const bool up = waitFor(
        [&] {
          const std::vector<std::string> ports = server_.ports();
          return std::find(ports.begin(), ports.end(), "kenban:in") != ports.end();
        },
        5s);
    ASSERT_TRUE(up) << follow.output();
  }
  std::vector<std::string> sendArgs(const fs::path& file, const std::string& speed, const fs::path& log,
                                    const std::string& from = "0") const {
    return kenban({"send", file.string(), "--port", "kenban:in", "--api", "jack", "--speed", speed, "--from", from,
                   "--log", log.string()});
  }
  fs::path takes() const { return dir_ / "data" / "kenban" / "takes"; }

  test::JackServer server_;
  fs::path dir_, bach_;
};

// --- the virtual clock ---------------------------------------------------------------------------
// A small ring and a slow consumer: the source waits for room instead of dropping, stamps each event
// with its due time (as a timed replay at that speed would, to the nanosecond of the schedule) and
// takes far less than the file's time.
TEST(ReplayVirtualClock, StampsEveryEventWithItsDueTimeAndLosesNone) {
  const fs::path dir = test::freshTempDir("replay-virtual");
  const std::vector<test::FileMessage> msgs = test::writeGeneratedSmf(dir / "gen.mid", 400);
  Result<SmfFile> f = readSmfFile(dir / "gen.mid", SmfMode::Strict);
  ASSERT_TRUE(f) << f.error().toString();
  ReplayOptions options;
  options.speed = 2.0;
  options.virtualClock = true;
  const std::vector<TimedMessage> schedule = buildReplaySchedule(f.value(), options);
  EventRing ring(64);
  ReplaySource source(ring);
  const std::int64_t startNs = 1'000'000'000'000;  // any origin: nothing waits for it
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(source.start(f.value(), options, startNs));
  EXPECT_TRUE(source.virtualClock());
  std::vector<MidiEvent> got;
  MidiEvent e;
  while (!source.finished() || ring.sizeApprox() > 0) {
    if (ring.tryPop(e)) {
      got.push_back(e);
      if (got.size() % 50 == 0) std::this_thread::sleep_for(1ms);  // a consumer slower than the source
    }
  }
  const double wallSec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(got.size(), schedule.size());
  EXPECT_EQ(ring.overflowCount(), 0u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].timeNs, startNs + schedule[i].offsetNs) << "event " << i;
    EXPECT_EQ(got[i].bytes[0] & 0xF0, schedule[i].bytes[0] & 0xF0) << "event " << i;
  }
  const double fileSec = msgs.back().timeSec / options.speed;
  std::printf("[ measured ] virtual clock: %zu events (%.1f s at speed 2) through a 64-slot ring in %.3f s\n",
              got.size(), fileSec, wallSec);
  EXPECT_LT(wallSec, 0.5 * fileSec);
  // A stop while the source waits for room returns at once.
  ASSERT_TRUE(source.start(f.value(), options, startNs));
  std::this_thread::sleep_for(20ms);  // the ring is full by now
  const auto s0 = std::chrono::steady_clock::now();
  source.stop();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count(), 0.05);
  EXPECT_TRUE(source.finished());
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// --- every note arrives and is judged as in a replay ---------------------------------------------
TEST_F(FollowJack, APerformanceSentToFollowIsJudgedAsItsReplay) {
  const fs::path perf = dir_ / "first40.mid";  // 40 s of the performance: 10 s at speed 4
  writeFirstSeconds(bach_ / "Shi05M.mid", perf, 40.0);
  test::ChildProcess follow;
  startFollow(follow, dir_ / "live.json", "follow.out");
  const test::CommandResult send = test::runCommand(sendArgs(perf, "4", dir_ / "send.csv"), 30s);
  ASSERT_EQ(send.status, 0) << send.output;
  std::this_thread::sleep_for(300ms);
  follow.signal(SIGINT);
  ASSERT_EQ(follow.wait(10s), 0) << follow.output();
  EXPECT_NE(follow.output().find("MIDI input kenban-send:out connected"), std::string::npos) << follow.output();
  EXPECT_NE(follow.output().find("take ended (stopped by a signal)"), std::string::npos) << follow.output();

  const test::CommandResult replay = test::runCommand(
      kenban({"follow", "--piece", (bach_ / "midi_score.mid").string(), "--replay", perf.string(), "--speed", "0",
              "--quiet", "--report", (dir_ / "replay.json").string()}),
      30s);
  ASSERT_EQ(replay.status, 0) << replay.output;
  const json live = json::parse(test::readText(dir_ / "live.json"));
  const json ref = json::parse(test::readText(dir_ / "replay.json"));
  const std::vector<Sent> sent = noteOns(readSendLog(dir_ / "send.csv"));
  const std::vector<std::string> v = verdicts(live), r = verdicts(ref);
  EXPECT_EQ(v.size(), sent.size()) << "every note sent arrived";
  ASSERT_EQ(v.size(), r.size()) << "as many notes as in the replay";
  std::size_t same = 0;
  std::string differences;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i] == r[i]) {
      ++same;
    } else {
      const json& a = live["played_notes"][i];
      const json& b = ref["played_notes"][i];
      differences += "  note " + std::to_string(i) + " (" + a["name"].get<std::string>() + "): JACK " + v[i] + " " +
                     a["error_ms"].dump() + " ms, replay " + r[i] + " " + b["error_ms"].dump() + " ms\n";
    }
  }
  const double agreement = static_cast<double>(same) / static_cast<double>(v.size());
  std::printf("[ measured ] kenban send --speed 4 -> JACK -> kenban follow: %zu of %zu notes sent arrived, %zu of %zu "
              "verdicts as in the --replay --speed 0 run (%.1f %%)\n%s",
              v.size(), sent.size(), same, v.size(), 100.0 * agreement, differences.c_str());
  EXPECT_GE(agreement, 0.99) << differences;
  EXPECT_GT(v.size(), 150u);
}

// --- the sender goes and comes back --------------------------------------------------------------
TEST_F(FollowJack, ASenderStartedAgainIsReconnectedAndTheTakeIsComplete) {
  const fs::path perf = dir_ / "first40.mid";
  writeFirstSeconds(bach_ / "Shi05M.mid", perf, 40.0);
  test::ChildProcess follow;
  startFollow(follow, dir_ / "live.json", "follow.out");

  // The first sender is stopped mid-take: it releases its notes and says where it stopped.
  test::ChildProcess first;
  ASSERT_TRUE(first.start(sendArgs(perf, "4", dir_ / "send1.csv"), dir_ / "send1.out"));
  std::this_thread::sleep_for(3s);
  first.signal(SIGTERM);
  ASSERT_EQ(first.wait(5s), 130) << first.output();
  std::smatch m;
  const std::string firstOut = first.output();
  ASSERT_TRUE(std::regex_search(firstOut, m, std::regex("stopped by a signal at ([0-9.]+) s into the file")))
      << firstOut;
  const double stopSec = std::stod(m[1]);
  ASSERT_TRUE(waitFor([&] { return follow.output().find("disconnected") != std::string::npos; }, 5s))
      << follow.output();

  // The second plays the rest.
  const std::int64_t secondStartNs = LiveInput::nowNs();
  char from[32];
  std::snprintf(from, sizeof from, "%.6f", std::max(0.0, stopSec - 1e-4));  // the ticks are 0.5 ms apart
  const test::CommandResult second = test::runCommand(sendArgs(perf, "4", dir_ / "send2.csv", from), 30s);
  ASSERT_EQ(second.status, 0) << second.output;
  std::this_thread::sleep_for(300ms);
  follow.signal(SIGINT);
  ASSERT_EQ(follow.wait(10s), 0) << follow.output();
  const std::string out = follow.output();

  // The reconnect line, with its time in the take, and the report's clock to place it.
  ASSERT_TRUE(std::regex_search(out, m,
                                std::regex("kenban follow: ([0-9.]+) s: MIDI input kenban-send:out reconnected "
                                           "\\(([0-9.]+) s after it was lost\\)")))
      << out;
  const double reconnectAtSec = std::stod(m[1]);
  const json report = json::parse(test::readText(dir_ / "live.json"));
  const std::int64_t reconnectNs =
      report["start_steady_ns"].get<std::int64_t>() + static_cast<std::int64_t>(reconnectAtSec * 1e9);
  const double sinceStartSec = static_cast<double>(reconnectNs - secondStartNs) * 1e-9;
  const std::vector<Sent> log1 = readSendLog(dir_ / "send1.csv"), log2 = readSendLog(dir_ / "send2.csv");
  ASSERT_FALSE(log2.empty());
  const double sinceFirstSentSec = static_cast<double>(reconnectNs - log2.front().steadyNs) * 1e-9;
  std::printf("[ measured ] follow reconnected %.0f ms after the second sender was started (%.0f ms after its "
              "first message; rescan every 250 ms); the line: %s\n",
              sinceStartSec * 1000.0, sinceFirstSentSec * 1000.0, m[0].str().c_str());
  EXPECT_LT(sinceStartSec, 2.0);
  EXPECT_GT(sinceStartSec, 0.0);

  // The take holds every note both senders sent, and no other.
  std::vector<Sent> ons = noteOns(log1);
  const std::size_t firstCount = ons.size();
  for (const Sent& s : noteOns(log2)) ons.push_back(s);
  const Piece take = readTake(report["take"].get<std::string>());
  std::printf("[ measured ] the take: %zu notes; the senders sent %zu + %zu (stopped at %.3f s of the file)\n",
              take.notes.size(), firstCount, ons.size() - firstCount, stopSec);
  EXPECT_GT(firstCount, 20u);
  EXPECT_GT(ons.size() - firstCount, 20u);
  EXPECT_EQ(take.notes.size(), ons.size());
  EXPECT_EQ(pitchCounts(take), pitchCounts(ons));
  EXPECT_EQ(report["played_notes"].size(), ons.size());
}

// --- follow killed mid-take ----------------------------------------------------------------------
TEST_F(FollowJack, AKilledTakeIsRecoveredUpTo100MsBeforeTheKill) {
  const fs::path perf = dir_ / "first40.mid";
  writeFirstSeconds(bach_ / "Shi05M.mid", perf, 40.0);
  test::ChildProcess follow;
  startFollow(follow, dir_ / "live.json", "follow.out");
  test::ChildProcess send;
  ASSERT_TRUE(send.start(sendArgs(perf, "4", dir_ / "send.csv"), dir_ / "send.out"));
  std::this_thread::sleep_for(3s);
  const std::int64_t killNs = LiveInput::nowNs();
  follow.signal(SIGKILL);
  ASSERT_EQ(follow.wait(5s), 128 + SIGKILL);
  std::this_thread::sleep_for(200ms);
  send.signal(SIGTERM);
  ASSERT_EQ(send.wait(5s), 130) << send.output();
  EXPECT_FALSE(fs::exists(dir_ / "live.json")) << "no report from a killed take";

  // The next start recovers the take first.
  const test::CommandResult again = test::runCommand(
      kenban({"follow", "--replay", perf.string(), "--speed", "0", "--seconds", "0.5", "--json"}), 30s);
  ASSERT_EQ(again.status, 0) << again.output;
  const json j = json::parse(again.output.substr(again.output.find('{')));
  ASSERT_EQ(j["recovered"].size(), 1u) << again.output;
  const Piece recovered = readTake(j["recovered"][0]["midi"].get<std::string>());

  // Every note-on sent up to 100 ms before the kill is there; none sent after the kill.
  const std::vector<Sent> ons = noteOns(readSendLog(dir_ / "send.csv"));
  std::vector<Sent> before, upToKill;
  for (const Sent& s : ons) {
    if (s.steadyNs <= killNs - 100'000'000) before.push_back(s);
    if (s.steadyNs <= killNs) upToKill.push_back(s);
  }
  std::printf("[ measured ] killed after %zu note-ons sent (%zu up to 100 ms before the kill): the recovered take "
              "holds %zu notes (%d events)\n",
              upToKill.size(), before.size(), recovered.notes.size(), j["recovered"][0]["events"].get<int>());
  ASSERT_GT(before.size(), 20u);
  EXPECT_GE(recovered.notes.size(), before.size());
  EXPECT_LE(recovered.notes.size(), upToKill.size());
  // The first notes of the take are those sent first, pitch by pitch.
  std::map<int, int> want = pitchCounts(before), got = pitchCounts(recovered);
  for (const auto& [pitch, n] : want) EXPECT_GE(got[pitch], n) << "pitch " << pitch;
}

// --- latency -------------------------------------------------------------------------------------
TEST_F(FollowJack, LatencyFromSendToVerdict) {
  const fs::path perf = dir_ / "first20.mid";  // 20 s of the performance: 10 s at speed 2
  writeFirstSeconds(bach_ / "Shi05M.mid", perf, 20.0);
  test::ChildProcess follow;
  startFollow(follow, dir_ / "live.json", "follow.out");
  const test::CommandResult send = test::runCommand(sendArgs(perf, "2", dir_ / "send.csv"), 30s);
  ASSERT_EQ(send.status, 0) << send.output;
  std::this_thread::sleep_for(300ms);
  follow.signal(SIGINT);
  ASSERT_EQ(follow.wait(10s), 0) << follow.output();
  const json report = json::parse(test::readText(dir_ / "live.json"));
  const std::vector<Sent> ons = noteOns(readSendLog(dir_ / "send.csv"));
  const json& played = report["played_notes"];
  ASSERT_EQ(played.size(), ons.size());
  // Joined by the order of the note-ons: each one's time from the hand-over to RtMidi to the
  // verdict, and its two parts (to the input callback's stamp; from there to the verdict).
  std::vector<double> total, transport, judge;
  for (std::size_t i = 0; i < ons.size(); ++i) {
    ASSERT_EQ(played[i]["pitch"].get<int>(), ons[i].bytes[1]) << "note " << i;
    const std::int64_t received = played[i]["received_ns"], verdict = played[i]["verdict_ns"];
    total.push_back(static_cast<double>(verdict - ons[i].steadyNs) * 1e-6);
    transport.push_back(static_cast<double>(received - ons[i].steadyNs) * 1e-6);
    judge.push_back(static_cast<double>(verdict - received) * 1e-6);
  }
  const double p50 = percentile(total, 0.5), p99 = percentile(total, 0.99);
  std::printf("[ measured ] JACK send->verdict latency p50 %.2f ms, p99 %.2f ms, max %.2f ms (%zu notes; send->input "
              "callback p50 %.2f / p99 %.2f ms, callback->verdict p50 %.2f / p99 %.2f ms; 64 frames at 48 kHz = "
              "1.33 ms a cycle)\n",
              p50, p99, percentile(total, 1.0), total.size(), percentile(transport, 0.5), percentile(transport, 0.99),
              percentile(judge, 0.5), percentile(judge, 0.99));
  EXPECT_GT(percentile(total, 0.0), 0.0) << "a verdict before its note was sent: the clocks differ";
  EXPECT_LT(p99, 20.0);
}

// Sound out: with --sound, a play-along take with the right hand practised sends the metronome's
// clicks (channel 10, one a beat, the bar's first beat on its own pitch) and the left hand's part
// (channel 1) to the port named; here a port of ours receives them.
TEST_F(FollowJack, SoundSendsTheMetronomeAndTheOtherHandsPart) {
  EventRing ring(8192);
  LiveInputConfig cfg;
  cfg.api = MidiApi::Jack;
  cfg.clientName = "kenban-ear";
  cfg.listen = true;
  cfg.usbHotplug = false;
  LiveInput ear(ring, cfg);
  ASSERT_TRUE(ear.start(LiveInput::nowNs()));
  const fs::path score = bach_ / "midi_score.mid";
  test::ChildProcess follow;
  ASSERT_TRUE(follow.start(kenban({"follow", "--piece", score.string(), "--replay", (bach_ / "Shi05M.mid").string(),
                                   "--hands", "right", "--mode", "play-along", "--sound", "kenban-ear",
                                   "--api", "jack", "--seconds", "6", "--quiet"}),
                           dir_ / "follow.out"));
  std::vector<MidiEvent> got;
  std::vector<MidiEvent> batch(256);
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (follow.running() && std::chrono::steady_clock::now() < deadline) {
    const std::size_t n = ring.popInto(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    (void)ear.poll(LiveInput::nowNs());
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_EQ(follow.wait(5s), 0) << follow.output();
  std::this_thread::sleep_for(100ms);
  const std::size_t n = ring.popInto(batch);
  got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));

  std::vector<double> clickSec;
  std::vector<int> otherPitches;
  for (const MidiEvent& e : got) {
    if (e.bytes[0] == 0x99 && e.bytes[2] > 0) clickSec.push_back(e.timeNs * 1e-9);
    if (e.bytes[0] == 0x90 && e.bytes[2] > 0) otherPitches.push_back(e.bytes[1]);
  }
  // The score's beats and its left hand, from the same reading as follow's.
  Result<SmfFile> f = readSmfFile(score);
  ASSERT_TRUE(f) << f.error().toString();
  Piece piece = smfToPiece(f.value());
  assignHands(piece);
  ASSERT_GE(piece.beatStartsSec.size(), 3u);
  const double beat = piece.beatStartsSec[1] - piece.beatStartsSec[0];
  std::vector<int> left;
  for (const Note& x : piece.notes) {
    if (x.hand == Hand::Left && x.onsetSec < 5.5) left.push_back(x.pitch);
  }
  std::printf("[ measured ] sound: %zu clicks (beat %.3f s), %zu notes of the left hand (%zu in the score's first 5.5 s)\n",
              clickSec.size(), beat, otherPitches.size(), left.size());
  ASSERT_GE(clickSec.size(), static_cast<std::size_t>(5.0 / beat) - 1) << follow.output();
  for (std::size_t i = 1; i < clickSec.size(); ++i) {
    EXPECT_NEAR(clickSec[i] - clickSec[i - 1], beat, 0.02) << "click " << i;
  }
  // The left hand's notes in the score's order (the very first one may fall in the moment before
  // the timeline starts, when nothing is sounded yet).
  ASSERT_GE(otherPitches.size(), 8u) << follow.output();
  const std::size_t skip = otherPitches.front() == left.front() ? 0 : 1;
  for (std::size_t i = 0; i + skip < left.size() && i < otherPitches.size(); ++i) {
    EXPECT_EQ(otherPitches[i], left[i + skip]) << "left-hand note " << i;
  }
  EXPECT_NE(follow.output().find("sound:"), std::string::npos) << follow.output();
}

// A burst of about 1,240 notes a second for 10 s, sent into `kenban follow` (free play): every
// note arrives and is played into the take, nothing is lost to a full queue.
TEST_F(FollowJack, ABurstOfAThousandNotesASecondForTenSecondsLosesNothing) {
  const std::vector<test::FileMessage> file =
      test::writeGeneratedSmf(dir_ / "burst.mid", 12600, 11, /*minGapTicks=*/1, /*gapSpanTicks=*/1);
  ASSERT_GE(file.back().timeSec - file.front().timeSec, 10.0);
  test::ChildProcess follow;
  ASSERT_TRUE(follow.start(kenban({"follow", "--input", "kenban-send", "--api", "jack", "--quiet", "--report",
                                   (dir_ / "burst.json").string()}),
                           dir_ / "follow.out"));
  ASSERT_TRUE(waitFor(
      [&] {
        const std::vector<std::string> ports = server_.ports();
        return std::find(ports.begin(), ports.end(), "kenban:in") != ports.end();
      },
      5s))
      << follow.output();
  const test::CommandResult send = test::runCommand(sendArgs(dir_ / "burst.mid", "1", dir_ / "send.csv"), 60s);
  ASSERT_EQ(send.status, 0) << send.output;
  std::this_thread::sleep_for(500ms);
  follow.signal(SIGINT);
  ASSERT_EQ(follow.wait(20s), 0) << follow.output();
  const json r = json::parse(test::readText(dir_ / "burst.json"));
  const std::size_t sentOns = noteOns(readSendLog(dir_ / "send.csv")).size();
  std::printf("[ measured ] burst into kenban follow: %zu notes sent, %zu played, %llu events, %llu lost to a full queue\n",
              sentOns, r["played_notes"].size(), r["events"].get<unsigned long long>(),
              r["stats"]["input_counts"]["ring_overflow"].get<unsigned long long>());
  EXPECT_EQ(sentOns, 12600u);
  EXPECT_EQ(r["played_notes"].size(), sentOns);
  EXPECT_EQ(r["stats"]["notes_played"].get<std::size_t>(), sentOns);
  EXPECT_EQ(r["events"].get<std::size_t>(), file.size());
  EXPECT_EQ(r["stats"]["input_counts"]["ring_overflow"].get<unsigned long long>(), 0u);
}

}  // namespace
}  // namespace kenban::midi
