// MIDI output to a destination port (see midi_output.h).
#include "midi_io/midi_output.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <thread>

#include "midi_io/rtmidi_detail.h"

namespace kenban::midi {

struct MidiOutput::Rt {
  detail::ErrorSink sink;
  std::unique_ptr<RtMidiOut> out;
};

MidiOutput::MidiOutput() = default;
MidiOutput::~MidiOutput() { close(0.0); }

Status MidiOutput::open(const MidiOutputConfig& config) {
  close(0.0);
  auto rt = std::make_unique<Rt>();
  std::string error;
  rt->out = detail::makeOutput(config.api, config.clientName, rt->sink, api_, error);
  if (!rt->out) return Status::error("cannot open MIDI output (" + error + ")");

  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(std::max(0.0, config.waitSec)));
  std::vector<std::string> names;
  std::optional<std::size_t> index;
  for (;;) {
    names = detail::portNames(*rt->out);
    index = matchPort(names, config.destination);
    if (index || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!index) {
    std::string msg =
        "--port " + config.destination + ": no MIDI destination port matches it through " + midiApiName(api_);
    if (config.waitSec > 0) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", config.waitSec);
      msg += std::string(" (waited ") + buf + " s)";
    }
    if (names.empty()) {
      msg += "; there are no destination ports";
      if (!rt->sink.last.empty()) msg += " (" + rt->sink.last + ")";
    } else {
      msg += "; the ports are:";
      for (const std::string& n : names) msg += " \"" + n + "\"";
    }
    return Status::error(msg);
  }
  rt->sink.clear();
  try {
    rt->out->openPort(static_cast<unsigned>(*index), config.portName);
  } catch (const std::exception& e) {
    rt->sink.failed = true;
    rt->sink.last = e.what();
  }
  if (rt->sink.failed) {
    return Status::error("cannot connect to MIDI port " + names[*index] + ": " + rt->sink.last);
  }
  destination_ = names[*index];
  rt_ = std::move(rt);
  return {};
}

Status MidiOutput::send(std::span<const std::uint8_t> message) {
  if (!rt_) return Status::error("MIDI output: not open");
  if (message.empty()) return {};
  rt_->sink.clear();
  try {
    rt_->out->sendMessage(message.data(), message.size());
  } catch (const std::exception& e) {
    return Status::error(std::string("MIDI output: ") + e.what());
  }
  if (rt_->sink.failed) return Status::error("MIDI output: " + rt_->sink.last);
  return {};
}

void MidiOutput::close(double drainSec) {
  if (!rt_) return;
  if (drainSec > 0) std::this_thread::sleep_for(std::chrono::duration<double>(drainSec));
  try {
    rt_->out->closePort();
  } catch (const std::exception&) {
    // The client is closed below in any case.
  }
  // RtMidi 5.0's JACK output frees its message buffers before it closes the client, so a process
  // cycle that began before closePort() could still be reading them: let such a cycle end first.
  // Cycles that begin after closePort() see no port and touch nothing.
  if (api_ == MidiApi::Jack) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  rt_.reset();
  destination_.clear();
}

}  // namespace kenban::midi
