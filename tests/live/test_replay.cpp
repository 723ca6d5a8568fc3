// The replay source: a MIDI file played into the event ring at its wall-clock times, with speed
// and start offset; stopped promptly, leaving no note sounding.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "jack_server.h"
#include "live_test_util.h"
#include "midi_io/live_input.h"
#include "midi_io/replay.h"

namespace kenban::midi {
namespace {

namespace fs = std::filesystem;

std::vector<MidiEvent> drainUntil(EventRing& ring, const ReplaySource& replay, std::chrono::seconds limit) {
  std::vector<MidiEvent> got;
  std::vector<MidiEvent> batch(256);
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    const std::size_t n = ring.popInto(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + static_cast<std::ptrdiff_t>(n));
    if (n == 0) {
      if (replay.finished() && ring.sizeApprox() == 0) break;
      if (std::chrono::steady_clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  return got;
}

TEST(Replay, PlaysEveryMessageAtItsTime) {
  const fs::path dir = test::freshTempDir("replay");
  const std::vector<test::FileMessage> file = test::writeGeneratedSmf(dir / "g.mid", 40);
  Result<SmfFile> smf = readSmfFile(dir / "g.mid");
  ASSERT_TRUE(smf) << smf.error().toString();
  EventRing ring(4096);
  ReplaySource replay(ring, 9);
  const double speed = 2.0;
  const std::int64_t start = LiveInput::nowNs() + 20'000'000;
  ASSERT_TRUE(replay.start(smf.value(), {speed, 0.0}, start));
  const std::vector<MidiEvent> got = drainUntil(ring, replay, std::chrono::seconds(10));
  ASSERT_EQ(got.size(), file.size());
  std::vector<double> arrived, expected;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].size, file[i].bytes.size());
    for (std::size_t k = 0; k < file[i].bytes.size(); ++k) ASSERT_EQ(got[i].bytes[k], file[i].bytes[k]) << i;
    EXPECT_EQ(got[i].sourceId, 9);
    arrived.push_back((got[i].timeNs - start) / 1e9);
    expected.push_back(file[i].timeSec / speed);
  }
  // Absolute: each message is pushed at (or just after) its time, never before it.
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_GE(arrived[i], expected[i] - 1e-6) << i;
  const test::TimingErrors t = test::timingErrors(arrived, expected);
  std::cout << "[ measured ] replay into the ring at speed 2: " << t.count << " intervals, median error "
            << t.medianMs << " ms, 90th percentile " << t.p90Ms << " ms, max " << t.maxMs << " ms\n";
  EXPECT_LT(t.medianMs, 2.0);
  EXPECT_LT(t.p90Ms, 10.0);
  EXPECT_LT(t.maxMs, 100.0);  // a sanity bound: a loaded machine wakes a thread late now and then
  fs::remove_all(dir);
}

TEST(Replay, StartOffsetSkipsEarlierNotesButKeepsThePedal) {
  SmfFile f;
  f.format = 0;
  f.division = 480;  // 960 ticks a second
  f.tracks.resize(1);
  auto add = [&](std::uint64_t tick, std::uint8_t s, std::uint8_t a, std::uint8_t b) {
    SmfEvent e;
    e.tick = tick;
    e.timeSec = tick / 960.0;
    e.status = s;
    e.data = {a, b};
    f.tracks[0].events.push_back(e);
  };
  add(0, 0xB0, 64, 127);    // pedal down before the offset
  add(0, 0x90, 60, 80);     // a note begun before the offset ...
  add(1920, 0x80, 60, 0);   // ... released after it: its release is not sent
  add(1440, 0x90, 62, 70);  // before the offset
  add(1500, 0x80, 62, 0);
  add(1920, 0x90, 64, 90);  // 2.0 s
  add(2880, 0x80, 64, 0);   // 3.0 s
  std::stable_sort(f.tracks[0].events.begin(), f.tracks[0].events.end(),
                   [](const SmfEvent& a, const SmfEvent& b) { return a.tick < b.tick; });
  const std::vector<TimedMessage> s = buildReplaySchedule(f, {2.0, 1.6});
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].bytes, (std::vector<std::uint8_t>{0xB0, 64, 127}));
  EXPECT_EQ(s[0].offsetNs, 0);
  EXPECT_EQ(s[1].bytes, (std::vector<std::uint8_t>{0x90, 64, 90}));
  EXPECT_EQ(s[1].offsetNs, 200'000'000);  // (2.0 - 1.6) / 2
  EXPECT_EQ(s[2].offsetNs, 700'000'000);
  EXPECT_FALSE(checkReplayOptions({0.0, 0.0}));
  EXPECT_FALSE(checkReplayOptions({1.0, -1.0}));
  EXPECT_TRUE(checkReplayOptions({0.5, 3.0}));
}

TEST(Replay, StopsPromptlyAndReleasesSoundingNotes) {
  const fs::path dir = test::freshTempDir("replay-stop");
  // Long notes far apart: after 150 ms one note sounds and the next is seconds away.
  SmfFile f;
  f.format = 0;
  f.division = 480;
  f.tracks.resize(1);
  for (int i = 0; i < 5; ++i) {
    SmfEvent on, off;
    on.tick = static_cast<std::uint64_t>(i) * 9600;
    on.timeSec = i * 10.0;
    on.status = 0x90;
    on.data = {static_cast<std::uint8_t>(60 + i), 100};
    off = on;
    off.tick += 9000;
    off.timeSec += 9.375;
    off.status = 0x80;
    off.data[1] = 0;
    f.tracks[0].events.push_back(on);
    f.tracks[0].events.push_back(off);
  }
  EventRing ring(64);
  ReplaySource replay(ring);
  ASSERT_TRUE(replay.start(f, {}, LiveInput::nowNs()));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_FALSE(replay.finished());
  const auto t0 = std::chrono::steady_clock::now();
  replay.stop();
  const double stopMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ measured ] replay stopped in " << stopMs << " ms\n";
  EXPECT_LT(stopMs, 50.0);
  EXPECT_TRUE(replay.finished());
  MidiEvent a, b, c;
  ASSERT_TRUE(ring.tryPop(a));
  ASSERT_TRUE(ring.tryPop(b));
  EXPECT_FALSE(ring.tryPop(c));
  EXPECT_TRUE(a.isNoteOn());
  EXPECT_TRUE(b.isNoteOff());
  EXPECT_EQ(b.bytes[1], 60);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kenban::midi
