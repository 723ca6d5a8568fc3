// Replay of a Standard MIDI File as a live source (see replay.h).
// Sections: the schedule, the replay thread.
#include "midi_io/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <system_error>

namespace kenban::midi {

namespace {

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::uint8_t> messageBytes(const SmfEvent& e) {
  std::vector<std::uint8_t> b;
  if (e.status >= 0x80 && e.status < 0xF0) {
    const std::size_t need = (e.status & 0xE0) == 0xC0 ? 1 : 2;
    b.push_back(e.status);
    for (std::size_t i = 0; i < need; ++i) b.push_back(i < e.data.size() ? (e.data[i] & 0x7F) : 0);
  } else if (e.status == 0xF0) {
    b.push_back(0xF0);
    b.insert(b.end(), e.data.begin(), e.data.end());
  }
  return b;
}

}  // namespace

// --- the schedule ------------------------------------------------------------------------------
Status checkReplayOptions(const ReplayOptions& o) {
  if (!(std::isfinite(o.speed) && o.speed > 0.0 && o.speed <= 1000.0)) {
    return Status::error("the speed must be above 0 and at most 1000");
  }
  if (!(std::isfinite(o.fromSec) && o.fromSec >= 0.0)) {
    return Status::error("the start offset must be 0 seconds or more");
  }
  return {};
}

std::vector<TimedMessage> buildReplaySchedule(const SmfFile& file, const ReplayOptions& options) {
  struct Item {
    double timeSec;
    std::size_t track, index;
    const SmfEvent* event;
  };
  std::vector<Item> items;
  for (std::size_t t = 0; t < file.tracks.size(); ++t) {
    const auto& events = file.tracks[t].events;
    for (std::size_t i = 0; i < events.size(); ++i) {
      const std::uint8_t s = events[i].status;
      if ((s >= 0x80 && s < 0xF0) || s == 0xF0) items.push_back({events[i].timeSec, t, i, &events[i]});
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    if (a.timeSec != b.timeSec) return a.timeSec < b.timeSec;
    if (a.track != b.track) return a.track < b.track;
    return a.index < b.index;
  });

  const double speed = options.speed > 0.0 ? options.speed : 1.0;
  const double from = std::max(0.0, options.fromSec);
  std::vector<TimedMessage> out;
  // State chased up to `from`: controllers and programs, and the notes begun before it.
  int controller[16][128];
  int program[16];
  std::fill(&controller[0][0], &controller[0][0] + 16 * 128, -1);
  std::fill(program, program + 16, -1);
  int skippedOn[16][128] = {};
  bool chased = from <= 0.0;
  auto emitChase = [&] {
    for (int ch = 0; ch < 16; ++ch) {
      if (program[ch] >= 0) {
        out.push_back({0, {static_cast<std::uint8_t>(0xC0 | ch), static_cast<std::uint8_t>(program[ch])}});
      }
      for (int c = 0; c < 128; ++c) {
        if (controller[ch][c] >= 0) {
          out.push_back({0,
                         {static_cast<std::uint8_t>(0xB0 | ch), static_cast<std::uint8_t>(c),
                          static_cast<std::uint8_t>(controller[ch][c])}});
        }
      }
    }
    chased = true;
  };
  for (const Item& it : items) {
    std::vector<std::uint8_t> b = messageBytes(*it.event);
    if (b.empty()) continue;
    const int kind = b[0] & 0xF0, ch = b[0] & 0x0F;
    if (it.timeSec < from) {
      if (kind == 0xB0) controller[ch][b[1]] = b[2];
      if (kind == 0xC0) program[ch] = b[1];
      if (kind == 0x90 && b[2] > 0) ++skippedOn[ch][b[1]];
      if ((kind == 0x80 || (kind == 0x90 && b[2] == 0)) && skippedOn[ch][b[1]] > 0) --skippedOn[ch][b[1]];
      continue;
    }
    if (!chased) emitChase();
    if ((kind == 0x80 || (kind == 0x90 && b[2] == 0)) && skippedOn[ch][b[1]] > 0) {
      --skippedOn[ch][b[1]];  // the release of a note that was never sent
      continue;
    }
    const double offsetSec = (it.timeSec - from) / speed;
    out.push_back({static_cast<std::int64_t>(std::llround(offsetSec * 1e9)), std::move(b)});
  }
  return out;
}

// --- the replay thread -------------------------------------------------------------------------
Status ReplaySource::start(const SmfFile& file, const ReplayOptions& options, std::int64_t startNs) {
  stop();
  if (Status s = checkReplayOptions(options); !s) return s;
  schedule_ = buildReplaySchedule(file, options);
  startNs_ = startNs;
  virtualClock_ = options.virtualClock;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopRequested_ = false;
  }
  std::memset(sounding_, 0, sizeof sounding_);
  pushed_.store(0, std::memory_order_relaxed);
  finished_.store(false, std::memory_order_release);
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::system_error& e) {
    finished_.store(true, std::memory_order_release);
    return Status::error(std::string("replay: cannot start its thread: ") + e.what());
  }
  return {};
}

void ReplaySource::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopRequested_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ReplaySource::run() {
  using Clock = std::chrono::steady_clock;
  std::int64_t lastNs = startNs_;
  for (const TimedMessage& m : schedule_) {
    std::int64_t now = 0;
    if (virtualClock_) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stopRequested_) break;
      }
      now = startNs_ + m.offsetNs;
    } else {
      const Clock::time_point due{std::chrono::nanoseconds(startNs_ + m.offsetNs)};
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (wake_.wait_until(lock, due, [this] { return stopRequested_; })) break;
      }
      now = steadyNowNs();
    }
    lastNs = std::max(lastNs, now);
    MidiEvent e;
    if (normaliseMessage(m.bytes.data(), m.bytes.size(), now, sourceId_, e) != Normalised::Kept) continue;
    if (e.isNoteOn()) {
      std::uint8_t& n = sounding_[e.channel()][e.bytes[1] & 0x7F];
      if (n < 255) ++n;
    } else if (e.isNoteOff()) {
      std::uint8_t& n = sounding_[e.channel()][e.bytes[1] & 0x7F];
      if (n > 0) --n;
    }
    if (!push(e)) break;
  }
  releaseSounding(virtualClock_ ? lastNs : steadyNowNs());
  finished_.store(true, std::memory_order_release);
}

bool ReplaySource::push(const MidiEvent& e) {
  if (virtualClock_) {
    // Only this thread pushes, so the size seen here never overstates the room there is.
    while (ring_.sizeApprox() >= ring_.capacity()) {
      std::unique_lock<std::mutex> lock(mutex_);
      if (wake_.wait_for(lock, std::chrono::microseconds(200), [this] { return stopRequested_; })) return false;
    }
  }
  if (ring_.tryPush(e)) pushed_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void ReplaySource::releaseSounding(std::int64_t nowNs) {
  for (int ch = 0; ch < 16; ++ch) {
    for (int p = 0; p < 128; ++p) {
      for (; sounding_[ch][p] > 0; --sounding_[ch][p]) {
        const unsigned char off[3] = {static_cast<unsigned char>(0x80 | ch), static_cast<unsigned char>(p),
                                      0};
        MidiEvent e;
        normaliseMessage(off, 3, nowNs, sourceId_, e);
        push(e);  // on a virtual clock after a stop: pushed only where there is room
      }
    }
  }
}

}  // namespace kenban::midi
