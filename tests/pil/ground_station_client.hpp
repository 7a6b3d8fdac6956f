// A ground station for the tests: an MSP v1 client over a pseudo-terminal,
// written here from the protocol (firmware/protocol/msp.hpp's comment, the
// MultiWii 2.3 frame), not from the firmware's parser nor the PIL board's
// reply decoder, so that a mistake shared by those two would show.
//
// The client does not own the clock: `wait_a_little` advances whatever runs
// the robot (a PilBoard stepped in this thread, or the wall clock while a
// child process runs) between reads.
#pragma once

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace upright::test {

struct GroundStationReply {
  std::uint8_t command = 0;
  bool error = false;  // '$M!'
  std::vector<std::uint8_t> payload;
};

class GroundStation {
 public:
  GroundStation(const std::string& pty_path, std::function<void()> wait_a_little)
      : wait_a_little_(std::move(wait_a_little)) {
    fd_ = ::open(pty_path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw std::runtime_error("cannot open " + pty_path);
    termios raw{};
    ::tcgetattr(fd_, &raw);
    ::cfmakeraw(&raw);
    ::tcsetattr(fd_, TCSANOW, &raw);
  }
  ~GroundStation() { ::close(fd_); }
  GroundStation(const GroundStation&) = delete;
  GroundStation& operator=(const GroundStation&) = delete;

  void send_bytes(const std::vector<std::uint8_t>& bytes) {
    std::size_t done = 0;
    for (int tries = 0; done < bytes.size() && tries < 1000; ++tries) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n > 0) done += static_cast<std::size_t>(n);
      else wait_a_little_();
    }
    if (done < bytes.size()) throw std::runtime_error("the pty does not take the request");
  }

  static std::vector<std::uint8_t> frame(std::uint8_t command, const std::vector<std::uint8_t>& payload = {}) {
    const auto length = static_cast<std::uint8_t>(payload.size());
    std::vector<std::uint8_t> f;
    f.reserve(payload.size() + 6);
    for (std::uint8_t b : {std::uint8_t('$'), std::uint8_t('M'), std::uint8_t('<'), length, command}) f.push_back(b);
    std::uint8_t x = length ^ command;
    for (std::uint8_t b : payload) {
      f.push_back(b);
      x ^= b;
    }
    f.push_back(x);
    return f;
  }

  // Sends the request, then reads until the reply to `command` comes (other
  // replies are dropped) or `waits` calls of wait_a_little have passed.
  std::optional<GroundStationReply> ask(std::uint8_t command, const std::vector<std::uint8_t>& payload = {},
                                        int waits = 400) {
    send_bytes(frame(command, payload));
    for (int i = 0; i < waits; ++i) {
      read_available();
      while (std::optional<GroundStationReply> r = next_reply())
        if (r->command == command) return r;
      wait_a_little_();
    }
    return std::nullopt;
  }

  std::uint64_t bad_checksums() const { return bad_checksums_; }

 private:
  void read_available() {
    std::uint8_t buffer[256];
    for (;;) {
      const ssize_t n = ::read(fd_, buffer, sizeof buffer);
      if (n <= 0) return;
      received_.insert(received_.end(), buffer, buffer + n);
    }
  }

  // The first whole frame in what was received, or nothing while it is still
  // incomplete; bytes before a '$M>' or '$M!' are skipped.
  std::optional<GroundStationReply> next_reply() {
    for (;;) {
      std::size_t start = 0;
      while (start + 2 < received_.size() &&
             !(received_[start] == '$' && received_[start + 1] == 'M' &&
               (received_[start + 2] == '>' || received_[start + 2] == '!')))
        ++start;
      received_.erase(received_.begin(), received_.begin() + static_cast<long>(start));
      if (received_.size() < 6) return std::nullopt;
      const std::size_t length = received_[3];
      if (received_.size() < length + 6) return std::nullopt;
      std::uint8_t x = 0;
      for (std::size_t i = 3; i < length + 5; ++i) x ^= received_[i];
      GroundStationReply r;
      r.error = received_[2] == '!';
      r.command = received_[4];
      r.payload.assign(received_.begin() + 5, received_.begin() + 5 + static_cast<long>(length));
      const bool intact = x == received_[length + 5];
      received_.erase(received_.begin(), received_.begin() + static_cast<long>(intact ? length + 6 : 1));
      if (intact) return r;
      ++bad_checksums_;
    }
  }

  int fd_ = -1;
  std::function<void()> wait_a_little_;
  std::vector<std::uint8_t> received_;
  std::uint64_t bad_checksums_ = 0;
};

inline int le16(const std::vector<std::uint8_t>& p, std::size_t at) { return p.at(at) | (p.at(at + 1) << 8); }
inline int signed_le16(const std::vector<std::uint8_t>& p, std::size_t at) {
  return static_cast<std::int16_t>(le16(p, at));
}

}  // namespace upright::test
