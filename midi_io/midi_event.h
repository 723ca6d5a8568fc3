// MidiEvent: the fixed-size record that every live source (keyboard callback, replay thread) pushes
// into the event ring, and that take journals store. Plain data, no allocation, no virtual calls.
// Sections: the event, flags, normalisation (shared by the RtMidi callback and the replay thread).
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace kenban::midi {

// --- the event ---------------------------------------------------------------------------------
// Channel and system messages use up to 3 bytes; SysEx keeps its first kMaxEventBytes bytes (a
// bounded copy, flagged when cut) so that the record stays 24 bytes.
inline constexpr std::size_t kMaxEventBytes = 8;

struct MidiEvent {
  std::int64_t timeNs = 0;     // std::chrono::steady_clock, nanoseconds since its epoch
  std::uint32_t fullSize = 0;  // length of the message as received (SysEx may exceed `size`)
  std::uint16_t sourceId = 0;  // which input produced it (set by the source's config)
  std::uint8_t flags = 0;      // kEvent* bits
  std::uint8_t size = 0;       // bytes used in `bytes`, 1..kMaxEventBytes
  std::uint8_t bytes[kMaxEventBytes] = {};

  std::uint8_t status() const { return size ? bytes[0] : 0; }
  bool isNoteOn() const { return size >= 3 && (bytes[0] & 0xF0) == 0x90; }
  bool isNoteOff() const { return size >= 3 && (bytes[0] & 0xF0) == 0x80; }
  int channel() const { return bytes[0] & 0x0F; }
};
static_assert(std::is_trivially_copyable_v<MidiEvent>);
static_assert(sizeof(MidiEvent) == 24);

// --- flags -------------------------------------------------------------------------------------
inline constexpr std::uint8_t kEventTruncated = 0x01;    // the message was longer than kept (SysEx)
inline constexpr std::uint8_t kEventFromNoteOn0 = 0x02;  // a note-on at velocity 0, made a note-off

// --- normalisation -----------------------------------------------------------------------------
enum class Normalised : std::uint8_t {
  Kept,           // `out` holds the event
  ActiveSensing,  // 0xFE: dropped (counted by the caller)
  Clock,          // 0xF8: dropped (counted by the caller)
  Empty,          // no bytes: dropped
  Malformed,      // a stray data byte, a message too short or too long for its status, a data
                  // byte with the high bit set: dropped (counted by the caller)
};

// The length a message with this status byte must have: channel voice and system common
// messages have a fixed length; 0 for SysEx (0xF0, any length ending 0xF7) and for the
// undefined status bytes 0xF4, 0xF5, 0xF9, 0xFD (which are never valid).
constexpr std::size_t expectedMessageSize(std::uint8_t status) {
  if (status < 0x80) return 0;
  if (status < 0xF0) {
    const std::uint8_t kind = status & 0xF0;
    return kind == 0xC0 || kind == 0xD0 ? 2 : 3;
  }
  switch (status) {
    case 0xF1: case 0xF3: return 2;
    case 0xF2: return 3;
    case 0xF6: case 0xF7: case 0xF8: case 0xFA: case 0xFB: case 0xFC: case 0xFE: case 0xFF: return 1;
    default: return 0;
  }
}

// Turns raw message bytes into an event: note-on at velocity 0 becomes note-off (velocity 0),
// active sensing and clock are dropped, malformed messages are dropped, SysEx longer than
// kMaxEventBytes is cut and flagged.
// Safe on a real-time thread: no allocation, no lock, no exception.
inline Normalised normaliseMessage(const unsigned char* data, std::size_t size, std::int64_t timeNs,
                                   std::uint16_t sourceId, MidiEvent& out) noexcept {
  if (size == 0 || data == nullptr) return Normalised::Empty;
  if ((data[0] & 0x80) == 0) return Normalised::Malformed;  // a stray data byte
  if (data[0] == 0xFE) return Normalised::ActiveSensing;
  if (data[0] == 0xF8) return Normalised::Clock;
  if (data[0] == 0xF0) {
    // SysEx: data bytes up to an end byte (which a cut message may lack).
    for (std::size_t i = 1; i < size; ++i) {
      if ((data[i] & 0x80) && !(data[i] == 0xF7 && i + 1 == size)) return Normalised::Malformed;
    }
  } else {
    if (expectedMessageSize(data[0]) != size) return Normalised::Malformed;
    for (std::size_t i = 1; i < size; ++i) {
      if (data[i] & 0x80) return Normalised::Malformed;
    }
  }
  out = MidiEvent{};
  out.timeNs = timeNs;
  out.sourceId = sourceId;
  out.fullSize = static_cast<std::uint32_t>(size);
  const std::size_t keep = size < kMaxEventBytes ? size : kMaxEventBytes;
  for (std::size_t i = 0; i < keep; ++i) out.bytes[i] = data[i];
  out.size = static_cast<std::uint8_t>(keep);
  if (keep < size) out.flags |= kEventTruncated;
  if (keep >= 3 && (out.bytes[0] & 0xF0) == 0x90 && out.bytes[2] == 0) {
    out.bytes[0] = static_cast<std::uint8_t>(0x80 | (out.bytes[0] & 0x0F));
    out.flags |= kEventFromNoteOn0;
  }
  return Normalised::Kept;
}

}  // namespace kenban::midi
