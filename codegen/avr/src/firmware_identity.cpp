#include "upright/firmware_identity.hpp"

#include <fmt/format.h>

#include <chrono>
#include <regex>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "upright/firmware_config.hpp"
#include "upright/pil_board.hpp"
#include "upright/step_failure.hpp"

namespace upright::avr {

namespace {

constexpr std::uint8_t kMspUprightVersion = 60;
constexpr std::size_t kUprightVersionSize = 9;

speed_t termios_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return B0;
  }
}

// The port, raw 8N1 at `baud`; closed when it goes out of scope.
class SerialPort {
 public:
  SerialPort(const std::string& path, int baud) : path_(path) {
    const speed_t speed = termios_speed(baud);
    if (speed == B0) throw StepFailure(FailureKind::bad_input, fmt::format("{}: unsupported baud {}", path, baud));
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd_ < 0) throw StepFailure(FailureKind::bad_input, fmt::format("cannot open serial port {}", path));
    termios t{};
    if (::tcgetattr(fd_, &t) != 0)
      throw StepFailure(FailureKind::bad_input, fmt::format("{} is not a serial port", path));
    ::cfmakeraw(&t);
    ::cfsetispeed(&t, speed);
    ::cfsetospeed(&t, speed);
    t.c_cflag |= CLOCAL | CREAD;
    if (::tcsetattr(fd_, TCSANOW, &t) != 0)
      throw StepFailure(FailureKind::bad_input, fmt::format("cannot set {} to {} baud", path, baud));
  }
  ~SerialPort() { ::close(fd_); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void write_all(const std::vector<std::uint8_t>& bytes) {
    // A full output queue drops the request; the next try sends it again.
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    (void)written;
  }
  // Feeds what arrives within `wait_ms` to `decoder`; true once it completed an UPRIGHT_VERSION reply.
  bool read_reply(MspReplyDecoder& decoder, int wait_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return false;
    std::uint8_t buffer[128];
    const ssize_t n = ::read(fd_, buffer, sizeof buffer);
    for (ssize_t i = 0; i < n; ++i)
      if (decoder.feed(buffer[i], 0) && decoder.frame().command == kMspUprightVersion && !decoder.frame().error &&
          decoder.frame().payload.size() == kUprightVersionSize)
        return true;
    return false;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

// The payload as firmware/README.md lays it out: version bytes, config id
// (u16) and spec sha (u32), little-endian.
FirmwareIdentity from_payload(const std::vector<std::uint8_t>& p) {
  FirmwareIdentity id;
  id.major = p[0];
  id.minor = p[1];
  id.patch = p[2];
  id.config_id = p[3] | (p[4] << 8);
  id.spec_sha32 = static_cast<std::uint32_t>(p[5]) | (static_cast<std::uint32_t>(p[6]) << 8) |
                  (static_cast<std::uint32_t>(p[7]) << 16) | (static_cast<std::uint32_t>(p[8]) << 24);
  return id;
}

}  // namespace

bool FirmwareIdentity::operator==(const FirmwareIdentity& o) const {
  return major == o.major && minor == o.minor && patch == o.patch && config_id == o.config_id &&
         spec_sha32 == o.spec_sha32;
}

std::string FirmwareIdentity::describe() const {
  return fmt::format("upright {}.{}.{}, config id 0x{:04X}, spec sha {:08x}", major, minor, patch, config_id,
                     spec_sha32);
}

FirmwareIdentity firmware_identity(const RobotSpec& spec, const std::string& tool_version) {
  std::smatch m;
  if (!std::regex_match(tool_version, m, std::regex("([0-9]+)\\.([0-9]+)\\.([0-9]+)")))
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("upright version '{}' is not MAJOR.MINOR.PATCH", tool_version));
  FirmwareIdentity id;
  id.major = std::stoi(m[1]);
  id.minor = std::stoi(m[2]);
  id.patch = std::stoi(m[3]);
  id.config_id = config_id(spec);
  id.spec_sha32 =
      spec.source_sha256.size() >= 8 ? static_cast<std::uint32_t>(std::stoul(spec.source_sha256.substr(0, 8), nullptr, 16)) : 0;
  return id;
}

std::optional<FirmwareIdentity> read_firmware_identity(const std::string& port, int baud, double timeout_s) {
  SerialPort serial(port, baud);
  MspReplyDecoder decoder;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    serial.write_all(msp_request(kMspUprightVersion));
    const auto retry_at = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
    while (std::chrono::steady_clock::now() < retry_at)
      if (serial.read_reply(decoder, 50)) return from_payload(decoder.frame().payload);
  }
  return std::nullopt;
}

void confirm_flashed_firmware(const RobotSpec& spec, const std::string& port, const std::string& tool_version,
                              double timeout_s, std::ostream& out) {
  const FirmwareIdentity expected = firmware_identity(spec, tool_version);
  const std::optional<FirmwareIdentity> reported = read_firmware_identity(port, spec.link.baud, timeout_s);
  if (!reported)
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("upright flash: the robot on {} did not answer MSP UPRIGHT_VERSION (60) within {:g} s "
                                  "at {} baud (the spec's link): written, but not confirmed; check that the firmware "
                                  "runs and that nothing else holds the port",
                                  port, timeout_s, spec.link.baud));
  if (*reported != expected)
    throw StepFailure(FailureKind::check_failed,
                      fmt::format("upright flash: the robot on {} reports {} (config id 0x{:04X}), but the verified "
                                  "build for {} reports {} (config id 0x{:04X})",
                                  port, reported->describe(), reported->config_id, spec.name, expected.describe(),
                                  expected.config_id));
  out << fmt::format("upright flash: read back from {}: {} (as built)\n", port, reported->describe());
}

}  // namespace upright::avr
