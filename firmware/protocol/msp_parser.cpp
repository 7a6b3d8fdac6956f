#include "protocol/msp_parser.hpp"

#include <string.h>

namespace upright { namespace fw {

namespace {

// Counters saturate rather than wrap, so a flood of noise cannot make the
// error count look small again.
void bump(uint16_t& counter) {
  if (counter != 0xFFFF) ++counter;
}

// Header bytes before the length: '$' 'M' direction.
const uint8_t kHeaderBytes = 3;

}  // namespace

MspParser::MspParser(Role role) : role_(role), count_(0) {
  memset(&stats_, 0, sizeof(stats_));
  restart_state();
}

void MspParser::reset() {
  count_ = 0;
  restart_state();
}

void MspParser::restart_state() {
  state_ = kIdle;
  length_ = 0;
  received_ = 0;
  checksum_ = 0;
}

MspParser::Step MspParser::step(uint8_t byte) {
  switch (state_) {
    case kIdle:
      if (byte != kMspPreamble0) return kOutside;
      state_ = kPreamble;
      return kNeedMore;
    case kPreamble:
      if (byte != kMspPreamble1) {
        bump(stats_.bad_header);
        return kFailed;
      }
      state_ = kDirection;
      return kNeedMore;
    case kDirection: {
      const bool accepted = role_ == kAcceptRequests
                                ? byte == kMspRequest
                                : (byte == kMspReply || byte == kMspError);
      if (!accepted) {
        bump(stats_.bad_header);
        return kFailed;
      }
      state_ = kLength;
      return kNeedMore;
    }
    case kLength:
      if (byte > kMspMaxPayload) {
        bump(stats_.oversize);
        return kFailed;
      }
      length_ = byte;
      checksum_ = byte;
      state_ = kCommand;
      return kNeedMore;
    case kCommand:
      checksum_ ^= byte;
      state_ = length_ == 0 ? kChecksum : kPayload;
      return kNeedMore;
    case kPayload:
      checksum_ ^= byte;
      if (++received_ == length_) state_ = kChecksum;
      return kNeedMore;
    case kChecksum:
      if (byte != checksum_) {
        bump(stats_.bad_checksum);
        return kFailed;
      }
      return kDone;
  }
  return kFailed;
}

uint8_t MspParser::feed(uint8_t byte, MspFrameHandler handler, void* context) {
  if (state_ == kIdle && byte != kMspPreamble0) {
    bump(stats_.garbage_bytes);
    return 0;
  }
  window_[count_++] = byte;  // a candidate never exceeds kMspMaxFrame bytes
  switch (step(byte)) {
    case kDone: {
      const uint8_t n = deliver(handler, context);
      reset();
      return n;
    }
    case kFailed:
      return resynchronise(handler, context);
    default:
      return 0;
  }
}

uint8_t MspParser::deliver(MspFrameHandler handler, void* context) {
  bump(stats_.frames_ok);
  MspFrame frame;
  frame.direction = window_[2];
  frame.command = window_[kHeaderBytes + 1];
  frame.length = window_[kHeaderBytes];
  frame.payload = &window_[kHeaderBytes + 2];
  if (handler) handler(context, frame);
  return 1;
}

void MspParser::drop_front(uint8_t n) {
  memmove(window_, window_ + n, count_ - n);
  count_ = static_cast<uint8_t>(count_ - n);
}

// The candidate starting at window_[0] failed. Restart at each later '$' in
// the window and replay the held bytes; a replay may complete frames (they
// are delivered and removed), fail again (try the next '$'), or run out of
// bytes (the window is again one consistent partial frame).
uint8_t MspParser::resynchronise(MspFrameHandler handler, void* context) {
  uint8_t delivered = 0;
  uint16_t replayed = 0;
  uint8_t search_from = 1;
  for (;;) {
    uint8_t start = search_from;
    while (start < count_ && window_[start] != kMspPreamble0) ++start;
    for (uint8_t i = search_from; i < start; ++i) bump(stats_.garbage_bytes);
    if (start >= count_) {
      reset();
      break;
    }
    drop_front(start);
    restart_state();

    Step result = kNeedMore;
    uint8_t i = 0;
    while (i < count_) {
      result = step(window_[i++]);
      ++replayed;
      if (result != kNeedMore) break;
    }
    if (result == kNeedMore) break;
    if (result == kDone) {
      delivered = static_cast<uint8_t>(delivered + deliver(handler, context));
      drop_front(i);
      restart_state();
      search_from = 0;
    } else {
      search_from = 1;
    }
  }
  if (replayed > stats_.replay_max) stats_.replay_max = replayed;
  return delivered;
}

}}  // namespace upright::fw
