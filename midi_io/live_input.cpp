// Live MIDI input through RtMidi (see live_input.h).
// Sections: the callback, start and stop, rescans and (re)connection.
#include "midi_io/live_input.h"

#include <chrono>
#include <exception>

#include "midi_io/rtmidi_detail.h"

namespace kenban::midi {

const char* inputStateName(InputState s) {
  switch (s) {
    case InputState::Closed: return "closed";
    case InputState::Waiting: return "waiting";
    case InputState::Connected: return "connected";
    case InputState::Lost: return "lost";
  }
  return "?";
}

// --- the callback ------------------------------------------------------------------------------
// Counters are written by the callback thread only and read by the control thread, so relaxed
// atomics suffice; they sit on their own cache line, away from the control thread's data.
struct alignas(kCacheLine) LiveInput::Shared {
  EventRing* ring = nullptr;
  std::uint16_t sourceId = 0;
  std::atomic<std::uint64_t> pushed{0};
  std::atomic<std::uint64_t> activeSensing{0};
  std::atomic<std::uint64_t> clock{0};
  std::atomic<std::uint64_t> truncated{0};
  std::atomic<std::uint64_t> malformed{0};

  static void bump(std::atomic<std::uint64_t>& c) {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);  // one writer
  }

  // RtMidi's callback: runs on the MIDI thread. Never allocates, locks, throws or prints.
  static void onMessage(double, std::vector<unsigned char>* message, void* user) noexcept {
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::steady_clock::now().time_since_epoch())
                                 .count();
    auto* s = static_cast<Shared*>(user);
    if (!message) return;
    MidiEvent e;
    switch (normaliseMessage(message->data(), message->size(), now, s->sourceId, e)) {
      case Normalised::Kept:
        if (e.flags & kEventTruncated) bump(s->truncated);
        if (s->ring->tryPush(e)) bump(s->pushed);  // a full ring counts its own overflow
        break;
      case Normalised::ActiveSensing: bump(s->activeSensing); break;
      case Normalised::Clock: bump(s->clock); break;
      case Normalised::Malformed: bump(s->malformed); break;
      case Normalised::Empty: break;
    }
  }
};

struct LiveInput::Rt {
  detail::ErrorSink sink;
  std::unique_ptr<RtMidiIn> in;
};

std::int64_t LiveInput::nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// --- start and stop ----------------------------------------------------------------------------
LiveInput::LiveInput(EventRing& ring, LiveInputConfig config)
    : ring_(ring), config_(std::move(config)), shared_(std::make_unique<Shared>()) {
  shared_->ring = &ring_;
  shared_->sourceId = config_.sourceId;
}

LiveInput::~LiveInput() { stop(); }

Status LiveInput::start(std::int64_t now) {
  stop();
  auto rt = std::make_unique<Rt>();
  std::string error;
  rt->in = detail::makeInput(config_.api, config_.clientName, rt->sink, usedApi_, error);
  if (!rt->in) return Status::error("cannot open MIDI input (" + error + ")");
  try {
    // Everything is received so that clock and sensing can be counted and SysEx bounded here.
    rt->in->ignoreTypes(false, false, false);
    rt->in->setCallback(&Shared::onMessage, shared_.get());
    if (config_.listen) rt->in->openVirtualPort(config_.portName);
  } catch (const std::exception& e) {
    return Status::error(std::string("cannot open MIDI input: ") + e.what());
  }
  if (rt->sink.failed) return Status::error("cannot open MIDI input: " + rt->sink.last);
  rt_ = std::move(rt);
  state_ = InputState::Waiting;
  port_.clear();
  stableName_.clear();
  if (config_.usbHotplug && !hotplug_.running()) {
    hotplugStatus_ = hotplug_.start();  // without it the periodic rescan does the work
    hotplugSeen_ = hotplug_.generation();
  }
  pending_.clear();
  if (!config_.source.empty()) rescan(now, pending_);  // reported by the next poll
  nextScanNs_ = now + config_.rescanPeriodNs;
  return {};
}

void LiveInput::stop() {
  hotplug_.stop();
  if (rt_) {
    try {
      if (rt_->in) rt_->in->closePort();
    } catch (const std::exception&) {
      // Closing cannot fail in a way that matters: the client goes away below.
    }
    rt_.reset();  // closes the client; the callback thread has ended when this returns
  }
  state_ = InputState::Closed;
  port_.clear();
}

LiveInputStats LiveInput::stats() const {
  LiveInputStats s;
  s.pushed = shared_->pushed.load(std::memory_order_relaxed);
  s.overflow = ring_.overflowCount();
  s.activeSensing = shared_->activeSensing.load(std::memory_order_relaxed);
  s.clock = shared_->clock.load(std::memory_order_relaxed);
  s.truncated = shared_->truncated.load(std::memory_order_relaxed);
  s.malformed = shared_->malformed.load(std::memory_order_relaxed);
  s.reconnects = reconnects_;
  return s;
}

// --- rescans and (re)connection ----------------------------------------------------------------
std::vector<InputEvent> LiveInput::poll(std::int64_t now) {
  std::vector<InputEvent> out = std::move(pending_);
  pending_.clear();
  if (!rt_ || config_.source.empty()) return out;
  const std::uint64_t gen = hotplug_.generation();
  if (gen != hotplugSeen_ || now >= nextScanNs_) {
    hotplugSeen_ = gen;
    rescan(now, out);
    nextScanNs_ = now + config_.rescanPeriodNs;
  }
  return out;
}

void LiveInput::rescan(std::int64_t now, std::vector<InputEvent>& out) {
  rt_->sink.clear();
  const std::vector<std::string> names = detail::portNames(*rt_->in);
  switch (state_) {
    case InputState::Waiting: {
      if (auto i = matchPort(names, config_.source)) connect(*i, names[*i], out, now);
      break;
    }
    case InputState::Connected: {
      bool present = false;
      for (const std::string& n : names) present = present || stablePortName(n) == stableName_;
      if (!present) {
        state_ = InputState::Lost;
        out.push_back({InputEvent::Kind::Disconnected, port_,
                       "MIDI input " + port_ + " disconnected; waiting for it to come back", now});
        port_.clear();
      }
      break;
    }
    case InputState::Lost: {
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (stablePortName(names[i]) == stableName_) {
          connect(i, names[i], out, now);
          break;
        }
      }
      break;
    }
    case InputState::Closed: break;
  }
}

bool LiveInput::connect(std::size_t index, const std::string& name, std::vector<InputEvent>& out,
                        std::int64_t now) {
  const bool again = state_ == InputState::Lost;
  rt_->sink.clear();
  try {
    // ALSA keeps a stale subscription to a vanished port: drop it first. JACK's closePort would
    // unregister our own port (and cut those who connected to it), and its connection to a
    // vanished port is already gone.
    if (again && usedApi_ != MidiApi::Jack) rt_->in->closePort();
    rt_->in->openPort(static_cast<unsigned>(index), config_.portName);
  } catch (const std::exception& e) {
    rt_->sink.failed = true;
    rt_->sink.last = e.what();
  }
  if (rt_->sink.failed) {
    out.push_back(
        {InputEvent::Kind::Error, name, "cannot open MIDI input " + name + ": " + rt_->sink.last, now});
    return false;
  }
  port_ = name;
  if (stableName_.empty()) stableName_ = stablePortName(name);
  state_ = InputState::Connected;
  if (again) {
    ++reconnects_;
    out.push_back({InputEvent::Kind::Reconnected, name, "MIDI input " + name + " reconnected", now});
  } else {
    out.push_back({InputEvent::Kind::Connected, name, "MIDI input " + name + " connected", now});
  }
  return true;
}

}  // namespace kenban::midi
