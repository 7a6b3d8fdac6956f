// Byte-at-a-time MSP v1 frame parser.
//
// The parser keeps the bytes of the frame it is assembling (at most
// kMspMaxFrame). When a candidate frame fails -- wrong header, a length over
// kMspMaxPayload, a bad checksum -- it does not simply drop those bytes: it
// resumes at the next '$' inside them. A '$' in line noise just before a real
// frame, or a truncated frame followed by a good one, therefore costs only
// the broken frame, never the good one behind it (those frames arrive once
// the broken candidate fails; reset() after a gap in the stream drops it at
// once). The work per byte is bounded (kMspReplayBound replayed bytes at
// worst), and the parser never waits for input.
#pragma once

#include <stdint.h>

#include "protocol/msp.hpp"

namespace upright { namespace fw {

// Called once per accepted frame; the frame's payload is valid during the call.
typedef void (*MspFrameHandler)(void* context, const MspFrame& frame);

struct MspParserStats {
  uint16_t frames_ok;
  uint16_t bad_checksum;   // complete frames whose checksum did not match
  uint16_t oversize;       // length byte above kMspMaxPayload
  uint16_t bad_header;     // '$' not followed by 'M' and an accepted direction
  uint16_t garbage_bytes;  // bytes outside any candidate frame
  uint16_t replay_max;     // most held bytes re-examined by one feed() call
};

// Worst case of replay_max: every held byte starts a candidate that is
// replayed over the rest of the window.
const uint16_t kMspReplayBound = kMspMaxFrame * (kMspMaxFrame - 1) / 2;

class MspParser {
 public:
  // The robot accepts requests ('<'); a ground station (host tests, the PIL
  // board) accepts replies and error replies ('>' and '!').
  enum Role : uint8_t { kAcceptRequests, kAcceptReplies };

  explicit MspParser(Role role = kAcceptRequests);

  // Consume one byte; calls handler for every frame it completes (usually 0
  // or 1, more only when a failed candidate hid complete frames). Returns the
  // number of frames delivered.
  uint8_t feed(uint8_t byte, MspFrameHandler handler, void* context);

  // Forget a partial frame (e.g. after a gap in the byte stream).
  void reset();

  const MspParserStats& stats() const { return stats_; }
  uint16_t dropped_frames() const { return stats_.bad_checksum + stats_.oversize; }
  // Bytes currently held for an incomplete frame.
  uint8_t pending() const { return count_; }

 private:
  enum State : uint8_t { kIdle, kPreamble, kDirection, kLength, kCommand, kPayload, kChecksum };
  enum Step : uint8_t { kNeedMore, kOutside, kDone, kFailed };

  Step step(uint8_t byte);
  void restart_state();
  uint8_t deliver(MspFrameHandler handler, void* context);
  uint8_t resynchronise(MspFrameHandler handler, void* context);
  void drop_front(uint8_t n);

  Role role_;
  State state_;
  uint8_t length_;
  uint8_t received_;
  uint8_t checksum_;
  uint8_t count_;
  uint8_t window_[kMspMaxFrame];
  MspParserStats stats_;
};

// Drains at most max_bytes from a receive ring into the parser, and stops
// early once max_frames frames were delivered (the rest waits in the ring),
// so one call costs a bounded time however much arrived; returns the bytes
// consumed.
template <class Ring>
uint8_t msp_poll(Ring& ring, MspParser& parser, uint8_t max_bytes, MspFrameHandler handler,
                 void* context, uint8_t max_frames = 0xFF) {
  uint8_t consumed = 0;
  uint8_t frames = 0;
  uint8_t byte;
  while (consumed < max_bytes && frames < max_frames && ring.pop(byte)) {
    frames = static_cast<uint8_t>(frames + parser.feed(byte, handler, context));
    ++consumed;
  }
  return consumed;
}

}}  // namespace upright::fw
