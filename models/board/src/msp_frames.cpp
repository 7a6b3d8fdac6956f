// MSP v1 frames: "$M<" length command payload checksum, checksum = XOR of
// length, command and payload; replies start "$M>", errors "$M!".
#include "upright/pil_board.hpp"

namespace upright {

namespace {
constexpr std::uint8_t kMspSetRawRc = 200;
}

std::vector<std::uint8_t> msp_request(std::uint8_t command, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> frame{'$', 'M', '<', static_cast<std::uint8_t>(payload.size()), command};
  std::uint8_t checksum = frame[3] ^ command;
  for (std::uint8_t b : payload) {
    frame.push_back(b);
    checksum ^= b;
  }
  frame.push_back(checksum);
  return frame;
}

std::vector<std::uint8_t> msp_set_raw_rc(const std::array<std::uint16_t, 8>& channels) {
  std::vector<std::uint8_t> payload;
  for (std::uint16_t c : channels) {  // little-endian, as MultiWii
    payload.push_back(static_cast<std::uint8_t>(c & 0xFF));
    payload.push_back(static_cast<std::uint8_t>(c >> 8));
  }
  return msp_request(kMspSetRawRc, payload);
}

std::vector<UartBurst> ground_station_traffic(double seconds) {
  std::vector<UartBurst> script;
  const std::uint8_t polls[] = {101, 108, 102, 104, 105};  // STATUS ATTITUDE RAW_IMU MOTOR RC
  for (double t = 0.05; t < seconds; t += 0.1) {
    UartBurst b;
    b.at_s = t;
    b.bytes = msp_set_raw_rc({{1500, 1500, 1500, 1500, 1500, 1500, 1500, 1500}});
    for (std::uint8_t c : polls) {
      const std::vector<std::uint8_t> r = msp_request(c);
      b.bytes.insert(b.bytes.end(), r.begin(), r.end());
    }
    script.push_back(b);
  }
  return script;
}

bool MspReplyDecoder::feed(std::uint8_t byte, double time_s) {
  switch (state_) {
    case State::idle:
      if (byte == '$') state_ = State::m;
      return false;
    case State::m:
      state_ = byte == 'M' ? State::direction : State::idle;
      return false;
    case State::direction:
      if (byte == '>' || byte == '!') {
        frame_ = MspReply{};
        frame_.error = byte == '!';
        state_ = State::length;
      } else {
        state_ = byte == '$' ? State::m : State::idle;
      }
      return false;
    case State::length:
      length_ = byte;
      checksum_ = byte;
      state_ = State::command;
      return false;
    case State::command:
      frame_.command = byte;
      checksum_ ^= byte;
      state_ = length_ ? State::payload : State::checksum;
      return false;
    case State::payload:
      frame_.payload.push_back(byte);
      checksum_ ^= byte;
      if (frame_.payload.size() == length_) state_ = State::checksum;
      return false;
    case State::checksum:
      state_ = State::idle;
      if (byte != checksum_) {
        ++checksum_errors_;
        return false;
      }
      frame_.time_s = time_s;
      return true;
  }
  return false;
}

}  // namespace upright
