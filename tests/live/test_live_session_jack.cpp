// `kenban follow` at a (JACK) MIDI port, end to end: `kenban send` plays a real performance out of
// kenban-send:out, `kenban follow --input kenban-send` finds that port, follows the performance
// against its score for a few seconds, remembers the port and writes the take. Skipped without
// jackd or the corpus.
#include <gtest/gtest.h>

#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <regex>
#include <thread>

#include "jack_server.h"
#include "midi_io/live_input.h"
#include "test_support.h"

namespace kenban::midi {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST(LiveSessionJack, FollowFollowsAPerformanceSentToAPort) {
  if (!test::JackServer::installed()) GTEST_SKIP() << test::JackServer::notInstalledMessage();
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / "performances/asap/Bach/Prelude/bwv_846";
  test::JackServer server;
  std::string error;
  ASSERT_TRUE(server.start(error)) << error;
  const fs::path home = test::freshTempDir("live-session-jack");
  // The children's data and config folders (they inherit this process's environment).
  setenv("XDG_DATA_HOME", (home / "data").c_str(), 1);
  setenv("XDG_CONFIG_HOME", (home / "config").c_str(), 1);

  // A port for `send` to play into (it needs a destination); `follow` listens to the sender's port.
  EventRing sinkRing(1 << 14);
  LiveInputConfig sinkCfg;
  sinkCfg.api = MidiApi::Jack;
  sinkCfg.clientName = "kenban-sink";
  sinkCfg.listen = true;
  sinkCfg.usbHotplug = false;
  LiveInput sink(sinkRing, sinkCfg);
  ASSERT_TRUE(sink.start(LiveInput::nowNs()));

  const std::string exe = (test::binaryDir() / "kenban").string();
  test::ChildProcess live;
  ASSERT_TRUE(live.start({exe, "follow", "--input", "kenban-send", "--api", "jack", "--piece",
                          (dir / "midi_score.mid").string(), "--seconds", "7"},
                         home / "live.out"));
  std::this_thread::sleep_for(500ms);  // its client is up and waiting for the sender's port
  test::ChildProcess send;
  ASSERT_TRUE(send.start({exe, "send", (dir / "Shi05M.mid").string(), "--port", "kenban-sink", "--api", "jack",
                          "--speed", "2"},
                         home / "send.out"));
  const std::optional<int> status = live.wait(20s);
  send.signal(SIGTERM);
  send.wait(5s);
  unsetenv("XDG_DATA_HOME");
  unsetenv("XDG_CONFIG_HOME");
  const std::string out = live.output();
  ASSERT_EQ(status, 0) << out << "\n" << send.output();
  EXPECT_NE(out.find("MIDI input kenban-send:out connected"), std::string::npos) << out;
  EXPECT_NE(out.find("take ended (time up)"), std::string::npos) << out;
  EXPECT_NE(out.find("correct  finger"), std::string::npos) << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("accuracy: ([0-9.]+) % right notes \\(([0-9]+) of ([0-9]+)")))
      << out;
  const double accuracy = std::stod(m[1]);
  const int judged = std::stoi(m[3]);
  std::cout << "[ measured ] kenban send (speed 2) -> JACK -> kenban follow, 7 s: accuracy " << accuracy << " % of "
            << judged << " judged notes\n";
  EXPECT_GE(accuracy, 90.0) << out;
  EXPECT_GE(judged, 30) << out;
  // The take and its statistics, and the port remembered for next time.
  EXPECT_TRUE(std::regex_search(out, std::regex("take: .*/takes/take-[0-9-]+\\.mid"))) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex("statistics: .*/takes/take-[0-9-]+\\.json"))) << out;
  EXPECT_NE(test::readText(home / "config" / "kenban" / "midi.toml").find("kenban-send:out"), std::string::npos);
  std::error_code ec;
  fs::remove_all(home, ec);
}

}  // namespace
}  // namespace kenban::midi
