// The blackbox's EEPROM area as `upright blackbox` downloads it: parsed,
// checked (each record's magic, layout version, length and CRC-16) and
// decoded into samples, then converted to SI with the spec's IMU scales
// for the CSV. The layout and each field's quantisation: firmware/README.md
// ("Blackbox"); the firmware side: firmware/storage/blackbox.hpp.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "upright/spec.hpp"

namespace upright::groundstation {

// One sample in the firmware's units, the packing's shifts undone (each
// value is the recorded one rounded down to its field's step).
struct BlackboxSample {
  int tilt_decideg = 0;
  int gyro_pitch_lsb = 0;
  int accel_x_lsb = 0, accel_z_lsb = 0;
  int speed_command_mm_s = 0;
  int turn_command_dps = 0;
  int motor_left = 0, motor_right = 0;  // steps/s or PWM counts
  int fault_code = 0;
  bool armed = false, motors_on = false, fresh_sample = false;
};

struct BlackboxRecord {
  std::uint16_t config_id = 0;
  int event_code = 0;
  int capacity = 0;
  int steps_per_sample = 0;
  int control_rate_hz = 0;
  int event_age_steps = 0;   // control steps from the event to the last sample
  int speed_shift = 0, turn_shift = 0, accel_shift = 0, motor_shift = 0;
  bool dc_motor = false;
  int motor_full_scale = 0;  // steps/s limit, or PWM counts of duty 1
  std::vector<BlackboxSample> samples;  // oldest first

  double sample_period_s() const { return static_cast<double>(steps_per_sample) / control_rate_hz; }
  // Sample i's time from the event (the last sample's is event_age_steps later; earlier ones negative).
  double time_s(std::size_t i) const;
};

// Throws StepFailure (bad_input) naming `source` and the byte offset where
// the area is cut short or a record does not check.
BlackboxRecord parse_blackbox(const std::vector<std::uint8_t>& area, const std::string& source);

struct ImuScales {
  double gyro_rad_s_per_lsb = 0;
  double accel_m_s2_per_lsb = 0;
  static ImuScales of(const RobotSpec& spec);
};

// The documented header (units in the names), one row per sample.
std::string blackbox_csv(const BlackboxRecord& record, const ImuScales& scales);

}  // namespace upright::groundstation
