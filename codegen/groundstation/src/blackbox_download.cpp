#include "upright/blackbox_download.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

#include "upright/file_io.hpp"
#include "upright/firmware_config.hpp"
#include "upright/step_failure.hpp"

namespace upright::groundstation {

namespace {

int u16_at(const std::vector<std::uint8_t>& p, std::size_t at) { return p[at] | (p[at + 1] << 8); }

MspReply checked_reply(MspTransport& link, std::uint8_t command, const std::vector<std::uint8_t>& payload) {
  MspReply r = link.exchange(command, payload);
  if (r.command != command)
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("{}: asked MSP {}, the reply is to {}", link.name(), command, r.command));
  return r;
}

// The firmware answers READ with an error while an EEPROM byte is in
// flight (the blackbox's own write, or a parameter write); a few tries.
constexpr int kReadTries = 20;
// An Arduino on USB resets when its port is opened (DTR) and its bootloader
// waits about a second before the firmware starts: the first request is
// asked again before the robot counts as silent.
constexpr int kFirstRequestTries = 3;

}  // namespace

BlackboxInfo read_blackbox_info(MspTransport& link) {
  const MspReply r = checked_reply(link, kMspBlackboxInfo, {});
  if (r.error || r.payload.size() != 10)
    throw StepFailure(FailureKind::bad_input,
                      fmt::format("{}: BLACKBOX_INFO (MSP {}) answered {} with {} bytes: is this upright's firmware?",
                                  link.name(), kMspBlackboxInfo, r.error ? "an error" : "a reply", r.payload.size()));
  BlackboxInfo i;
  i.state = r.payload[0];
  i.stored = r.payload[1] != 0;
  i.event_code = r.payload[2];
  i.samples = r.payload[3];
  i.area_bytes = u16_at(r.payload, 4);
  i.sample_rate_hz = u16_at(r.payload, 6);
  i.bytes_written = u16_at(r.payload, 8);
  return i;
}

std::vector<std::uint8_t> download_blackbox_area(MspTransport& link, double write_wait_s) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point give_up = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                       std::chrono::duration<double>(write_wait_s));
  BlackboxInfo info;
  for (int attempt = 1;; ++attempt) {
    try {
      info = read_blackbox_info(link);
      break;
    } catch (const StepFailure&) {
      if (attempt == kFirstRequestTries) throw;
    }
  }
  while (info.state != 0) {  // frozen or writing: the EEPROM holds no whole record yet
    if (Clock::now() > give_up)
      throw StepFailure(FailureKind::check_failed,
                        fmt::format("{}: the blackbox is still being written ({} bytes of {}) after {:.0f} s",
                                    link.name(), info.bytes_written, info.area_bytes, write_wait_s));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    info = read_blackbox_info(link);
  }
  if (!info.stored)
    throw StepFailure(FailureKind::check_failed,
                      fmt::format("{}: no blackbox record stored (none since the last clear, or its write was cut)",
                                  link.name()));
  std::vector<std::uint8_t> area;
  while (static_cast<int>(area.size()) < info.area_bytes) {
    const int offset = static_cast<int>(area.size());
    const int length = std::min(kBlackboxChunkBytes, info.area_bytes - offset);
    const std::vector<std::uint8_t> request = {static_cast<std::uint8_t>(offset), static_cast<std::uint8_t>(offset >> 8),
                                               static_cast<std::uint8_t>(length)};
    MspReply r;
    for (int attempt = 0; attempt < kReadTries; ++attempt) {
      r = checked_reply(link, kMspBlackboxRead, request);
      if (!r.error) break;
    }
    if (r.error || r.payload.size() != static_cast<std::size_t>(2 + length) || u16_at(r.payload, 0) != offset)
      throw StepFailure(FailureKind::bad_input,
                        fmt::format("{}: BLACKBOX_READ at byte {} of {}: {}", link.name(), offset, info.area_bytes,
                                    r.error ? fmt::format("refused {} times", kReadTries)
                                            : fmt::format("{} bytes for offset {}", r.payload.size(),
                                                          r.payload.size() >= 2 ? u16_at(r.payload, 0) : -1)));
    area.insert(area.end(), r.payload.begin() + 2, r.payload.end());
  }
  return area;
}

BlackboxRecord run_blackbox_command(const BlackboxCommand& c, std::ostream& out) {
  std::vector<std::uint8_t> area;
  std::string source;
  if (!c.image_in.empty()) {
    std::string bytes;
    try {
      bytes = read_file(c.image_in);
    } catch (const std::runtime_error& e) {
      throw StepFailure(FailureKind::bad_input, e.what());
    }
    area.assign(bytes.begin(), bytes.end());
    source = c.image_in;
  } else {
    SerialMspClient link(c.port, c.spec.link.baud, c.reply_timeout_s);
    area = download_blackbox_area(link, c.write_wait_s);
    source = c.port;
  }
  const BlackboxRecord record = parse_blackbox(area, source);
  if (c.config_id_check == ConfigIdCheck::against_spec && record.config_id != avr::config_id(c.spec))
    throw StepFailure(FailureKind::check_failed,
                      fmt::format("{}: the record's config id is 0x{:04X}, {}'s is 0x{:04X}: another firmware or spec "
                                  "(pass the spec the robot was built from)",
                                  source, record.config_id, c.spec.source_path, avr::config_id(c.spec)));
  if (!c.image_out.empty()) write_file_atomically(c.image_out, std::string(area.begin(), area.end()));
  write_file_atomically(c.csv_out, blackbox_csv(record, ImuScales::of(c.spec)));
  out << fmt::format("upright blackbox {}: {} samples at {:.0f} Hz before fault {} (config id 0x{:04X}) -> {}\n",
                     source, record.samples.size(), 1 / record.sample_period_s(), record.event_code, record.config_id,
                     c.csv_out);
  return record;
}

}  // namespace upright::groundstation
