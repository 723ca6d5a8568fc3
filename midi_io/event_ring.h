// SpscRing: a lock-free single-producer single-consumer ring of trivially copyable items, and
// EventRing, the ring of MidiEvent between a live source and the thread that drains it.
//
// One producer thread calls tryPush, one consumer thread calls tryPop/popInto; anything else is a
// misuse. Capacity is a power of two fixed at construction (the only allocation). Head and tail sit
// on their own cache lines, and each side keeps a cached copy of the other's index so that the
// shared lines are read only when the ring looks full or empty. A push into a full ring is refused
// and counted (overflowCount), never silent.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>

#include "midi_io/midi_event.h"

namespace kenban::midi {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  // `capacity` is rounded up to a power of two (at least 2).
  explicit SpscRing(std::size_t capacity = 4096)
      : capacity_(roundUp(capacity)), mask_(capacity_ - 1), slots_(new T[capacity_]) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const { return capacity_; }

  // Producer only. False (and the overflow count goes up) when the ring is full.
  bool tryPush(const T& item) noexcept {
    const std::uint64_t head = head_.value.load(std::memory_order_relaxed);
    if (head - producerTail_ >= capacity_) {
      producerTail_ = tail_.value.load(std::memory_order_acquire);
      if (head - producerTail_ >= capacity_) {
        overflow_.value.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & mask_] = item;
    head_.value.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. False when the ring is empty.
  bool tryPop(T& out) noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_relaxed);
    if (tail == consumerHead_) {
      consumerHead_ = head_.value.load(std::memory_order_acquire);
      if (tail == consumerHead_) return false;
    }
    out = slots_[tail & mask_];
    tail_.value.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Consumer only. Moves up to out.size() items into `out`, oldest first; returns how many.
  std::size_t popInto(std::span<T> out) noexcept {
    const std::uint64_t tail = tail_.value.load(std::memory_order_relaxed);
    consumerHead_ = head_.value.load(std::memory_order_acquire);
    std::size_t n = static_cast<std::size_t>(consumerHead_ - tail);
    if (n > out.size()) n = out.size();
    for (std::size_t i = 0; i < n; ++i) out[i] = slots_[(tail + i) & mask_];
    tail_.value.store(tail + n, std::memory_order_release);
    return n;
  }

  // Items waiting; exact on the consumer side, an estimate elsewhere.
  std::size_t sizeApprox() const noexcept {
    const std::uint64_t head = head_.value.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.value.load(std::memory_order_acquire);
    return static_cast<std::size_t>(head - tail);
  }

  // Pushes refused because the ring was full, since construction. Readable from any thread.
  std::uint64_t overflowCount() const noexcept { return overflow_.value.load(std::memory_order_relaxed); }

 private:
  static std::size_t roundUp(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c <<= 1;
    return c;
  }

  struct alignas(kCacheLine) PaddedIndex {
    std::atomic<std::uint64_t> value{0};
  };

  const std::size_t capacity_;
  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  PaddedIndex head_;  // written by the producer: next slot to fill
  PaddedIndex tail_;  // written by the consumer: next slot to read
  PaddedIndex overflow_;
  alignas(kCacheLine) std::uint64_t producerTail_ = 0;  // producer's last view of tail_
  alignas(kCacheLine) std::uint64_t consumerHead_ = 0;  // consumer's last view of head_
};

using EventRing = SpscRing<MidiEvent>;

}  // namespace kenban::midi
