// `upright blackbox`: the robot's blackbox over MSP (70 BLACKBOX_INFO, 71
// BLACKBOX_READ; firmware/README.md "Blackbox"), checked, decoded and
// written as CSV in SI units.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "upright/blackbox_record.hpp"
#include "upright/msp_client.hpp"
#include "upright/spec.hpp"

namespace upright::groundstation {

// MSP command numbers of the blackbox (firmware/protocol/msp.hpp).
constexpr std::uint8_t kMspBlackboxInfo = 70;
constexpr std::uint8_t kMspBlackboxRead = 71;
constexpr std::uint8_t kMspBlackboxClear = 72;
constexpr int kBlackboxChunkBytes = 30;  // a READ reply's data: the firmware's 32-byte payload less the offset

struct BlackboxInfo {
  int state = 0;        // 0 recording, 1 frozen, 2 writing to EEPROM
  bool stored = false;
  int event_code = 0;
  int samples = 0;
  int area_bytes = 0;
  int sample_rate_hz = 0;
  int bytes_written = 0;
};

// Throws StepFailure (bad_input) on a reply that is not INFO's.
BlackboxInfo read_blackbox_info(MspTransport& link);

// The whole EEPROM area, once the firmware is not writing it (waits up to
// write_wait_s); the first INFO is asked up to three times (an Arduino on
// USB resets when its port opens). Throws StepFailure: check_failed when no record is stored,
// bad_input naming the port when the robot does not answer or answers
// something else.
std::vector<std::uint8_t> download_blackbox_area(MspTransport& link, double write_wait_s);

// Whether the record must come from the firmware of the spec given.
enum class ConfigIdCheck { against_spec, none };

struct BlackboxCommand {
  std::string port;          // a serial device; or
  std::string image_in;      // a saved area image instead of a robot
  std::string image_out;     // optional: keep the downloaded bytes
  std::string csv_out;
  RobotSpec spec;            // IMU scales, link baud
  ConfigIdCheck config_id_check = ConfigIdCheck::against_spec;
  double reply_timeout_s = 1.0;
  double write_wait_s = 10.0;
};

// Downloads (or reads), checks and decodes, then writes the CSV
// atomically; nothing is written when any of it fails (a record of another
// config id than the spec's is a check failure, both ids named). Prints a
// summary.
BlackboxRecord run_blackbox_command(const BlackboxCommand& command, std::ostream& out);

}  // namespace upright::groundstation
