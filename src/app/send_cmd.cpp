// `kenban send` (see send_cmd.h). Sections: options, playing.
//
// The playing loop waits for each message's time in sigtimedwait with INT, TERM and HUP blocked,
// so a signal ends the wait at once and the notes still sounding are released, with no handler
// and no global flag. The log is kept in memory (reserved up front) and written at the end, through
// a temporary and a rename.
#include "app/send_cmd.h"

#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "app/common.h"
#include "app/stop_signals.h"
#include "midi_io/midi_output.h"
#include "midi_io/replay.h"
#include "midi_io/smf.h"

namespace kenban::app {

namespace {

std::string fixed6(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

// --- options -----------------------------------------------------------------------------------
CLI::App* addSendCommand(CLI::App& app, SendArgs& a) {
  CLI::App* sub = app.add_subcommand(
      "send", "Play a MIDI file out to a MIDI port in real time, as if played on a keyboard");
  sub->add_option("file", a.file, "The Standard MIDI File to play")->required();
  sub->add_option("--port", a.port,
                  "Destination port: its number, its name or part of it (JACK: our port "
                  "kenban-send:out is connected to it)")
      ->required();
  sub->add_option("--api", a.api, "MIDI system: default (ALSA, else JACK), alsa or jack")
      ->check(CLI::IsMember({"default", "alsa", "jack"}));
  sub->add_option("--speed", a.speed, "Speed factor (2 = twice as fast); default 1");
  sub->add_option("--from", a.fromSec, "Start this many seconds into the file; default 0");
  sub->add_option("--wait", a.waitSec, "Seconds to wait for the destination port to appear; default 3");
  sub->add_flag("--with-accompaniment", a.withAccompaniment,
               "Also play the file's accompaniment (the tracks that are not the piano's, and "
               "percussion), which is left out by default as a pianist does not play it");
  sub->add_option("--log", a.log,
                  "Write one row per message sent: steady_ns (the steady clock just before it was "
                  "handed to the MIDI system), file_time_s, bytes (hex) (CSV)");
  return sub;
}

// --- playing -----------------------------------------------------------------------------------
int runSend(const SendArgs& a) {
  const std::optional<midi::MidiApi> api = midi::parseMidiApi(a.api);
  if (!api) throw InputError("--api " + a.api + ": must be default, alsa or jack");
  midi::ReplayOptions options;
  options.speed = a.speed;
  options.fromSec = a.fromSec;
  if (!(std::isfinite(a.speed) && a.speed > 0.0 && a.speed <= 1000.0)) {
    throw InputError("--speed " + num(a.speed) + ": must be above 0 and at most 1000");
  }
  if (!(std::isfinite(a.fromSec) && a.fromSec >= 0.0)) {
    throw InputError("--from " + num(a.fromSec) + ": must be 0 seconds or more");
  }
  if (!(std::isfinite(a.waitSec) && a.waitSec >= 0.0 && a.waitSec <= 600.0)) {
    throw InputError("--wait " + num(a.waitSec) + ": must be between 0 and 600 seconds");
  }
  if (!a.log.empty()) {
    namespace fs = std::filesystem;
    const fs::path p(a.log);
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    std::error_code ec;
    if (fs::is_directory(p, ec)) throw InputError("--log " + a.log + ": is a folder, not a file");
    if (!fs::is_directory(dir, ec)) throw InputError("--log " + a.log + ": the folder " + dir.string() + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw InputError("--log " + a.log + ": cannot write in " + dir.string());
  }
  Result<midi::SmfFile> file = midi::readSmfFile(a.file, midi::SmfMode::Lenient);
  if (!file) throw InputError(file.error().toString());
  int leftOut = 0;
  const std::vector<midi::TimedMessage> schedule =
      midi::buildReplaySchedule(a.withAccompaniment ? file.value() : pianistsPart(file.value(), &leftOut), options);

  StopSignals signals;  // before the MIDI client starts its threads, so that they inherit it
  midi::MidiOutput out;
  midi::MidiOutputConfig config;
  config.api = *api;
  config.destination = a.port;
  config.waitSec = a.waitSec;
  if (midi::Status s = out.open(config); !s) throw InputError(s.message());

  // Notes sounding, so that a stop releases them.
  std::uint8_t sounding[16][128] = {};
  using Clock = std::chrono::steady_clock;
  struct LogRow {
    std::int64_t steadyNs;
    double fileSec;
    std::uint8_t size;
    std::uint8_t bytes[3];  // the first three (SysEx is logged by its length)
    std::uint32_t fullSize;
  };
  std::vector<LogRow> log;
  const bool logging = !a.log.empty();
  if (logging) log.reserve(schedule.size() + 16 * 128);
  const auto logSend = [&](std::span<const std::uint8_t> bytes, double fileSec) {
    LogRow r{std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(), fileSec,
             static_cast<std::uint8_t>(std::min<std::size_t>(bytes.size(), 3)), {0, 0, 0},
             static_cast<std::uint32_t>(bytes.size())};
    for (std::size_t i = 0; i < r.size; ++i) r.bytes[i] = bytes[i];
    log.push_back(r);
  };
  const Clock::time_point start = Clock::now();
  const auto fileSec = [&](std::int64_t offsetNs) { return a.fromSec + static_cast<double>(offsetNs) * 1e-9 * a.speed; };
  std::size_t sent = 0;
  bool stopped = false;
  double stopFileSec = 0.0;  // where a stop came: the file time of the first message not sent
  for (const midi::TimedMessage& m : schedule) {
    if (!signals.waitUntil(start + std::chrono::nanoseconds(m.offsetNs))) {
      stopped = true;
      stopFileSec = fileSec(m.offsetNs);
      break;
    }
    if (logging) logSend(m.bytes, fileSec(m.offsetNs));
    if (midi::Status s = out.send(m.bytes); !s) {
      std::cerr << "kenban send: " << s.message() << "\n";
      return kExitInternal;
    }
    ++sent;
    const int kind = m.bytes[0] & 0xF0, ch = m.bytes[0] & 0x0F;
    if (m.bytes.size() >= 3 && kind == 0x90 && m.bytes[2] > 0 && sounding[ch][m.bytes[1]] < 255) {
      ++sounding[ch][m.bytes[1]];
    } else if (m.bytes.size() >= 3 && (kind == 0x80 || kind == 0x90) && sounding[ch][m.bytes[1]] > 0) {
      --sounding[ch][m.bytes[1]];
    }
  }
  if (!stopped && !schedule.empty()) stopFileSec = fileSec(schedule.back().offsetNs);
  for (int ch = 0; ch < 16; ++ch) {
    for (int p = 0; p < 128; ++p) {
      for (; sounding[ch][p] > 0; --sounding[ch][p]) {
        const std::uint8_t off[3] = {static_cast<std::uint8_t>(0x80 | ch), static_cast<std::uint8_t>(p), 0};
        if (logging) logSend(off, stopFileSec);
        out.send(off);
      }
    }
  }
  const std::string dest = out.destination();
  out.close();
  if (logging) {
    std::string csv = "steady_ns,file_time_s,bytes\n";
    csv.reserve(csv.size() + log.size() * 40);
    for (const LogRow& r : log) {
      char line[96];
      int n = std::snprintf(line, sizeof line, "%lld,%.6f,", static_cast<long long>(r.steadyNs), r.fileSec);
      for (std::size_t i = 0; i < r.size; ++i) {
        n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), i ? " %02x" : "%02x", r.bytes[i]);
      }
      if (r.fullSize > r.size) std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), " ...(%u bytes)", r.fullSize);
      csv += line;
      csv += '\n';
    }
    writeFileAtomic(a.log, csv);
  }
  const double sec = std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << "kenban send: " << a.file << " -> " << dest << ": " << sent << " of " << schedule.size()
            << " messages in " << num(std::round(sec * 1000.0) / 1000.0) << " s"
            << (stopped ? " (stopped by a signal at " + fixed6(stopFileSec) + " s into the file)" : "")
            << (leftOut > 0 ? "; its accompaniment (" + std::to_string(leftOut) + " notes) left out" : "") << "\n";
  return stopped ? 130 : kExitOk;
}

}  // namespace kenban::app
