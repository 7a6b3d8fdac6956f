// MSP v1 frame encoder: writes whole frames into caller-owned memory.
#pragma once

#include <stdint.h>

#include "protocol/msp.hpp"

namespace upright { namespace fw {

// Writes '$' 'M' direction length command payload checksum into out.
// Returns the frame size, or 0 (nothing written) when length exceeds
// kMspMaxPayload or the frame does not fit in capacity.
uint8_t msp_encode(uint8_t direction, uint8_t command, const uint8_t* payload,
                   uint8_t length, uint8_t* out, uint8_t capacity);

inline uint8_t msp_frame_size(uint8_t length) {
  return static_cast<uint8_t>(length + kMspOverhead);
}

// Queues a whole frame on a transmit ring, or nothing when it lacks room: a
// half-sent frame would only make the ground station resynchronise.
template <class Ring>
bool msp_write(Ring& ring, uint8_t direction, uint8_t command, const uint8_t* payload,
               uint8_t length) {
  if (length > kMspMaxPayload || ring.free_space() < msp_frame_size(length)) return false;
  uint8_t checksum = static_cast<uint8_t>(length ^ command);
  ring.push(kMspPreamble0);
  ring.push(kMspPreamble1);
  ring.push(direction);
  ring.push(length);
  ring.push(command);
  for (uint8_t i = 0; i < length; ++i) {
    checksum ^= payload[i];
    ring.push(payload[i]);
  }
  ring.push(checksum);
  return true;
}

}}  // namespace upright::fw
