// Take recording: the journal on disk, the SMF at the end of a take, recovery after a kill
// (a forked child SIGKILLed mid-take), a torn last record, and the sync cadence.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "midi_io/smf.h"
#include "midi_io/take_journal.h"

namespace kenban::midi {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kStartNs = 5'000'000'000;  // any steady-clock origin

fs::path freshDir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("kenban-journal-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

MidiEvent message(std::int64_t timeNs, std::uint8_t a, std::uint8_t b, std::uint8_t c) {
  const unsigned char m[3] = {a, b, c};
  MidiEvent e;
  normaliseMessage(m, (a & 0xE0) == 0xC0 ? 2 : 3, timeNs, 1, e);
  return e;
}

struct WrittenNote {
  int pitch, velocity;
  double onsetSec, offsetSec;
};

// A deterministic little performance: notes with note-offs (some as note-on velocity 0), pedal.
std::vector<MidiEvent> performance(std::vector<WrittenNote>& notes, int count) {
  std::mt19937 rng(42);
  std::vector<MidiEvent> events;
  std::int64_t t = kStartNs + 20'000'000;
  events.push_back(message(t, 0xB0, 64, 127));
  for (int i = 0; i < count; ++i) {
    const int pitch = 40 + static_cast<int>(rng() % 48);
    const int vel = 10 + static_cast<int>(rng() % 110);
    const std::int64_t len = 30'000'000 + static_cast<std::int64_t>(rng() % 40) * 1'000'000;
    events.push_back(message(t, 0x90, static_cast<std::uint8_t>(pitch), static_cast<std::uint8_t>(vel)));
    events.push_back(i % 2 ? message(t + len, 0x90, static_cast<std::uint8_t>(pitch), 0)
                           : message(t + len, 0x80, static_cast<std::uint8_t>(pitch), 64));
    notes.push_back({pitch, vel, (t - kStartNs) / 1e9, (t + len - kStartNs) / 1e9});
    t += len + 7'000'000;
  }
  events.push_back(message(t, 0xB0, 64, 0));
  return events;
}

// The notes of a take file must be the notes played: same pitch and velocity, times within a tick.
void expectSameNotes(const fs::path& midi, const std::vector<WrittenNote>& written) {
  Result<SmfFile> f = readSmfFile(midi, SmfMode::Strict);
  ASSERT_TRUE(f) << f.error().toString();
  const Piece p = smfToPiece(f.value());
  ASSERT_EQ(p.notes.size(), written.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < written.size(); ++i) {
    EXPECT_EQ(p.notes[i].pitch, written[i].pitch) << i;
    EXPECT_EQ(p.notes[i].velocity, written[i].velocity) << i;
    worst = std::max({worst, std::abs(p.notes[i].onsetSec - written[i].onsetSec),
                      std::abs(p.notes[i].offsetSec - written[i].offsetSec)});
  }
  EXPECT_LT(worst, 0.0006);  // 960 ticks per quarter at 120 bpm: about 0.52 ms a tick
  ASSERT_EQ(p.pedals.size(), 2u);
  EXPECT_EQ(p.pedals[0].value, 127);
  EXPECT_EQ(p.pedals[1].value, 0);
}

TEST(TakeJournal, FinishedTakeBecomesAMidiFileAndTheJournalGoes) {
  const fs::path dir = freshDir("finish");
  std::vector<WrittenNote> notes;
  const std::vector<MidiEvent> events = performance(notes, 40);
  TakeJournal j;
  ASSERT_TRUE(j.open(dir / "takes", kStartNs));
  ASSERT_TRUE(fs::exists(j.journalPath()));
  for (std::size_t i = 0; i < events.size(); i += 5) {
    const std::size_t n = std::min<std::size_t>(5, events.size() - i);
    ASSERT_TRUE(j.append(std::span(events).subspan(i, n), events[i].timeNs));
  }
  EXPECT_EQ(j.eventCount(), events.size());
  const fs::path journal = j.journalPath();
  Result<fs::path> midi = j.finish();
  ASSERT_TRUE(midi) << midi.error().toString();
  EXPECT_EQ(midi.value().parent_path(), dir / "takes");
  EXPECT_EQ(midi.value().extension(), ".mid");
  EXPECT_FALSE(fs::exists(journal));
  expectSameNotes(midi.value(), notes);
  // Nothing is left behind but the take.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "takes")) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

// A child process journals a take and is killed with SIGKILL before it can finish it; the next
// start recovers the journal into a MIDI file with every note the child appended.
TEST(TakeJournal, TakeOfAKilledProcessIsRecovered) {
  const fs::path dir = freshDir("kill");
  std::vector<WrittenNote> notes;
  const std::vector<MidiEvent> events = performance(notes, 60);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    TakeJournal j;
    if (!j.open(dir, kStartNs)) ::_exit(3);
    for (const MidiEvent& e : events) {
      if (!j.append(e, e.timeNs)) ::_exit(4);
    }
    ::kill(::getpid(), SIGKILL);  // mid-take: no finish(), no destructor
    ::_exit(5);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  const RecoveryReport report = recoverTakes(dir);
  ASSERT_TRUE(report.problems.empty()) << report.problems.front();
  ASSERT_EQ(report.recovered.size(), 1u);
  const RecoveredTake& r = report.recovered[0];
  EXPECT_EQ(r.events, events.size());
  EXPECT_EQ(r.ignoredBytes, 0u);
  EXPECT_FALSE(fs::exists(r.journal));
  ASSERT_TRUE(fs::exists(r.midi));
  expectSameNotes(r.midi, notes);
  ASSERT_EQ(report.lines().size(), 1u);
  EXPECT_NE(report.lines()[0].find(r.midi.string()), std::string::npos) << report.lines()[0];
  std::cout << "[ measured ] " << report.lines()[0] << "\n";
  // A second start finds nothing more to recover.
  EXPECT_TRUE(recoverTakes(dir).recovered.empty());
  fs::remove_all(dir);
}

TEST(TakeJournal, TornLastRecordIsTolerated) {
  const fs::path dir = freshDir("torn");
  std::vector<WrittenNote> notes;
  const std::vector<MidiEvent> events = performance(notes, 10);
  fs::path journal;
  {
    TakeJournal j;
    ASSERT_TRUE(j.open(dir, kStartNs));
    ASSERT_TRUE(j.append(events, kStartNs));
    journal = j.journalPath();
  }  // closed unfinished, as after a crash
  // Half a record more: a write torn by the crash.
  {
    std::ofstream out(journal, std::ios::binary | std::ios::app);
    const char partial[13] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
    out.write(partial, sizeof partial);
  }
  Result<JournalContents> c = readJournal(journal);
  ASSERT_TRUE(c) << c.error().toString();
  EXPECT_EQ(c->events.size(), events.size());
  EXPECT_EQ(c->ignoredBytes, 13u);
  EXPECT_EQ(c->startNs, kStartNs);

  // A damaged last full record (torn inside it) ends the journal there.
  {
    std::fstream f(journal, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(kJournalHeaderSize + (events.size() - 1) * kJournalRecordSize + 3));
    f.put(static_cast<char>(0x5A));
  }
  c = readJournal(journal);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->events.size(), events.size() - 1);
  EXPECT_EQ(c->ignoredBytes, kJournalRecordSize + 13);

  const RecoveryReport report = recoverTakes(dir);
  ASSERT_EQ(report.recovered.size(), 1u);
  EXPECT_EQ(report.recovered[0].events, events.size() - 1);
  EXPECT_TRUE(fs::exists(report.recovered[0].midi));
  fs::remove_all(dir);
}

TEST(TakeJournal, NotAJournalIsReportedAndKept) {
  const fs::path dir = freshDir("bad");
  const fs::path bad = dir / "take-bad.kbj";
  std::ofstream(bad) << "this is not a journal";
  const RecoveryReport report = recoverTakes(dir);
  EXPECT_TRUE(report.recovered.empty());
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_NE(report.problems[0].find("take-bad.kbj"), std::string::npos);
  EXPECT_TRUE(fs::exists(bad));
  EXPECT_TRUE(recoverTakes(dir / "absent").recovered.empty());
  fs::remove_all(dir);
}

TEST(TakeJournal, TakeInProgressIsNotRecovered) {
  const fs::path dir = freshDir("live");
  TakeJournal j;
  ASSERT_TRUE(j.open(dir, kStartNs));
  ASSERT_TRUE(j.append(message(kStartNs + 1000, 0x90, 60, 80), kStartNs + 1000));
  const RecoveryReport report = recoverTakes(dir);
  EXPECT_TRUE(report.recovered.empty());
  EXPECT_TRUE(report.problems.empty());
  EXPECT_TRUE(fs::exists(j.journalPath()));
  ASSERT_TRUE(j.finish());
  fs::remove_all(dir);
}

// Data reaches the disk at least every 100 ms while events come, and poll() syncs the last ones.
TEST(TakeJournal, SyncsEveryHundredMilliseconds) {
  const fs::path dir = freshDir("sync");
  TakeJournal j;
  ASSERT_TRUE(j.open(dir, kStartNs));
  for (int ms = 1; ms <= 1000; ms += 10) {
    const std::int64_t t = kStartNs + ms * 1'000'000LL;
    ASSERT_TRUE(j.append(message(t, 0x90, 60, 80), t));
  }
  EXPECT_GE(j.syncCount(), 9u);
  EXPECT_LE(j.syncCount(), 10u);
  const std::size_t before = j.syncCount();
  ASSERT_TRUE(j.poll(kStartNs + 1'200'000'000LL));  // no events, but pending data: synced
  EXPECT_EQ(j.syncCount(), before + 1);
  ASSERT_TRUE(j.poll(kStartNs + 1'400'000'000LL));  // nothing pending: no sync
  EXPECT_EQ(j.syncCount(), before + 1);
  ASSERT_TRUE(j.finish());
  fs::remove_all(dir);
}

TEST(TakeJournal, OnlyWhatAFileCanHoldGoesIntoTheMidiFile) {
  std::vector<MidiEvent> events;
  events.push_back(message(kStartNs + 1'000'000, 0x90, 60, 80));
  const unsigned char start = 0xFA, gm[6] = {0xF0, 0x7E, 0x7F, 0x09, 0x01, 0xF7};
  std::vector<unsigned char> longSysex(40, 0x22);
  longSysex.front() = 0xF0;
  longSysex.back() = 0xF7;
  MidiEvent e;
  normaliseMessage(&start, 1, kStartNs + 2'000'000, 1, e);
  events.push_back(e);
  normaliseMessage(gm, 6, kStartNs + 3'000'000, 1, e);
  events.push_back(e);
  normaliseMessage(longSysex.data(), longSysex.size(), kStartNs + 4'000'000, 1, e);
  events.push_back(e);
  events.push_back(message(kStartNs + 5'000'000, 0xC0, 5, 0));
  events.push_back(message(kStartNs - 9'000'000, 0x80, 60, 0));  // before the start: at 0
  const SmfFile f = eventsToSmf(events, kStartNs);
  Result<SmfFile> back = readSmf(writeSmf(f), {SmfMode::Strict, "take"});
  ASSERT_TRUE(back) << back.error().toString();
  std::vector<std::uint8_t> statuses;
  for (const SmfEvent& x : back->tracks[0].events) {
    if (x.status != 0xFF) statuses.push_back(x.status);
  }
  EXPECT_EQ(statuses, (std::vector<std::uint8_t>{0x80, 0x90, 0xF0, 0xC0}));
}

}  // namespace
}  // namespace kenban::midi
