// The companion behind the window, with no window: pieces read and planned off the calling thread,
// takes from a replayed file on a stepped clock (judged, journaled and saved as MIDI with their
// statistics), bad files and bad starts as messages, and, over JACK, a keyboard that is pulled
// out and plugged in again in the middle of a take without a note lost.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <csignal>
#include <sstream>
#include <thread>

#include "app/app.h"
#include "app/companion.h"
#include "jack_server.h"
#include "midi_io/smf.h"
#include "test_support.h"

namespace kenban::app {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr std::int64_t kT0 = 5'000'000'000;  // the stepped clock's origin

CompanionConfig steppedConfig(const fs::path& takes) {
  CompanionConfig c;
  c.openInput = false;
  c.steppedClock = true;
  c.takesDir = takes;
  return c;
}

// Frames until the background work is done (the real clock; at most 60 s).
void waitWhileBusy(Companion& c) {
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while ((c.state() == CompanionState::Loading || c.state() == CompanionState::Starting) &&
         std::chrono::steady_clock::now() < deadline) {
    c.frame(kT0);
    std::this_thread::sleep_for(2ms);
  }
}

std::shared_ptr<const midi::SmfFile> defaultPieceMidi() {
  Result<midi::SmfFile> f = midi::readSmf(kDefaultPieceMid());
  EXPECT_TRUE(f);
  return std::make_shared<const midi::SmfFile>(std::move(f.value()));
}

TEST(Companion, APieceIsReadAndPlannedOffTheCallingThread) {
  const fs::path dir = test::freshTempDir("companion-load");
  Companion c(steppedConfig(dir / "takes"));
  EXPECT_EQ(c.state(), CompanionState::NoPiece);
  const auto before = std::chrono::steady_clock::now();
  c.openPiece(std::nullopt);
  // openPiece returns before the plan is made: the piece is not there yet.
  EXPECT_EQ(c.state(), CompanionState::Loading);
  EXPECT_FALSE(c.hasPiece());
  EXPECT_LT(std::chrono::steady_clock::now() - before, 50ms);
  const double p = c.progress(kT0);
  EXPECT_GE(p, 0.0);
  EXPECT_LE(p, 1.0);
  waitWhileBusy(c);
  ASSERT_EQ(c.state(), CompanionState::Ready);
  EXPECT_TRUE(c.hasPiece());
  ASSERT_NE(c.session(), nullptr);
  EXPECT_EQ(c.session()->piece().notes.size(), 549u);
  // The preview shows the motion of the start of the piece.
  const session::SessionSnapshot s = c.snapshot(kT0);
  EXPECT_FALSE(s.motion.frameTimes.empty());
  EXPECT_TRUE(c.takeErrors().empty());
}

TEST(Companion, ABadFileIsAMessageAndTheLoadedPieceStays) {
  const fs::path dir = test::freshTempDir("companion-bad");
  const fs::path bad = dir / "not-midi.mid";
  {
    std::FILE* f = std::fopen(bad.c_str(), "w");
    std::fputs("this is no MIDI file\n", f);
    std::fclose(f);
  }
  Companion c(steppedConfig(dir / "takes"));
  c.openPiece(std::nullopt);
  waitWhileBusy(c);
  ASSERT_TRUE(c.hasPiece());
  c.openPiece(bad);
  waitWhileBusy(c);
  const std::vector<std::string> errors = c.takeErrors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("not-midi.mid"), std::string::npos) << errors[0];
  EXPECT_EQ(c.state(), CompanionState::Ready);
  EXPECT_EQ(c.session()->piece().notes.size(), 549u);  // the default piece, still there
  // A start with a replay that cannot be read is refused with its name, and nothing starts.
  TakeSettings t;
  t.replay = bad.string();
  c.start(t, kT0);
  const std::vector<std::string> e2 = c.takeErrors();
  ASSERT_EQ(e2.size(), 1u);
  EXPECT_NE(e2[0].find("not-midi.mid"), std::string::npos) << e2[0];
  EXPECT_EQ(c.state(), CompanionState::Ready);
}

TEST(Companion, AScoreModeNeedsAPieceAndFreePlayDoesNot) {
  const fs::path dir = test::freshTempDir("companion-free");
  Companion c(steppedConfig(dir / "takes"));
  TakeSettings t;
  t.mode = follow::FollowMode::Wait;
  c.start(t, kT0);
  ASSERT_EQ(c.takeErrors().size(), 1u);
  EXPECT_EQ(c.state(), CompanionState::NoPiece);
  t.mode = follow::FollowMode::FreePlay;
  c.start(t, kT0);
  EXPECT_TRUE(c.takeErrors().empty());
  EXPECT_EQ(c.state(), CompanionState::Running);
}

// The piece replayed as written, against itself: every note correct, and the take on disk.
TEST(Companion, AReplayedTakeIsJudgedJournaledAndSaved) {
  const fs::path dir = test::freshTempDir("companion-take");
  Companion c(steppedConfig(dir / "takes"));
  c.openPiece(std::nullopt);
  waitWhileBusy(c);
  TakeSettings t;
  t.replay = "the default piece";
  t.replayData = defaultPieceMidi();
  c.start(t, kT0);
  ASSERT_EQ(c.state(), CompanionState::Running);
  int correct = 0, other = 0, keysDown = 0;
  for (int k = 0; k <= 20 * 60; ++k) {
    const std::int64_t now = kT0 + static_cast<std::int64_t>(k) * 1'000'000'000 / 60;
    const FrameEvents ev = c.frame(now);
    for (const KeyEvent& key : ev.keys) {
      keysDown += key.down ? 1 : 0;
      // Each key event carries its stamp, never later than the frame that delivers it.
      EXPECT_LE(key.stampNs, now);
    }
    for (const session::NoteReport& r : ev.reports) {
      if (r.revised) continue;
      (r.verdict == session::Verdict::Correct ? correct : other) += 1;
    }
  }
  // 20 s of the prelude: about five notes a second, all played right.
  EXPECT_GT(keysDown, 80);
  EXPECT_GE(correct, keysDown - 2);
  EXPECT_LE(other, 2);
  c.stop(kT0 + 20'000'000'000);
  EXPECT_EQ(c.state(), CompanionState::Ready);
  const std::optional<TakeSummary> take = c.lastTake();
  ASSERT_TRUE(take.has_value());
  EXPECT_EQ(take->notesPlayed, keysDown);
  ASSERT_FALSE(take->midi.empty());
  EXPECT_TRUE(fs::is_regular_file(take->midi));
  EXPECT_TRUE(fs::is_regular_file(take->statsFile));
  // The take on disk holds every note played.
  Result<midi::SmfFile> f = midi::readSmfFile(take->midi, midi::SmfMode::Strict);
  ASSERT_TRUE(f) << f.error().toString();
  EXPECT_EQ(static_cast<int>(midi::smfToPiece(f.value()).notes.size()), keysDown);
  bool said = false;
  for (const std::string& m : c.takeMessages()) said = said || m.rfind("take saved", 0) == 0;
  EXPECT_TRUE(said);
}

// Over JACK: kenban send plays into the companion's live input; the sender is stopped (the cable
// pulled) and started again; the input reconnects and the take holds the notes of both.
TEST(CompanionJack, AKeyboardPulledOutAndBackLosesNoNote) {
  if (!test::JackServer::installed()) GTEST_SKIP() << test::JackServer::notInstalledMessage();
  test::JackServer jack;
  std::string error;
  ASSERT_TRUE(jack.start(error)) << error;
  const fs::path dir = test::freshTempDir("companion-jack");
  const fs::path piece = test::binaryDir() / "generated" / "bwv846.mid";
  CompanionConfig cfg;
  cfg.api = midi::MidiApi::Jack;
  cfg.input = "kenban-send";
  cfg.takesDir = dir / "takes";
  ::setenv("XDG_CONFIG_HOME", (dir / "config").c_str(), 1);
  Companion c(cfg);
  c.openPiece(piece);
  while (c.state() == CompanionState::Loading) {
    c.frame(midi::LiveInput::nowNs());
    std::this_thread::sleep_for(2ms);
  }
  TakeSettings t;
  t.mode = follow::FollowMode::Follow;
  c.start(t, midi::LiveInput::nowNs());
  int downs = 0;
  std::vector<int> got, want;
  bool lost = false, back = false;
  const auto pump = [&](std::chrono::milliseconds d) {
    const auto until = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < until) {
      const FrameEvents ev = c.frame(midi::LiveInput::nowNs());
      for (const KeyEvent& k : ev.keys) {
        if (k.down) got.push_back(k.pitch);
        downs += k.down ? 1 : 0;
      }
      for (const std::string& e : c.takeErrors()) lost = lost || e.find("disconnected") != std::string::npos;
      for (const std::string& m : c.takeMessages()) back = back || m.find("reconnected") != std::string::npos;
      std::this_thread::sleep_for(5ms);
    }
  };
  const std::string kenban = (test::binaryDir() / "kenban").string();
  int sent = 0;
  for (int pass = 0; pass < 2; ++pass) {
    test::ChildProcess send;
    const fs::path log = dir / ("send" + std::to_string(pass) + ".csv");
    ASSERT_TRUE(send.start({kenban, "send", piece.string(), "--api", "jack", "--port", "kenban:in", "--from",
                            pass == 0 ? "0" : "10", "--log", log.string()},
                           dir / ("send" + std::to_string(pass) + ".out")));
    pump(3000ms);
    send.signal(SIGINT);  // the cable pulled
    ASSERT_TRUE(send.wait(5000ms).has_value());
    pump(800ms);
    std::istringstream in(test::readText(log));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      // steady_ns,file_time_s,bytes: a note-on is "9c pp vv" with vv > 0.
      const std::size_t b = line.find(',', line.find(',') + 1);
      if (b == std::string::npos) continue;
      unsigned st = 0, p = 0, v = 0;
      if (std::sscanf(line.c_str() + b + 1, "%x %x %x", &st, &p, &v) == 3 && (st & 0xF0) == 0x90 && v > 0) {
        ++sent;
        want.push_back(static_cast<int>(p));
      }
    }
  }
  EXPECT_TRUE(lost) << "the window was told the input was lost";
  EXPECT_TRUE(back) << "and that it came back";
  EXPECT_GT(sent, 20);
  EXPECT_EQ(downs, sent);
  EXPECT_EQ(got, want);
  c.stop(midi::LiveInput::nowNs());
  const std::optional<TakeSummary> take = c.lastTake();
  ASSERT_TRUE(take.has_value());
  Result<midi::SmfFile> f = midi::readSmfFile(take->midi, midi::SmfMode::Strict);
  ASSERT_TRUE(f) << f.error().toString();
  EXPECT_EQ(static_cast<int>(midi::smfToPiece(f.value()).notes.size()), sent);
}

}  // namespace
}  // namespace kenban::app
