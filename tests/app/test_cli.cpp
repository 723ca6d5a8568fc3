// The kenban executable, run as a user runs it: help, the default job, plan and eval on real files,
// bad input (exit 2, a message naming the place, no partial output), and the corpus figures.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "music/pig.h"
#include "test_support.h"

namespace kenban {
namespace {

using CliRun = test::ShellResult;  // stdout and stderr together

std::string kenbanPath() { return (test::binaryDir() / "kenban").string(); }

CliRun run(const std::string& args) { return test::runShell(kenbanPath() + " " + args + " 2>&1"); }

std::filesystem::path tempDir() {
  auto d = std::filesystem::temp_directory_path() /
           ("kenban-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(d);
  return d;
}

TEST(Cli, HelpNamesTheCommands) {
  CliRun r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("plan"), std::string::npos);
  EXPECT_NE(r.out.find("eval"), std::string::npos);
  CliRun p = run("plan --help");
  EXPECT_EQ(p.status, 0);
  for (const char* opt : {"--hand", "--cost", "--fingering", "--strict"}) {
    EXPECT_NE(p.out.find(opt), std::string::npos) << opt;
  }
}

TEST(Cli, PlanOnTheDefaultPiecePrintsTheFingeringAndASummary) {
  CliRun r = run("plan");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("BWV 846"), std::string::npos);
  EXPECT_NE(r.out.find("right hand"), std::string::npos);
  EXPECT_NE(r.out.find("left hand"), std::string::npos);
  EXPECT_NE(r.out.find("summary"), std::string::npos);
  // The first right-hand figure of bar 1 is G4 C5 E5 (the hand over C major): a textbook hand
  // plays it 1 2 4 or 1 2 5 or 1 3 5, never with a crossing.
  EXPECT_NE(r.out.find("G4:1 C5:"), std::string::npos) << r.out.substr(0, 600);
}

TEST(Cli, PlanWritesAPigFileThatReadsBackWithTheSameNotes) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto in = corpus / "fingering" / "beringer" / "pig" / "scales" / "c_major-1_fingering.txt";
  const auto out = tempDir() / "out.txt";
  CliRun r = run("plan " + in.string() + " --fingering " + out.string() + " --no-list");
  ASSERT_EQ(r.status, 0) << r.out;
  // The book's own fingering is in the input: as constraints, the plan must reproduce it.
  CliRun e = run("eval " + out.string() + " " + in.string() + " --json");
  ASSERT_EQ(e.status, 0) << e.out;
  auto j = nlohmann::json::parse(e.out);
  EXPECT_DOUBLE_EQ(j["both"]["M_gen"].get<double>(), 1.0);
  int lines = 0;
  {
    std::ifstream f(in);
    for (std::string l; std::getline(f, l);) lines += !l.empty() && l.rfind("//", 0) != 0;
  }
  EXPECT_EQ(j["notes"].get<int>(), lines);
  std::filesystem::remove_all(out.parent_path());
}

TEST(Cli, BadInputGetsStatus2AndAMessageNamingThePlace) {
  const auto dir = tempDir();
  const auto notMidi = dir / "x.mid";
  std::ofstream(notMidi) << "this is not a MIDI file";
  const auto badPig = dir / "bad.txt";
  std::ofstream(badPig) << "//Version: PianoFingering_v170101\n0\t0.0\t0.5\tC4\t64\t64\t0\t1\n"
                           "1\t0.5\t1.0\tH4\t64\t64\t0\t2\n";
  const auto badHand = dir / "hand.toml";
  std::ofstream(badHand) << "name = \"x\"\n";
  const auto badXml = dir / "bad.musicxml";
  std::ofstream(badXml) << "<?xml version=\"1.0\"?>\n<score-partwise>\n<part id=\"P1\"><measure>\n"
                           "<note><pitch><step>C</step><octave>4</octave></pitch><duration>1</duration></note>\n"
                           "</measure></part></score-partwise>\n";
  std::ofstream(dir / "x.doc") << "a letter";
  const auto zipped = dir / "zipped.mxl";
  std::ofstream(zipped) << "PK\x03\x04 not read";
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"plan " + notMidi.string(), notMidi.string()},
      {"plan " + badPig.string(), badPig.string() + ":3"},
      {"plan " + badXml.string(), badXml.string() + ":4: a <duration> before any <divisions>"},
      {"plan " + zipped.string(), zipped.string() + ": is not a readable .mxl archive"},
      {"plan " + (dir / "x.doc").string(), "unknown file type"},
      {"plan " + (dir / "missing.mid").string(), "no such file"},
      {"plan " + dir.string(), "folder"},
      {"plan --hand " + badHand.string(), badHand.string()},
      {"plan --hand no-such-preset", "no-such-preset"},
      {"plan --cost nonsense", "nonsense"},
      {"plan --frobnicate", "frobnicate"},
      {"eval " + badPig.string(), "ground truth"},
      {"eval --corpus " + (dir / "nope").string(), "not a folder"},
  };
  for (const Case& c : cases) {
    CliRun r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
  }
  // A failed run leaves no output file behind.
  const auto out = dir / "never.txt";
  CliRun r = run("plan " + notMidi.string() + " --fingering " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  std::filesystem::remove_all(dir);
}

TEST(Cli, PlanReadsMusicXmlScoresWithHandsFromTheStavesAndWrittenFingerings) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto in = corpus / "performances" / "asap" / "Bach" / "Prelude" / "bwv_846" / "xml_score.musicxml";
  CliRun r = run("plan " + in.string() + " --no-list --json");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["right"]["notes"].get<int>() + j["left"]["notes"].get<int>(), 549);
  EXPECT_EQ(j["left"]["span_violations"].get<int>(), 0);
  // A written fingering is kept, even one the plan would not choose: E4 with 5, then F4 G4.
  const auto dir = tempDir();
  const auto fingered = dir / "fingered.musicxml";
  std::ofstream(fingered) << "<score-partwise><part-list><score-part id=\"P\"><part-name>RH</part-name></score-part>"
                             "</part-list><part id=\"P\"><measure><attributes><divisions>1</divisions></attributes>"
                             "<note><pitch><step>E</step><octave>4</octave></pitch><duration>1</duration><notations>"
                             "<technical><fingering>5</fingering></technical></notations></note>"
                             "<note><pitch><step>F</step><octave>4</octave></pitch><duration>1</duration></note>"
                             "<note><pitch><step>G</step><octave>4</octave></pitch><duration>1</duration></note>"
                             "</measure></part></score-partwise>";
  CliRun free = run("plan " + fingered.string() + " --json");
  ASSERT_EQ(free.status, 0) << free.out;
  EXPECT_EQ(nlohmann::json::parse(free.out)["fingers"][0].get<int>(), 5) << free.out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, PlanReadsRealMidiFilesWithHandsFromTracks) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto in = corpus / "scores" / "piano-midi.de" / "bach_846.mid";
  CliRun r = run("plan " + in.string() + " --no-list --json");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["right"]["notes"].get<int>(), 100);
  EXPECT_GT(j["left"]["notes"].get<int>(), 100);
  EXPECT_EQ(j["right"]["span_violations"].get<int>(), 0);
  EXPECT_EQ(j["left"]["span_violations"].get<int>(), 0);
  for (int f : j["fingers"]) {
    EXPECT_GE(f, 0);
    EXPECT_LE(f, 5);
  }
}

// prelude.mid's left-hand tenths: where the right hand is free beside them (F2-C3-A3 under the
// right hand's C4+G4 at 5.254 s), it takes the top note, and the plan says so; where it plays far
// above (C5+E6 over A3-E4-C5 at 52.799 s), the left hand keeps it and rolls the chord from the
// bottom, 35 ms a key. A PIG file keeps its hands and times.
TEST(Cli, PlanGivesTheOtherHandTheTopOfATenthItCanTake) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto in = corpus / "scores" / "piano-midi.de" / "prelude.mid";
  CliRun r = run("plan " + in.string() + " --no-list --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const std::vector<int> taken = j["taken_by_other_hand"].get<std::vector<int>>();
  const std::filesystem::path dir = tempDir();
  const std::filesystem::path pig = dir / "prelude_fingering.txt";
  ASSERT_EQ(run("plan " + in.string() + " --no-list --fingering " + pig.string()).status, 0);
  const Result<Piece> planned = loadPig(pig);
  ASSERT_TRUE(planned) << planned.error().toString();
  auto handAt = [&](int pitch, double on) {
    for (const Note& n : planned->notes) {
      if (n.pitch == pitch && std::abs(n.onsetSec - on) < 0.002) return n.hand;
    }
    return Hand::Unknown;
  };
  EXPECT_EQ(handAt(57, 5.254), Hand::Right);  // A3
  EXPECT_EQ(handAt(48, 5.254), Hand::Left);   // C3
  EXPECT_EQ(handAt(57, 52.799), Hand::Left);  // A3, then E4 and C5 rolled, under the right hand's C5+E6
  EXPECT_EQ(handAt(64, 52.834), Hand::Left);
  EXPECT_EQ(handAt(72, 52.869), Hand::Left);
  EXPECT_EQ(handAt(72, 52.799), Hand::Unknown);
  EXPECT_GE(taken.size(), 5u);
  EXPECT_LE(taken.size(), 20u);
  // The rolled chords, each bottom first, among them A3-E4-C5.
  bool found = false;
  for (const auto& c : j["rolled"]) {
    std::vector<int> pitches;
    for (int i : c) pitches.push_back(planned->notes.at(static_cast<std::size_t>(i)).pitch);
    found = found || pitches == std::vector<int>{57, 64, 72};
  }
  EXPECT_TRUE(found) << j["rolled"].dump();
  CliRun text = run("plan " + in.string() + " --no-list");
  EXPECT_NE(text.out.find("notes taken by the other hand"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("left hand at 52.799 s: A3 E4 C5"), std::string::npos) << text.out;
  // The same notes as a PIG file (hands given) stay where the file puts them.
  CliRun again = run("plan " + pig.string() + " --no-list --json");
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_TRUE(nlohmann::json::parse(again.out)["taken_by_other_hand"].empty());
  EXPECT_TRUE(nlohmann::json::parse(again.out)["rolled"].empty());
  std::filesystem::remove_all(dir);
}

// The figures the textbook corpus must reach (M_high, both hands, mean over pieces).
TEST(Cli, BeringerTextbookFingeringsReachTheirFigures) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto dir = corpus / "fingering" / "beringer" / "pig";
  CliRun r = run("eval --corpus " + dir.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out.substr(0, 2000);
  auto j = nlohmann::json::parse(r.out);
  const double scales = j["groups"]["scales"]["both"]["M_high"].get<double>();
  const double arpeggios = j["groups"]["arpeggios"]["both"]["M_high"].get<double>();
  const double broken = j["groups"]["broken_chords"]["both"]["M_high"].get<double>();
  EXPECT_GE(scales, 0.90);
  EXPECT_GE(arpeggios, 0.85);
  EXPECT_GE(broken, 0.90);
  EXPECT_EQ(j["groups"]["scales"]["pieces"].get<int>(), 9);
  EXPECT_EQ(j["groups"]["arpeggios"]["pieces"].get<int>(), 47);
  EXPECT_EQ(j["groups"]["broken_chords"]["pieces"].get<int>(), 23);
}

}  // namespace
}  // namespace kenban

namespace kenban {
namespace {

TEST(CliMotion, MotionCsvHasTheNamedColumnsAndAFrameRowPerHand) {
  KENBAN_REQUIRE_CORPUS(corpus);
  const auto in = corpus / "scores/pianobooster/BeginnerCourse/01-StartWithMiddleC.mid";
  const auto dir = tempDir();
  const auto csv = dir / "m.csv", js = dir / "m.json", rep = dir / "r.json";
  CliRun r = run("plan " + in.string() + " --no-list --motion " + csv.string() + " --fps 60");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(csv);
  std::string header;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("time_s,hand,hand_x_mm,hand_y_mm,hand_z_mm,yaw_deg,pitch_deg,roll_deg,f1_j0_deg", 0), 0u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 27);
  EXPECT_NE(header.find("f5_j3_deg"), std::string::npos);
  int rows = 0, right = 0;
  for (std::string l; std::getline(f, l);) {
    ++rows;
    right += l.find(",right,") != std::string::npos;
  }
  EXPECT_GT(rows, 0);
  EXPECT_EQ(rows, 2 * right);  // both hands have notes, one row each per frame

  CliRun j = run("plan " + in.string() + " --no-list --motion " + js.string() + " --check --report " + rep.string());
  ASSERT_EQ(j.status, 0) << j.out;
  EXPECT_NE(j.out.find("key-press accuracy"), std::string::npos);
  auto motion = nlohmann::json::parse(test::readText(js));
  EXPECT_EQ(motion["fps"].get<double>(), 120.0);
  EXPECT_EQ(motion["parameters"].size(), 26u);
  EXPECT_EQ(motion["hand_model"], "adult-medium");
  EXPECT_EQ(motion["right"]["frames"][0].size(), 27u);
  auto report = nlohmann::json::parse(test::readText(rep));
  EXPECT_DOUBLE_EQ(report["key_press_accuracy"].get<double>(), 1.0);
  EXPECT_EQ(report["joint_limit_violations"].get<int>(), 0);
  EXPECT_EQ(report["nonfinite_frames"].get<int>(), 0);
  std::filesystem::remove_all(dir);
}

TEST(CliMotion, BadMotionArgumentsGetStatus2AndWriteNothing) {
  const auto dir = tempDir();
  const auto txt = dir / "m.txt", csv = dir / "m.csv", rep = dir / "r.json";
  struct Case {
    std::string args, needle;
    std::filesystem::path mustNotExist;
  };
  const Case cases[] = {
      {"plan --motion " + txt.string(), ".csv or .json", txt},
      {"plan --motion " + csv.string() + " --fps 0", "--fps", csv},
      {"plan --motion " + csv.string() + " --fps abc", "fps", csv},
      {"plan --report " + rep.string(), "--report needs --check", rep},
  };
  for (const Case& c : cases) {
    CliRun r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(c.mustNotExist)) << c.args;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kenban
