// `kenban follow` and `kenban stats`, run as a user runs them: a real performance replayed against
// its score (the take and its statistics in the data folder, an interrupted take recovered at the
// start, sensible figures), the report and the trace, the virtual clock (--speed 0) against a timed
// replay, free play, bad input (exit 2, nothing written), and the list of takes with a damaged
// statistics file among them. Sections: helpers, replay, report and trace, the virtual clock, free
// play, bad input, stats.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/common.h"
#include "midi_io/smf.h"
#include "midi_io/take_journal.h"
#include "test_support.h"

namespace kenban {
namespace {

namespace fs = std::filesystem;

// --- helpers -------------------------------------------------------------------------------------
using CliResult = test::ShellResult;

// Runs kenban with its data and config folders in `home`; stderr joins stdout unless `stdoutOnly`.
CliResult kenban(const fs::path& home, const std::string& args, bool stdoutOnly = false) {
  return test::runShell("env XDG_DATA_HOME='" + (home / "data").string() + "' XDG_CONFIG_HOME='" +
                        (home / "config").string() + "' " + (test::binaryDir() / "kenban").string() + " " + args +
                        (stdoutOnly ? " 2>/dev/null" : " 2>&1"));
}

fs::path freshHome() {
  const fs::path d = fs::temp_directory_path() /
                     ("kenban-follow-cli-" + std::to_string(::getpid()) + "-" +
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

// The first `seconds` of a MIDI file (the notes still sounding then are released by the replay).
void writeFirstSeconds(const fs::path& in, const fs::path& out, double seconds) {
  Result<midi::SmfFile> f = midi::readSmfFile(in, midi::SmfMode::Lenient);
  ASSERT_TRUE(f) << f.error().toString();
  midi::SmfFile cut = f.value();
  for (midi::SmfTrack& t : cut.tracks) {
    std::erase_if(t.events, [&](const midi::SmfEvent& e) { return e.timeSec > seconds; });
  }
  const std::vector<std::uint8_t> bytes = midi::writeSmf(cut);
  std::ofstream(out, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// The played notes' verdicts and matched score notes of a --report, one string per note.
std::vector<std::string> verdicts(const nlohmann::json& report) {
  std::vector<std::string> v;
  for (const nlohmann::json& n : report["played_notes"]) {
    v.push_back(std::to_string(n["pitch"].get<int>()) + " " + n["verdict"].get<std::string>() + " " +
                (n["score_note"].is_null() ? std::string("-") : std::to_string(n["score_note"]["index"].get<int>())));
  }
  return v;
}

// --- replay --------------------------------------------------------------------------------------
TEST(FollowCli, AReplayedPerformanceIsFollowedRecordedAndRecovered) {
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

  const CliResult r = kenban(home, "follow --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                 (dir / "Shi05M.mid").string() + " --speed 0 --json", true);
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
  std::printf("[ measured ] kenban follow --replay Shi05M (Bach BWV 846) --speed 0: accuracy %.3f of %d judged "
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

TEST(FollowCli, TheConsoleSaysHowEachNoteWent) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  const CliResult r = kenban(home, "follow --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                 (dir / "Shi05M.mid").string() + " --speed 0 --hands right");
  ASSERT_EQ(r.status, 0) << r.out;
  // The bar-1 figure: C4 E4 (left, not practised: extra) G4 C5 E5 (right).
  EXPECT_NE(r.out.find("G4   right  correct  finger 1"), std::string::npos) << r.out.substr(0, 1200);
  EXPECT_NE(r.out.find("extra"), std::string::npos);
  EXPECT_NE(r.out.find("take ended (replay finished)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accuracy:"), std::string::npos);
  EXPECT_NE(r.out.find("right hand"), std::string::npos);
  EXPECT_NE(r.out.find("take: " + takesOf(home).string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("statistics: " + takesOf(home).string()), std::string::npos) << r.out;
  const CliResult quiet = kenban(home, "follow --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                     (dir / "Shi05M.mid").string() + " --speed 0 --quiet");
  ASSERT_EQ(quiet.status, 0) << quiet.out;
  EXPECT_EQ(quiet.out.find(" correct  finger"), std::string::npos) << "no note lines with --quiet";
  EXPECT_NE(quiet.out.find("accuracy:"), std::string::npos);
  EXPECT_EQ(filesIn(takesOf(home), ".json").size(), 2u);
  fs::remove_all(home);
}

// --- report and trace ----------------------------------------------------------------------------
TEST(FollowCli, TheReportHoldsEveryNoteAndTheTraceEveryEvent) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  const fs::path report = home / "r.json", trace = home / "t.csv";
  const CliResult r = kenban(home, "follow --piece " + (dir / "midi_score.mid").string() + " --replay " +
                                       (dir / "Shi05M.mid").string() + " --speed 0 --json --report " +
                                       report.string() + " --trace " + trace.string(),
                             true);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json rep = nlohmann::json::parse(test::readText(report));
  // Every played note, with its verdict, the score note it matched and the finger planned for it.
  const nlohmann::json& played = rep["played_notes"];
  ASSERT_EQ(played.size(), j["notes_played"].get<std::size_t>());
  EXPECT_EQ(played.size(), 548u);
  std::size_t matched = 0, fingered = 0;
  for (std::size_t i = 0; i < played.size(); ++i) {
    const nlohmann::json& n = played[i];
    EXPECT_EQ(n["index"], i);
    for (const char* k : {"time_s", "pitch", "velocity", "verdict", "error_ms", "score_note", "finger",
                          "received_ns", "verdict_ns"}) {
      ASSERT_TRUE(n.contains(k)) << k << " in " << n.dump();
    }
    if (i > 0) {
      EXPECT_GE(n["time_s"].get<double>(), played[i - 1]["time_s"].get<double>());
    }
    EXPECT_GE(n["verdict_ns"].get<std::int64_t>(), rep["start_steady_ns"].get<std::int64_t>() - 20'000'000);
    if (n["score_note"].is_object()) {
      ++matched;
      if (n["finger"].is_number()) ++fingered;  // none for notes cut from chords too wide to plan
      if (n["verdict"] != "wrong") {
        EXPECT_EQ(n["score_note"]["pitch"], n["pitch"]) << n.dump();
      }
    }
  }
  EXPECT_GE(matched, 540u);
  EXPECT_GE(fingered, matched - 10);
  // Every score note with its result; a played note and its score note point at each other.
  const nlohmann::json& notes = rep["score_notes"];
  EXPECT_EQ(notes.size(), 549u);
  int correct = 0;
  for (const nlohmann::json& n : notes) {
    const std::string res = n["result"];
    EXPECT_TRUE(res == "correct" || res == "early" || res == "late" || res == "wrong" || res == "missed" ||
                res == "not reached" || res == "not practised")
        << res;
    if (res == "correct") ++correct;
    if (n["played_note"].is_number()) {
      const nlohmann::json& p = played[n["played_note"].get<std::size_t>()];
      EXPECT_EQ(p["score_note"]["index"], n["index"]) << n.dump() << "\n" << p.dump();
    }
  }
  EXPECT_GE(correct, 500);
  EXPECT_EQ(rep["stats"]["overall"]["accuracy"], j["accuracy"]["overall"]["accuracy"]);
  EXPECT_EQ(rep["stats"]["notes_played"], 548);
  // The trace: a header, then one row per event received, in time order; the score position moves
  // forward through the piece, and the tempo is the piece's beat as the player plays it.
  const std::string csv = test::readText(trace);
  std::istringstream lines(csv);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line, "perf_time_s,score_time_s,tempo_bpm");
  std::size_t rows = 0;
  double lastPerf = -1.0, maxScore = 0.0;
  std::vector<double> bpm;
  while (std::getline(lines, line)) {
    double perf = 0, score = 0, tempo = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &perf, &score, &tempo), 3) << line;
    EXPECT_GE(perf, lastPerf) << line;
    lastPerf = perf;
    maxScore = std::max(maxScore, score);
    bpm.push_back(tempo);
    ++rows;
  }
  EXPECT_EQ(rows, j["events"].get<std::size_t>());
  const double scoreEnd = notes.back()["score_time_s"].get<double>();
  EXPECT_GT(maxScore, 0.95 * scoreEnd);
  std::sort(bpm.begin(), bpm.end());
  const double medianBpm = bpm[bpm.size() / 2];
  // The score's beat at 100 % against the player's median tempo in percent of it.
  std::printf("[ measured ] trace of Shi05M: %zu rows, score position up to %.1f of %.1f s, median tempo %.1f bpm "
              "(%.0f %% of the score's)\n",
              rows, maxScore, scoreEnd, medianBpm, j["tempo_percent"].get<double>());
  EXPECT_GT(medianBpm, 20.0);
  EXPECT_LT(medianBpm, 200.0);
  fs::remove_all(home);
}

// --- the virtual clock -----------------------------------------------------------------------------
// --speed 0 runs the same replay source, ring, journal and session without waiting on the clock:
// the verdicts are those of a timed replay, in a small fraction of the time.
TEST(FollowCli, SpeedZeroGivesTheVerdictsOfATimedReplayAtOnce) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  const fs::path perf = home / "first40.mid";  // 40 s of the performance: 10 s at speed 4
  writeFirstSeconds(dir / "Shi05M.mid", perf, 40.0);
  const std::string base = "follow --piece " + (dir / "midi_score.mid").string() + " --replay " + perf.string();
  const CliResult fast = kenban(home, base + " --speed 0 --json --report " + (home / "r0.json").string(), true);
  ASSERT_EQ(fast.status, 0) << fast.out;
  const CliResult timed = kenban(home, base + " --speed 4 --json --report " + (home / "r4.json").string(), true);
  ASSERT_EQ(timed.status, 0) << timed.out;
  const nlohmann::json j0 = nlohmann::json::parse(fast.out), j4 = nlohmann::json::parse(timed.out);
  const nlohmann::json r0 = nlohmann::json::parse(test::readText(home / "r0.json"));
  const nlohmann::json r4 = nlohmann::json::parse(test::readText(home / "r4.json"));
  EXPECT_TRUE(r0["input"]["virtual_clock"].get<bool>());
  const std::vector<std::string> v0 = verdicts(r0), v4 = verdicts(r4);
  ASSERT_GT(v0.size(), 100u);
  ASSERT_EQ(v0.size(), v4.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < v0.size(); ++i) {
    if (v0[i] == v4[i]) ++same;
    EXPECT_EQ(v0[i], v4[i]) << "played note " << i;
  }
  // The performance's own time, and the wall-clock time each run took.
  const double duration = j0["duration_s"].get<double>();
  const double wall0 = j0["wall_s"].get<double>(), wall4 = j4["wall_s"].get<double>();
  std::printf("[ measured ] --speed 0 vs --speed 4 on 40 s of Shi05M: %zu of %zu verdicts the same; %.1f s of "
              "performance in %.3f s (speed 4: %.1f s)\n",
              same, v0.size(), duration, wall0, wall4);
  EXPECT_NEAR(duration, 40.0, 1.0);
  EXPECT_LT(wall0, 0.1 * duration);
  EXPECT_GT(wall4, 0.9 * duration / 4.0);
  // The take recorded on the virtual clock holds the performance's timing.
  const Result<midi::SmfFile> take = midi::readSmfFile(j0["take"].get<std::string>(), midi::SmfMode::Strict);
  ASSERT_TRUE(take) << take.error().toString();
  const Piece played = midi::smfToPiece(take.value());
  const Result<midi::SmfFile> src = midi::readSmfFile(perf, midi::SmfMode::Lenient);
  ASSERT_TRUE(src);
  const Piece original = midi::smfToPiece(src.value());
  ASSERT_EQ(played.notes.size(), original.notes.size());
  double worstMs = 0.0;
  const double shift = played.notes[0].onsetSec - original.notes[0].onsetSec;
  for (std::size_t i = 0; i < played.notes.size(); ++i) {
    worstMs = std::max(worstMs, 1000.0 * std::fabs(played.notes[i].onsetSec - original.notes[i].onsetSec - shift));
  }
  EXPECT_LT(worstMs, 1.0) << "the take's onsets are the file's (to the take file's tick)";
  fs::remove_all(home);
}

// --- the pianist's part ---------------------------------------------------------------------------
// A replay plays what a pianist plays: a file's accompaniment tracks (those the hand split drops)
// and its percussion channel are left out, its tempo map kept; a take (one piano track) is played
// whole.
TEST(ReplayPart, TheAccompanimentOfAFileIsLeftOutOfItsReplay) {
  auto note = [](double on, double off, int ch, int pitch) {
    std::vector<midi::SmfEvent> v(2);
    v[0].tick = static_cast<std::uint64_t>(on * 960);
    v[0].timeSec = on;
    v[0].status = static_cast<std::uint8_t>(0x90 | ch);
    v[0].data = {static_cast<std::uint8_t>(pitch), 80};
    v[1].tick = static_cast<std::uint64_t>(off * 960);
    v[1].timeSec = off;
    v[1].status = static_cast<std::uint8_t>(0x80 | ch);
    v[1].data = {static_cast<std::uint8_t>(pitch), 0};
    return v;
  };
  auto track = [&](const std::string& name, int ch, std::initializer_list<int> pitches) {
    midi::SmfTrack t;
    t.name = name;
    double on = 0.0;
    for (int p : pitches) {
      for (const midi::SmfEvent& e : note(on, on + 0.4, ch, p)) t.events.push_back(e);
      on += 0.5;
    }
    return t;
  };
  midi::SmfFile f;
  f.format = 1;
  midi::SmfTrack tempo;
  midi::SmfEvent set;
  set.status = 0xFF;
  set.metaType = 0x51;
  set.data = {0x07, 0xA1, 0x20};
  tempo.events.push_back(set);
  f.tracks.push_back(tempo);
  f.tracks.push_back(track("Right Hand", 0, {72, 74, 76, 77}));
  f.tracks.push_back(track("Left Hand", 1, {48, 50, 52, 53}));
  f.tracks.push_back(track("Guitar", 2, {60, 62, 64, 65}));  // sounds with the hands: accompaniment
  for (const midi::SmfEvent& e : note(0.25, 0.3, 9, 42)) f.tracks[1].events.push_back(e);  // a hi-hat
  int left = -1;
  const midi::SmfFile part = app::pianistsPart(f, &left);
  EXPECT_EQ(left, 5);
  ASSERT_EQ(part.tracks.size(), 4u);
  EXPECT_EQ(part.tracks[0].events.size(), 1u);  // the tempo
  EXPECT_EQ(part.tracks[1].events.size(), 8u);
  EXPECT_EQ(part.tracks[2].events.size(), 8u);
  EXPECT_TRUE(part.tracks[3].events.empty());
  for (const midi::SmfEvent& e : part.tracks[1].events) EXPECT_EQ(e.status & 0x0F, 0);
  // One piano track, as a take is: all of it.
  midi::SmfFile take;
  take.tracks.push_back(track("", 0, {60, 64, 67, 72}));
  const midi::SmfFile whole = app::pianistsPart(take, &left);
  EXPECT_EQ(left, 0);
  EXPECT_EQ(whole.tracks[0].events.size(), 8u);
  // A take whose keyboard sends on channel 10: all of it too, not nothing.
  for (midi::SmfEvent& e : take.tracks[0].events) e.status = static_cast<std::uint8_t>((e.status & 0xF0) | 9);
  EXPECT_EQ(app::pianistsPart(take, &left).tracks[0].events.size(), 8u);
  EXPECT_EQ(left, 0);
}

// PianoBooster's Greensleeves has guitar, bass and drum tracks: replayed against itself it was
// judged 73 % (the accompaniment's notes taken for the player's: 1160 extra); its piano part alone
// is played right, every note.
TEST(FollowCli, AFileReplayedAgainstItselfIsPlayedWithoutItsAccompaniment) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path file = corpus / "scores/pianobooster/BoosterMusic/06-Greensleeves.mid";
  const fs::path home = freshHome();
  const CliResult r = kenban(home, "follow --piece " + file.string() + " --replay " + file.string() + " --speed 0");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("its accompaniment (1280 notes) left out"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("210 of 210 judged: 210 on time"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 extra"), std::string::npos) << r.out;
  fs::remove_all(home);
}

// --- free play -----------------------------------------------------------------------------------
TEST(FollowCli, WithoutAPieceItListensInFreePlay) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const fs::path dir = corpus / kBach;
  const fs::path home = freshHome();
  const CliResult r = kenban(home, "follow --replay " + (dir / "Shi05M.mid").string() + " --speed 2 --seconds 3");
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
TEST(FollowCli, BadInputExitsWithStatus2AndWritesNothing) {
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
      {"follow --replay /no/such.mid", "/no/such.mid"},
      {"follow --replay " + notMidi.string(), "notes.mid"},
      {"follow --piece /no/such/piece.mid --replay " + perf, "/no/such/piece.mid"},
      {"follow --replay " + perf + " --speed -1", "--speed"},
      {"follow --replay " + perf + " --speed 2000", "--speed"},
      {"follow --replay " + perf + " --from -1", "--from"},
      {"follow --speed 2 --input x", "--replay"},
      {"follow --replay " + perf + " --input x", "--input"},
      {"follow --replay " + perf + " --mode wait", "--mode wait"},
      {"follow --replay " + perf + " --mode fast", "fast"},
      {"follow --replay " + perf + " --hands three", "three"},
      {"follow --piece " + score + " --replay " + perf + " --tempo 0", "--tempo"},
      {"follow --replay " + perf + " --seconds -3", "--seconds"},
      {"follow --piece " + score + " --replay " + perf + " --loop 5 2", "--loop"},
      {"follow --piece " + score + " --replay " + perf + " --loop -1 2", "--loop"},
      {"follow --piece " + score + " --replay " + perf + " --lead-in 100", "--lead-in"},
      {"follow --piece " + score + " --replay " + perf + " --strictness some", "some"},
      {"follow --piece " + score + " --replay " + perf + " --speed 0 --sound synth", "--sound"},
      {"follow --replay " + perf + " --quiet --json", "--json"},
      {"follow --replay " + perf + " --api coreaudio", "coreaudio"},
      {"follow --piece " + score + " --replay " + perf + " --report /no/such/dir/r.json", "/no/such/dir"},
      {"follow --piece " + score + " --replay " + perf + " --report " + home.string(), "is a folder"},
      {"follow --piece " + score + " --replay " + perf + " --trace /no/such/dir/t.csv", "/no/such/dir"},
      {"follow --replay " + perf + " --trace " + (home / "t.csv").string(), "--trace"},  // free play
      {"follow --piece " + score + " --replay " + perf + " --report " + (home / "x").string() + " --trace " +
           (home / "x").string(),
       "two different files"},
      {"send " + perf + " --port x --log /no/such/dir/log.csv", "/no/such/dir"},
      {"follow", "--input"},  // no port given and none remembered
  };
  for (const Case& c : cases) {
    const CliResult r = kenban(home, c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.names), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(home / "data")) << c.args << ": wrote into the data folder";
    EXPECT_FALSE(fs::exists(home / "x")) << c.args;
    EXPECT_FALSE(fs::exists(home / "t.csv")) << c.args;
  }
  // The old name is gone.
  const CliResult old = kenban(home, "live --replay " + perf);
  EXPECT_EQ(old.status, 2) << old.out;
  fs::remove_all(home);
}

// --- stats ---------------------------------------------------------------------------------------
TEST(FollowCli, StatsSkipsADamagedFileWithAWarning) {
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
