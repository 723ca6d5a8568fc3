// MIDI port listing and matching, and the RtMidi glue (see midi_ports.h, rtmidi_detail.h).
// Sections: API setting, RtMidi glue, listing, matching.
#include "midi_io/midi_ports.h"

#include <algorithm>
#include <cctype>
#include <exception>

#include "midi_io/rtmidi_detail.h"

namespace kenban::midi {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

RtMidi::Api toRtApi(MidiApi api) {
  return api == MidiApi::Alsa   ? RtMidi::LINUX_ALSA
         : api == MidiApi::Jack ? RtMidi::UNIX_JACK
                                : RtMidi::UNSPECIFIED;
}

bool compiled(RtMidi::Api api) {
  std::vector<RtMidi::Api> apis;
  RtMidi::getCompiledApi(apis);
  return std::find(apis.begin(), apis.end(), api) != apis.end();
}

// Tries `api` (or ALSA then JACK for Default); T is RtMidiIn or RtMidiOut.
template <class T>
std::unique_ptr<T> make(MidiApi api, const std::string& clientName, detail::ErrorSink& sink, MidiApi& used,
                        std::string& error) {
  const std::vector<MidiApi> tries = api == MidiApi::Default
                                         ? std::vector<MidiApi>{MidiApi::Alsa, MidiApi::Jack}
                                         : std::vector<MidiApi>{api};
  error.clear();
  for (MidiApi a : tries) {
    const RtMidi::Api rt = toRtApi(a);
    if (!compiled(rt)) {
      error += std::string(error.empty() ? "" : "; ") + midiApiName(a) + ": not built into RtMidi";
      continue;
    }
    try {
      auto m = std::make_unique<T>(rt, clientName);
      m->setErrorCallback(&detail::ErrorSink::callback, &sink);
      if (a == MidiApi::Jack) {
        // RtMidi only warns when there is no JACK server, and retries on every call: ask once.
        sink.clear();
        m->getPortCount();
        if (sink.last.find("not running") != std::string::npos) {
          error += std::string(error.empty() ? "" : "; ") + "JACK: the JACK server is not running";
          sink.clear();
          continue;
        }
      }
      used = a;
      return m;
    } catch (const RtMidiError& e) {
      error += std::string(error.empty() ? "" : "; ") + midiApiName(a) + ": " + e.getMessage();
    } catch (const std::exception& e) {
      error += std::string(error.empty() ? "" : "; ") + midiApiName(a) + ": " + e.what();
    }
  }
  return nullptr;
}

}  // namespace

// --- API setting -------------------------------------------------------------------------------
std::optional<MidiApi> parseMidiApi(std::string_view name) {
  const std::string n = lower(name);
  if (n == "default") return MidiApi::Default;
  if (n == "alsa") return MidiApi::Alsa;
  if (n == "jack") return MidiApi::Jack;
  return std::nullopt;
}

const char* midiApiName(MidiApi api) {
  return api == MidiApi::Alsa ? "ALSA" : api == MidiApi::Jack ? "JACK" : "default";
}

// --- RtMidi glue -------------------------------------------------------------------------------
namespace detail {

void ErrorSink::callback(RtMidiError::Type type, const std::string& text, void* self) {
  auto* sink = static_cast<ErrorSink*>(self);
  sink->last = text;
  if (type != RtMidiError::WARNING && type != RtMidiError::DEBUG_WARNING) sink->failed = true;
}

std::unique_ptr<RtMidiIn> makeInput(MidiApi api, const std::string& clientName, ErrorSink& sink,
                                    MidiApi& used, std::string& error) {
  return make<RtMidiIn>(api, clientName, sink, used, error);
}

std::unique_ptr<RtMidiOut> makeOutput(MidiApi api, const std::string& clientName, ErrorSink& sink,
                                      MidiApi& used, std::string& error) {
  return make<RtMidiOut>(api, clientName, sink, used, error);
}

std::vector<std::string> portNames(RtMidi& midi) {
  std::vector<std::string> names;
  try {
    const unsigned n = midi.getPortCount();
    for (unsigned i = 0; i < n; ++i) names.push_back(midi.getPortName(i));
  } catch (const std::exception&) {
    // RtMidi reports through the sink; a throw here (allocation) leaves what was listed.
  }
  // A port that vanished between the count and the name reads as "": not a port.
  names.erase(std::remove(names.begin(), names.end(), std::string()), names.end());
  return names;
}

}  // namespace detail

// --- listing -----------------------------------------------------------------------------------
PortList listPorts(PortDirection direction, MidiApi api) {
  PortList list;
  detail::ErrorSink sink;
  std::string error;
  // RtMidi's base class has a protected destructor: each kind is held as itself.
  std::unique_ptr<RtMidiIn> in;
  std::unique_ptr<RtMidiOut> out;
  if (direction == PortDirection::Source) {
    in = detail::makeInput(api, "kenban-list", sink, list.api, error);
  } else {
    out = detail::makeOutput(api, "kenban-list", sink, list.api, error);
  }
  if (!in && !out) {
    list.status = Status::error("cannot open MIDI (" + error + ")");
    return list;
  }
  list.names = in ? detail::portNames(*in) : detail::portNames(*out);
  if (sink.failed) list.status = Status::error(sink.last);
  return list;
}

// --- matching ----------------------------------------------------------------------------------
std::optional<std::size_t> matchPort(std::span<const std::string> names, std::string_view selector) {
  if (selector.empty()) return std::nullopt;
  if (std::all_of(selector.begin(), selector.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    if (selector.size() > 6) return std::nullopt;
    const std::size_t i = static_cast<std::size_t>(std::stoul(std::string(selector)));
    if (i < names.size()) return i;
    return std::nullopt;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == selector) return i;
  }
  const std::string sel = lower(selector);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (lower(names[i]).rfind(sel, 0) == 0) return i;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (lower(names[i]).find(sel) != std::string::npos) return i;
  }
  return std::nullopt;
}

std::string stablePortName(std::string_view name) {
  // Strip a trailing " <digits>:<digits>".
  std::size_t end = name.size();
  std::size_t i = end;
  while (i > 0 && std::isdigit(static_cast<unsigned char>(name[i - 1]))) --i;
  if (i == end || i == 0 || name[i - 1] != ':') return std::string(name);
  std::size_t j = i - 1;
  std::size_t k = j;
  while (k > 0 && std::isdigit(static_cast<unsigned char>(name[k - 1]))) --k;
  if (k == j || k == 0 || name[k - 1] != ' ') return std::string(name);
  return std::string(name.substr(0, k - 1));
}

}  // namespace kenban::midi
