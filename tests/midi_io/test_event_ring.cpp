// The event ring (SPSC, lock-free) and the message normalisation shared by every live source.
#include <gtest/gtest.h>

#include <atomic>
#include <iostream>
#include <thread>
#include <vector>

#include "midi_io/event_ring.h"
#include "midi_io/midi_event.h"

namespace kenban::midi {
namespace {

MidiEvent numbered(std::uint64_t n) {
  MidiEvent e;
  e.timeNs = static_cast<std::int64_t>(n);
  e.size = 3;
  e.bytes[0] = 0x90;
  e.bytes[1] = static_cast<std::uint8_t>(n % 128);
  e.bytes[2] = 64;
  return e;
}

TEST(EventRing, CapacityIsAPowerOfTwo) {
  EXPECT_EQ(EventRing(1).capacity(), 2u);
  EXPECT_EQ(EventRing(1000).capacity(), 1024u);
  EXPECT_EQ(EventRing(1024).capacity(), 1024u);
}

TEST(EventRing, FullRingRefusesAndCountsEveryOverflow) {
  EventRing ring(1024);
  std::size_t accepted = 0;
  for (std::uint64_t i = 0; i < 10000; ++i) accepted += ring.tryPush(numbered(i)) ? 1 : 0;
  EXPECT_EQ(accepted, 1024u);
  EXPECT_EQ(ring.overflowCount(), 10000u - 1024u);
  EXPECT_EQ(ring.sizeApprox(), 1024u);
  // The oldest ones are kept, in order.
  std::vector<MidiEvent> out(2000);
  ASSERT_EQ(ring.popInto(out), 1024u);
  for (std::size_t i = 0; i < 1024; ++i) ASSERT_EQ(out[i].timeNs, static_cast<std::int64_t>(i));
  MidiEvent e;
  EXPECT_FALSE(ring.tryPop(e));
  // Room again after draining.
  EXPECT_TRUE(ring.tryPush(numbered(5)));
  EXPECT_EQ(ring.overflowCount(), 10000u - 1024u);
}

// A producer and a consumer thread: every item arrives once, in order; a producer that waits when
// the ring is full loses nothing, and each refusal it saw is counted.
TEST(EventRing, ProducerAndConsumerThreadsKeepOrderAndLoseNothing) {
  constexpr std::uint64_t kCount = 2'000'000;
  EventRing ring(256);  // small, so that it fills up now and then
  std::uint64_t refusals = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount; ++i) {
      while (!ring.tryPush(numbered(i))) {
        ++refusals;
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t next = 0;
  bool inOrder = true;
  std::vector<MidiEvent> batch(64);
  while (next < kCount) {
    const std::size_t n = (next % 3 == 0) ? ring.popInto(batch) : (ring.tryPop(batch[0]) ? 1 : 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (batch[i].timeNs != static_cast<std::int64_t>(next) || batch[i].bytes[1] != next % 128) {
        inOrder = false;
      }
      ++next;
    }
    if (n == 0) std::this_thread::yield();
  }
  producer.join();
  EXPECT_TRUE(inOrder);
  EXPECT_EQ(next, kCount);
  EXPECT_EQ(ring.overflowCount(), refusals);
  EXPECT_EQ(ring.sizeApprox(), 0u);
  std::cout << "[ measured ] " << kCount << " events through a 256-slot ring, " << refusals
            << " pushes refused while full (all retried)\n";
}

TEST(EventRing, ConsumerNeverSeesLossWhileTheRingHasRoom) {
  constexpr std::uint64_t kCount = 200'000;
  EventRing ring(1 << 18);  // larger than the whole stream: never full
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount; ++i) ASSERT_TRUE(ring.tryPush(numbered(i)));
  });
  std::uint64_t next = 0;
  MidiEvent e;
  while (next < kCount) {
    if (ring.tryPop(e)) {
      ASSERT_EQ(e.timeNs, static_cast<std::int64_t>(next));
      ++next;
    }
  }
  producer.join();
  EXPECT_EQ(ring.overflowCount(), 0u);
}

// --- normalisation -----------------------------------------------------------------------------
TEST(Normalise, NoteOnAtVelocityZeroBecomesNoteOff) {
  const unsigned char m[3] = {0x93, 60, 0};
  MidiEvent e;
  ASSERT_EQ(normaliseMessage(m, 3, 123, 7, e), Normalised::Kept);
  EXPECT_EQ(e.bytes[0], 0x83);
  EXPECT_EQ(e.bytes[1], 60);
  EXPECT_EQ(e.bytes[2], 0);
  EXPECT_TRUE(e.isNoteOff());
  EXPECT_TRUE(e.flags & kEventFromNoteOn0);
  EXPECT_EQ(e.timeNs, 123);
  EXPECT_EQ(e.sourceId, 7);
  EXPECT_EQ(e.size, 3);
}

TEST(Normalise, NoteOnKeepsItsVelocity) {
  const unsigned char m[3] = {0x90, 64, 99};
  MidiEvent e;
  ASSERT_EQ(normaliseMessage(m, 3, 1, 1, e), Normalised::Kept);
  EXPECT_TRUE(e.isNoteOn());
  EXPECT_EQ(e.bytes[2], 99);
  EXPECT_EQ(e.flags, 0);
}

TEST(Normalise, SensingAndClockAreDropped) {
  const unsigned char fe = 0xFE, f8 = 0xF8, fa = 0xFA;
  MidiEvent e;
  EXPECT_EQ(normaliseMessage(&fe, 1, 0, 0, e), Normalised::ActiveSensing);
  EXPECT_EQ(normaliseMessage(&f8, 1, 0, 0, e), Normalised::Clock);
  EXPECT_EQ(normaliseMessage(&fa, 1, 0, 0, e), Normalised::Kept);  // start is kept
  EXPECT_EQ(normaliseMessage(nullptr, 0, 0, 0, e), Normalised::Empty);
  const unsigned char data = 0x40;  // no status byte: a stray data byte
  EXPECT_EQ(normaliseMessage(&data, 1, 0, 0, e), Normalised::Malformed);
}

TEST(Normalise, LongSysExIsCutAndFlagged) {
  std::vector<unsigned char> sysex(300, 0x11);
  sysex.front() = 0xF0;
  sysex.back() = 0xF7;
  MidiEvent e;
  ASSERT_EQ(normaliseMessage(sysex.data(), sysex.size(), 0, 0, e), Normalised::Kept);
  EXPECT_EQ(e.size, kMaxEventBytes);
  EXPECT_EQ(e.fullSize, 300u);
  EXPECT_TRUE(e.flags & kEventTruncated);
  EXPECT_EQ(e.bytes[0], 0xF0);

  const unsigned char gmReset[6] = {0xF0, 0x7E, 0x7F, 0x09, 0x01, 0xF7};  // short: kept whole
  ASSERT_EQ(normaliseMessage(gmReset, 6, 0, 0, e), Normalised::Kept);
  EXPECT_EQ(e.size, 6);
  EXPECT_FALSE(e.flags & kEventTruncated);
}

TEST(Normalise, MalformedMessagesAreDroppedAsSuch) {
  MidiEvent e;
  auto norm = [&](std::vector<unsigned char> m) { return normaliseMessage(m.data(), m.size(), 1, 1, e); };
  EXPECT_EQ(norm({0x40}), Normalised::Malformed);             // a stray data byte
  EXPECT_EQ(norm({0x40, 0x41, 0x42}), Normalised::Malformed);
  EXPECT_EQ(norm({0x90, 60}), Normalised::Malformed);         // truncated
  EXPECT_EQ(norm({0x90, 60, 64, 1}), Normalised::Malformed);  // too long
  EXPECT_EQ(norm({0x90, 0xC0, 64}), Normalised::Malformed);   // a status byte as data
  EXPECT_EQ(norm({0xC0, 5, 6}), Normalised::Malformed);       // program change has one data byte
  EXPECT_EQ(norm({0xF4}), Normalised::Malformed);             // undefined
  EXPECT_EQ(norm({0xF0, 1, 0x90, 0xF7}), Normalised::Malformed);
  EXPECT_EQ(norm({}), Normalised::Empty);
  EXPECT_EQ(norm({0xC0, 5}), Normalised::Kept);
  EXPECT_EQ(norm({0xE0, 0, 64}), Normalised::Kept);
  EXPECT_EQ(norm({0xF2, 1, 2}), Normalised::Kept);
  EXPECT_EQ(norm({0xFA}), Normalised::Kept);
  EXPECT_EQ(norm({0xF0, 1, 2, 3, 0xF7}), Normalised::Kept);
  EXPECT_EQ(norm({0xF0, 1, 2, 3}), Normalised::Kept);  // a SysEx cut before its end byte
}

}  // namespace
}  // namespace kenban::midi
