#include "upright/msp_client.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "upright/step_failure.hpp"

namespace upright::groundstation {

namespace {

speed_t termios_speed(int baud, const std::string& port) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default:
      throw StepFailure(FailureKind::bad_input, fmt::format("{}: {} baud is not a rate the serial port offers", port, baud));
  }
}

}  // namespace

SerialMspClient::SerialMspClient(const std::string& port, int baud, double reply_timeout_s)
    : port_(port), reply_timeout_s_(reply_timeout_s) {
  const speed_t speed = termios_speed(baud, port);
  fd_ = ::open(port.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd_ < 0)
    throw StepFailure(FailureKind::bad_input, fmt::format("cannot open the port {}: {}", port, std::strerror(errno)));
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw StepFailure(FailureKind::bad_input, fmt::format("{} is not a serial port: {}", port, why));
  }
  ::cfmakeraw(&t);
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  t.c_cflag |= CLOCAL | CREAD;
  ::tcsetattr(fd_, TCSANOW, &t);
  ::tcflush(fd_, TCIOFLUSH);  // bytes from before: not replies to our requests
}

SerialMspClient::~SerialMspClient() {
  if (fd_ >= 0) ::close(fd_);
}

std::vector<std::optional<MspReply>> MspTransport::exchange_all(const std::vector<std::uint8_t>& commands) {
  std::vector<std::optional<MspReply>> replies;
  for (std::uint8_t command : commands) {
    try {
      replies.push_back(exchange(command, {}));
    } catch (const StepFailure&) {
      replies.push_back(std::nullopt);
    }
  }
  return replies;
}

void SerialMspClient::write_all(const std::vector<std::uint8_t>& request) {
  for (std::size_t sent = 0; sent < request.size();) {
    const ssize_t n = ::write(fd_, request.data() + sent, request.size() - sent);
    if (n < 0 && errno != EAGAIN && errno != EINTR)
      throw StepFailure(FailureKind::bad_input, fmt::format("{}: write failed: {}", port_, std::strerror(errno)));
    if (n > 0) sent += static_cast<std::size_t>(n);
    if (n <= 0) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
    }
  }
}

template <class Done>
bool SerialMspClient::read_until(Done done) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(reply_timeout_s_));
  for (;;) {
    const auto left_ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left_ms <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left_ms)) <= 0) continue;
    std::uint8_t buffer[256];
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    // A pty whose board ended, or a Bluetooth link that dropped, polls
    // readable for ever with nothing to read: say so rather than spin.
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR))
      throw StepFailure(FailureKind::bad_input, fmt::format("{}: the port closed (the robot's link went away)", port_));
    for (ssize_t i = 0; i < n; ++i)
      if (decoder_.feed(buffer[i], 0) && done(decoder_.frame())) return true;
  }
}

MspReply SerialMspClient::exchange(std::uint8_t command, const std::vector<std::uint8_t>& payload) {
  write_all(msp_request(command, payload));
  MspReply reply;
  const bool answered = read_until([&](const MspReply& frame) {
    if (frame.command != command) return false;
    reply = frame;
    return true;
  });
  if (answered) return reply;
  throw StepFailure(FailureKind::bad_input,
                    fmt::format("{}: no answer to MSP command {} within {:.1f} s (is the robot on, paired, at the "
                                "spec's baud?)",
                                port_, command, reply_timeout_s_));
}

std::vector<std::optional<MspReply>> SerialMspClient::exchange_all(const std::vector<std::uint8_t>& commands) {
  std::vector<std::uint8_t> requests;
  for (std::uint8_t command : commands) {
    const std::vector<std::uint8_t> one = msp_request(command);
    requests.insert(requests.end(), one.begin(), one.end());
  }
  write_all(requests);
  std::vector<std::optional<MspReply>> replies(commands.size());
  std::size_t missing = commands.size();
  read_until([&](const MspReply& frame) {
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (!replies[i] && commands[i] == frame.command) {
        replies[i] = frame;
        --missing;
        break;
      }
    return missing == 0;
  });
  return replies;
}

}  // namespace upright::groundstation
