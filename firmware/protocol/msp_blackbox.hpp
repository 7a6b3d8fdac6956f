// The blackbox's MSP commands (70 BLACKBOX_INFO, 71 BLACKBOX_READ, 72
// BLACKBOX_CLEAR; firmware/README.md "Blackbox"), answered beside
// msp_respond: the robot's loop offers each request frame here first.
// READ's bytes come straight from the EEPROM through `area`, a template
// parameter rather than a function pointer, so that the stack analysis of
// the ELF sees every call.
#pragma once

#include <stdint.h>

#include "protocol/msp.hpp"
#include "protocol/msp_encoder.hpp"
#include "protocol/msp_messages.hpp"

namespace upright { namespace fw {

// Area: `uint8_t read(uint16_t offset, uint8_t length, uint8_t* out)`, which
// copies up to length bytes of the blackbox's EEPROM area from offset and
// returns how many (0: past the end, or an EEPROM write in flight).
// Returns the reply's size, 0 when request is not a blackbox command (then
// msp_respond's); sets clear on a BLACKBOX_CLEAR.
template <class Area>
uint8_t msp_respond_blackbox(const MspFrame& request, const MspBlackboxInfo& info, Area& area, bool& clear,
                             uint8_t* reply, uint8_t capacity) {
  if (request.direction != kMspRequest) return 0;
  uint8_t payload[kMspMaxPayload];
  switch (request.command) {
    case kMspBlackboxInfo:
      return msp_encode(kMspReply, kMspBlackboxInfo, payload, msp_serialize(info, payload), reply, capacity);
    case kMspBlackboxClear:
      clear = true;
      return msp_encode(kMspReply, kMspBlackboxClear, 0, 0, reply, capacity);
    case kMspBlackboxRead: {
      MspBlackboxRead read;
      uint8_t n = 0;
      if (msp_parse(request.payload, request.length, read) && read.length <= kMspBlackboxChunkBytes) {
        n = area.read(read.offset, read.length, payload + 2);
      }
      if (n == 0 || n > kMspBlackboxChunkBytes) return msp_encode(kMspError, kMspBlackboxRead, 0, 0, reply, capacity);
      payload[0] = static_cast<uint8_t>(read.offset);
      payload[1] = static_cast<uint8_t>(read.offset >> 8);
      return msp_encode(kMspReply, kMspBlackboxRead, payload, static_cast<uint8_t>(2 + n), reply, capacity);
    }
    default: return 0;
  }
}

}}  // namespace upright::fw
