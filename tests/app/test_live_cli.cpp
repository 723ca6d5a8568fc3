// `kenban live` and `kenban stats`, run as a user runs them: a real performance replayed against
// its score (the take and its statistics in the data folder, an interrupted take recovered at the
// start, sensible figures), free play, bad input (exit 2, nothing written), and the list of takes
// with a damaged statistics file among them. Sections: helpers, replay, free play, bad input, stats.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "midi_io/take_journal.h"
#include "test_support.h"

namespace kenban {
namespace {

namespace fs = std::filesystem;

// --- helpers -------------------------------------------------------------------------------------
struct CliResult {
  int status = -1;
  std::string out;
};

// Runs kenban with its data and config folders in `home`; stderr joins stdout unless `stdoutOnly`.
CliResult kenban(const fs::path& home, const std::string& args, bool stdoutOnly = false) {
  const std::string cmd = "env XDG_DATA_HOME='" + (home / "data").string() + "' XDG_CONFIG_HOME='" +
                          (home / "config").string() + "' " + (test::binaryDir() / "kenban").string() + " " +
                          args + (stdoutOnly ? " 2>/dev/null" : " 2>&1");
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

fs::path freshHome() {
  const fs::path d = fs::temp_directory_path() /
                     ("kenban-live-cli-" + std::to_string(::getpid()) + "-" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path takesOf(const fs::path& home) { return home / "data" / "kenban" / "takes"; }

std::vector<fs::path> filesIn(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

const char* kBach = "performances/asap/Bach/Prelude/bwv_846";

// --- replay --------------------------------------------------------------------------------------
TEST(LiveCli, AReplayedPerformanceIsFollowedRecordedAndRecovered) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  // An interrupted take: a journal left unfinished (as a killed process leaves it).
  {
    midi::TakeJournal journal;
    ASSERT_TRUE(journal.open(takesOf(home), 1'000'000'000));
    std::vector<midi::MidiEvent> ev(6);
    for (int i = 0; i < 6; ++i) {
      const unsigned char on[3] = {static_cast<unsigned char>(i % 2 ? 0x80 : 0x90), 60, 80};
      midi::normaliseMessage(on, 3, 1'000'000'000 + i * 100'000'000LL, 1, ev[i]);
    }
    ASSERT_TRUE(journal.append(ev, 1'600'000'000));
  }
  ASSERT_EQ(filesIn(takesOf(home), ".kbj").size(), 1u);

  const CliResult r = kenban(home, "live --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                 (dir / "Shi05M.mid").string() + " --speed 8 --json", true);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ended"], "replay finished");
  // The recovered take.
  ASSERT_EQ(j["recovered"].size(), 1u) << r.out;
  EXPECT_EQ(j["recovered"][0]["events"], 6);
  const fs::path recovered = j["recovered"][0]["midi"].get<std::string>();
  EXPECT_TRUE(fs::exists(recovered)) << recovered;
  EXPECT_TRUE(filesIn(takesOf(home), ".kbj").empty()) << "journals are gone once finished or recovered";
  // This take: its MIDI and its statistics side by side in the takes folder.
  const fs::path take = j["take"].get<std::string>(), stats = j["stats"].get<std::string>();
  EXPECT_EQ(take.parent_path(), takesOf(home));
  EXPECT_TRUE(fs::exists(take));
  EXPECT_EQ(stats.parent_path(), takesOf(home));
  EXPECT_EQ(stats.stem(), take.stem());
  const nlohmann::json s = nlohmann::json::parse(test::readText(stats));
  EXPECT_EQ(s["mode"], "follow");
  EXPECT_NE(s["piece"].get<std::string>().find("midi_score.mid"), std::string::npos);
  EXPECT_TRUE(s["date"].is_string());
  EXPECT_TRUE(s["overall"]["accuracy"].is_number());
  // The figures: a real performance against its own score.
  const double accuracy = j["accuracy"]["overall"]["accuracy"].get<double>();
  const int judged = j["accuracy"]["overall"]["judged"].get<int>();
  const double medianMs = j["timing"]["median_ms"].get<double>();
  const double meanAbsMs = j["timing"]["mean_abs_ms"].get<double>();
  std::printf("[ measured ] kenban live --replay Shi05M (Bach BWV 846) --speed 8: accuracy %.3f of %d judged "
              "(right %.3f, left %.3f), timing median %+.0f ms, mean abs %.0f ms, %d notes played\n",
              accuracy, judged, j["accuracy"]["right"]["accuracy"].get<double>(),
              j["accuracy"]["left"]["accuracy"].get<double>(), medianMs, meanAbsMs, j["notes_played"].get<int>());
  EXPECT_GE(accuracy, 0.9);
  EXPECT_GT(judged, 500);
  EXPECT_LT(std::fabs(medianMs), 40.0);
  EXPECT_LT(meanAbsMs, 80.0);
  EXPECT_GE(j["accuracy"]["right"]["accuracy"].get<double>(), 0.9);
  EXPECT_GE(j["accuracy"]["left"]["accuracy"].get<double>(), 0.9);
  // The take holds every note played.
  EXPECT_EQ(j["notes_played"].get<int>(), 548);

  // `kenban stats` lists it, and the progress on the piece.
  const CliResult list = kenban(home, "stats");
  ASSERT_EQ(list.status, 0) << list.out;
  EXPECT_NE(list.out.find("1 take in"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("midi_score.mid"), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("follow"), std::string::npos) << list.out;
  const CliResult progress = kenban(home, "stats --piece " + (dir / "midi_score.mid").string());
  ASSERT_EQ(progress.status, 0) << progress.out;
  EXPECT_NE(progress.out.find("progress on"), std::string::npos) << progress.out;
  fs::remove_all(home);
}

TEST(LiveCli, TheConsoleSaysHowEachNoteWent) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  const CliResult r = kenban(home, "live --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                 (dir / "Shi05M.mid").string() + " --speed 30 --hands right");
  ASSERT_EQ(r.status, 0) << r.out;
  // The bar-1 figure: C4 E4 (left, not practised: extra) G4 C5 E5 (right).
  EXPECT_NE(r.out.find("G4   right  correct  finger 1"), std::string::npos) << r.out.substr(0, 1200);
  EXPECT_NE(r.out.find("extra"), std::string::npos);
  EXPECT_NE(r.out.find("take ended (replay finished)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accuracy:"), std::string::npos);
  EXPECT_NE(r.out.find("right hand"), std::string::npos);
  EXPECT_NE(r.out.find("take: " + takesOf(home).string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("statistics: " + takesOf(home).string()), std::string::npos) << r.out;
  const CliResult quiet = kenban(home, "live --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                     (dir / "Shi05M.mid").string() + " --speed 40 --quiet");
  ASSERT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find(" correct  finger"), std::string::npos) << "no note lines with --quiet";
  EXPECT_NE(quiet.out.find("accuracy:"), std::string::npos);
  EXPECT_EQ(filesIn(takesOf(home), ".json").size(), 2u);
  fs::remove_all(home);
}

// --- free play -----------------------------------------------------------------------------------
TEST(LiveCli, WithoutAPieceItListensInFreePlay) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  const CliResult r = kenban(home, "live --replay " + (dir / "Shi05M.mid").string() + " --speed 2 --seconds 3");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("take ended (time up)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("played   finger"), std::string::npos) << r.out.substr(0, 800);
  EXPECT_EQ(r.out.find("played   finger -"), std::string::npos) << "every note played gets a finger";
  ASSERT_EQ(filesIn(takesOf(home), ".json").size(), 1u);
  const nlohmann::json s = nlohmann::json::parse(test::readText(filesIn(takesOf(home), ".json")[0]));
  EXPECT_EQ(s["mode"], "free play");
  EXPECT_TRUE(s["piece"].is_null());
  fs::remove_all(home);
}

// --- bad input -----------------------------------------------------------------------------------
TEST(LiveCli, BadInputExitsWithStatus2AndWritesNothing) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const std::string perf = (dir / "Shi05M.mid").string(), score = (dir / "midi_score.mid").string();
  const fs::path home = freshHome();
  const fs::path notMidi = home / "notes.mid";
  std::ofstream(notMidi) << "not a MIDI file";
  struct Case {
    std::string args, names;
  };
  const std::vector<Case> cases = {
      {"live --replay /no/such.mid", "/no/such.mid"},
      {"live --replay " + notMidi.string(), "notes.mid"},
      {"live --piece /no/such/piece.mid --replay " + perf, "/no/such/piece.mid"},
      {"live --replay " + perf + " --speed 0", "--speed"},
      {"live --replay " + perf + " --from -1", "--from"},
      {"live --speed 2 --port x", "--replay"},
      {"live --replay " + perf + " --port x", "--port"},
      {"live --replay " + perf + " --mode wait", "--mode wait"},
      {"live --replay " + perf + " --mode fast", "fast"},
      {"live --replay " + perf + " --hands three", "three"},
      {"live --piece " + score + " --replay " + perf + " --tempo 0", "--tempo"},
      {"live --replay " + perf + " --seconds -3", "--seconds"},
      {"live --replay " + perf + " --quiet --json", "--json"},
      {"live --replay " + perf + " --api coreaudio", "coreaudio"},
      {"live", "--port"},  // no port given and none remembered
  };
  for (const Case& c : cases) {
    const CliResult r = kenban(home, c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.names), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(home / "data")) << c.args << ": wrote into the data folder";
  }
  fs::remove_all(home);
}

// --- stats ---------------------------------------------------------------------------------------
TEST(LiveCli, StatsSkipsADamagedFileWithAWarning) {
  const fs::path home = freshHome();
  const CliResult empty = kenban(home, "stats");
  EXPECT_EQ(empty.status, 0) << empty.out;
  EXPECT_NE(empty.out.find("no takes yet"), std::string::npos) << empty.out;
  fs::create_directories(takesOf(home));
  std::ofstream(takesOf(home) / "take-20250101-100000.json") << "{\"overall\": {\"accuracy\": 0.5";
  std::ofstream(takesOf(home) / "take-20250102-100000.json") << "[1, 2, 3]\n";
  std::ofstream(takesOf(home) / "take-20250103-100000.json")
      << R"({"kenban_take": 1, "date": "2025-01-03T10:00:00", "piece": "/pieces/a.mid", "mode": "wait",
            "notes_played": 120, "overall": {"accuracy": 0.75, "timing": {"mean_abs_ms": 40}}})";
  std::ofstream(takesOf(home) / "take-20250104-100000.json")
      << R"({"kenban_take": 1, "date": "2025-01-04T10:00:00", "piece": "/pieces/a.mid", "mode": "follow",
            "notes_played": 130, "overall": {"accuracy": 0.875, "timing": {"mean_abs_ms": 30}}})";
  const CliResult r = kenban(home, "stats");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("skipped " + (takesOf(home) / "take-20250101-100000.json").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skipped " + (takesOf(home) / "take-20250102-100000.json").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 takes in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2025-01-03 10:00:00  wait"), std::string::npos) << r.out;
  const CliResult p = kenban(home, "stats --piece /pieces/a.mid");
  EXPECT_EQ(p.status, 0) << p.out;
  const std::size_t first = p.out.find(" 75.0%"), second = p.out.find(" 87.5%");
  ASSERT_NE(first, std::string::npos) << p.out;
  ASSERT_NE(second, std::string::npos) << p.out;
  EXPECT_LT(first, second) << "in the order of the takes";
  EXPECT_NE(p.out.find("+12.5 points"), std::string::npos) << p.out;
  const CliResult other = kenban(home, "stats --piece /pieces/b.mid");
  EXPECT_EQ(other.status, 0);
  EXPECT_NE(other.out.find("no takes of"), std::string::npos) << other.out;
  fs::remove_all(home);
}

}  // namespace
}  // namespace kenban
