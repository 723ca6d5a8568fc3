// Helpers shared by the live MIDI tests: generated MIDI files and timing statistics.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "midi_io/smf.h"

namespace kenban::test {

// One message of a generated file, at its time in seconds.
struct FileMessage {
  double timeSec;
  std::vector<std::uint8_t> bytes;
};

// A single-track file at 120 bpm, 480 ticks per quarter (960 ticks a second): `noteCount` notes
// with uneven inter-onset times (30 to 110 ms), chords now and then, velocities 20..120, written
// to `path`. Returns its messages in file order.
inline std::vector<FileMessage> writeGeneratedSmf(const std::filesystem::path& path, int noteCount,
                                                  unsigned seed = 7, int minGapTicks = 29,
                                                  int gapSpanTicks = 77, std::uint64_t firstTick = 96) {
  std::mt19937 rng(seed);
  struct Pending {
    std::uint64_t tick;
    int order;  // releases before presses at one tick
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Pending> all;
  std::uint64_t tick = firstTick;
  for (int i = 0; i < noteCount;) {
    const int chord = (rng() % 5 == 0) ? 2 + static_cast<int>(rng() % 2) : 1;
    for (int k = 0; k < chord && i < noteCount; ++k, ++i) {
      const std::uint8_t pitch = static_cast<std::uint8_t>(48 + (rng() % 36));
      const std::uint8_t vel = static_cast<std::uint8_t>(20 + (rng() % 101));
      const std::uint64_t len = 20 + rng() % 80;
      all.push_back({tick, 1, {0x90, pitch, vel}});
      all.push_back({tick + len, 0, {0x80, pitch, 0}});
    }
    tick += static_cast<std::uint64_t>(minGapTicks) + rng() % static_cast<unsigned>(gapSpanTicks);
  }
  std::stable_sort(all.begin(), all.end(), [](const Pending& a, const Pending& b) {
    return a.tick != b.tick ? a.tick < b.tick : a.order < b.order;
  });
  midi::SmfFile f;
  f.format = 0;
  f.division = 480;
  f.tracks.resize(1);
  midi::SmfEvent tempo;
  tempo.status = 0xFF;
  tempo.metaType = 0x51;
  tempo.data = {0x07, 0xA1, 0x20};  // 500000 us per quarter
  f.tracks[0].events.push_back(tempo);
  std::vector<FileMessage> out;
  for (const Pending& p : all) {
    midi::SmfEvent e;
    e.tick = p.tick;
    e.status = p.bytes[0];
    e.data.assign(p.bytes.begin() + 1, p.bytes.end());
    f.tracks[0].events.push_back(e);
    out.push_back({static_cast<double>(p.tick) / 960.0, p.bytes});
  }
  const std::vector<std::uint8_t> bytes = midi::writeSmf(f);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return out;
}

struct TimingErrors {
  double medianMs = 0, p90Ms = 0, maxMs = 0;
  std::size_t count = 0;
};

// Inter-onset timing: each interval between successive arrivals against the same interval in the
// file (a chord's notes have interval 0). One late note spoils two intervals, not all that follow.
inline TimingErrors timingErrors(const std::vector<double>& arrivedSec,
                                 const std::vector<double>& expectedSec) {
  TimingErrors t;
  const std::size_t n = std::min(arrivedSec.size(), expectedSec.size());
  if (n < 2) return t;
  std::vector<double> err;
  for (std::size_t i = 1; i < n; ++i) {
    err.push_back(std::abs((arrivedSec[i] - arrivedSec[i - 1]) - (expectedSec[i] - expectedSec[i - 1])) *
                  1000.0);
  }
  std::sort(err.begin(), err.end());
  t.count = err.size();
  t.medianMs = err[err.size() / 2];
  t.p90Ms = err[err.size() * 9 / 10];
  t.maxMs = err.back();
  return t;
}

}  // namespace kenban::test
