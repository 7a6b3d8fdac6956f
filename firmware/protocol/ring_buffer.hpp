// Lock-free byte ring for one producer and one consumer, e.g. the UART receive
// interrupt (producer) and the main loop (consumer), or the reverse for
// transmit.
//
// The indices are free-running 8-bit counters: head - tail (mod 256) is the
// fill level, so a full ring and an empty ring are told apart without a
// separate flag, and every index access is a single (atomic) byte load or
// store on the AVR. Only the producer writes head_, only the consumer writes
// tail_. The data array is volatile so that the byte is stored before the
// index that publishes it (volatile accesses are not reordered by the
// compiler; the AVR has no memory reordering of its own). On the host this
// is a single-threaded model of the same code, not a thread-safe queue.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

template <uint8_t Capacity>
class ByteRing {
  static_assert(Capacity >= 2 && Capacity <= 128 && (Capacity & (Capacity - 1)) == 0,
                "capacity must be a power of two between 2 and 128");
  static const uint8_t kMask = Capacity - 1;

 public:
  static uint8_t capacity() { return Capacity; }

  // Both sides may call these; each reads the other side's index once.
  uint8_t size() const { return static_cast<uint8_t>(head_ - tail_); }
  uint8_t free_space() const { return static_cast<uint8_t>(Capacity - size()); }
  bool empty() const { return head_ == tail_; }

  // Producer side. Returns false (and counts the byte as lost) when full:
  // an interrupt must never wait for the main loop.
  bool push(uint8_t byte) {
    const uint8_t head = head_;
    if (static_cast<uint8_t>(head - tail_) >= Capacity) {
      if (overflows_ != 0xFF) overflows_ = static_cast<uint8_t>(overflows_ + 1);
      return false;
    }
    data_[head & kMask] = byte;
    head_ = static_cast<uint8_t>(head + 1);
    return true;
  }

  // Producer side, a whole block or nothing: false (nothing queued, nothing
  // counted as lost) when the n bytes do not fit. The indices are read and
  // the head published once, not per byte.
  bool push_all(const uint8_t* bytes, uint8_t n) {
    uint8_t head = head_;
    if (static_cast<uint8_t>(Capacity - static_cast<uint8_t>(head - tail_)) < n) return false;
    for (uint8_t i = 0; i < n; ++i) {
      data_[head & kMask] = bytes[i];
      head = static_cast<uint8_t>(head + 1);
    }
    head_ = head;
    return true;
  }

  // Consumer side.
  bool pop(uint8_t& byte) {
    const uint8_t tail = tail_;
    if (tail == head_) return false;
    byte = data_[tail & kMask];
    tail_ = static_cast<uint8_t>(tail + 1);
    return true;
  }

  // Bytes lost because the ring was full, saturating at 255 (one byte, so
  // the consumer reads it atomically; written by the producer only).
  uint8_t overflows() const { return overflows_; }

 private:
  volatile uint8_t data_[Capacity] = {};
  volatile uint8_t head_ = 0;
  volatile uint8_t tail_ = 0;
  volatile uint8_t overflows_ = 0;
};

}}  // namespace upright::fw
