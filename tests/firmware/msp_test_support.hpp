// Helpers shared by the MSP tests: build frames byte by byte (independently
// of the encoder under test) and collect what the parser delivers.
#pragma once

#include <cstdint>
#include <vector>

#include "protocol/msp_parser.hpp"

namespace upright::fw::test {

struct ReceivedFrame {
  uint8_t direction;
  uint8_t command;
  std::vector<uint8_t> payload;
  bool operator==(const ReceivedFrame& o) const {
    return direction == o.direction && command == o.command && payload == o.payload;
  }
};

inline std::vector<uint8_t> hand_frame(uint8_t direction, uint8_t command,
                                       const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> bytes = {'$', 'M', direction, static_cast<uint8_t>(payload.size()), command};
  uint8_t checksum = static_cast<uint8_t>(payload.size()) ^ command;
  for (uint8_t b : payload) {
    bytes.push_back(b);
    checksum ^= b;
  }
  bytes.push_back(checksum);
  return bytes;
}

class FrameCollector {
 public:
  explicit FrameCollector(MspParser::Role role = MspParser::kAcceptRequests) : parser(role) {}

  // Feeds bytes; returns the largest number of frames any single byte produced.
  unsigned feed(const std::vector<uint8_t>& bytes) {
    unsigned most = 0;
    for (uint8_t b : bytes) {
      const unsigned n = parser.feed(b, &FrameCollector::on_frame, this);
      if (n > most) most = n;
    }
    return most;
  }

  MspParser parser;
  std::vector<ReceivedFrame> frames;

 private:
  static void on_frame(void* context, const MspFrame& frame) {
    auto* self = static_cast<FrameCollector*>(context);
    self->frames.push_back({frame.direction, frame.command,
                            std::vector<uint8_t>(frame.payload, frame.payload + frame.length)});
  }
};

}  // namespace upright::fw::test
