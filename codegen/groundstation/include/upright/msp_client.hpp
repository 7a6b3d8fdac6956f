// An MSP v1 client: one request, one reply. SerialMspClient talks through a
// serial device (the robot's Bluetooth serial port, /dev/rfcomm0, or the
// PIL board's pseudo-terminal); tests give the same download code an
// in-process board through MspTransport.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "upright/pil_board.hpp"

namespace upright::groundstation {

class MspTransport {
 public:
  virtual ~MspTransport() = default;
  // Sends the request and returns the reply to that command ($M> or $M!).
  // Throws StepFailure (bad_input) naming the port when none comes in time.
  virtual MspReply exchange(std::uint8_t command, const std::vector<std::uint8_t>& payload) = 0;
  // Requests without payload, all sent before any reply is awaited (one
  // round trip of the link, not one each: a Bluetooth link's latency is
  // tens of milliseconds); each command's reply, or nullopt when none came
  // in time. This default asks one after the other.
  virtual std::vector<std::optional<MspReply>> exchange_all(const std::vector<std::uint8_t>& commands);
  // For messages: the port's name.
  virtual std::string name() const = 0;
};

class SerialMspClient : public MspTransport {
 public:
  // Opens `port` raw at `baud`; throws StepFailure (bad_input) naming the
  // port when it cannot be opened or is not a terminal, or the baud rate
  // is not one termios offers.
  SerialMspClient(const std::string& port, int baud, double reply_timeout_s);
  ~SerialMspClient() override;
  SerialMspClient(const SerialMspClient&) = delete;
  SerialMspClient& operator=(const SerialMspClient&) = delete;

  MspReply exchange(std::uint8_t command, const std::vector<std::uint8_t>& payload) override;
  std::vector<std::optional<MspReply>> exchange_all(const std::vector<std::uint8_t>& commands) override;
  std::string name() const override { return port_; }

 private:
  void write_all(const std::vector<std::uint8_t>& bytes);
  // Feeds what comes until `done` says so or the reply timeout passes; false then.
  template <class Done>
  bool read_until(Done done);

  std::string port_;
  int fd_ = -1;
  double reply_timeout_s_;
  MspReplyDecoder decoder_;
};

}  // namespace upright::groundstation
