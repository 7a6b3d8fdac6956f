#include "protocol/msp_encoder.hpp"

namespace upright { namespace fw {

uint8_t msp_encode(uint8_t direction, uint8_t command, const uint8_t* payload,
                   uint8_t length, uint8_t* out, uint8_t capacity) {
  if (length > kMspMaxPayload || capacity < msp_frame_size(length)) return 0;
  uint8_t checksum = static_cast<uint8_t>(length ^ command);
  out[0] = kMspPreamble0;
  out[1] = kMspPreamble1;
  out[2] = direction;
  out[3] = length;
  out[4] = command;
  for (uint8_t i = 0; i < length; ++i) {
    out[5 + i] = payload[i];
    checksum ^= payload[i];
  }
  out[5 + length] = checksum;
  return msp_frame_size(length);
}

}}  // namespace upright::fw
