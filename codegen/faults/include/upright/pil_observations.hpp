// What a PIL run shows from outside the AVR: MSP STATUS replies, when the
// drivers were enabled, the loop's rate from the debug pin. Read by the
// fault matrix and by the PIL tests.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "upright/fault_matrix.hpp"

namespace upright::faults {

constexpr std::uint8_t kMspIdent = 100, kMspStatus = 101, kMspRawImu = 102, kMspRc = 105, kMspAttitude = 108;

inline int u16(const std::vector<std::uint8_t>& p, std::size_t at) { return p[at] | (p[at + 1] << 8); }
inline int s16(const std::vector<std::uint8_t>& p, std::size_t at) { return static_cast<std::int16_t>(u16(p, at)); }

struct Status {  // MSP STATUS (101): MultiWii 2.3 fields and the fault byte
  double time_s = 0;
  int cycle_time_us = 0, i2c_errors = 0, sensors = 0;
  bool armed = false;
  int fault = 0;
};

std::vector<Status> statuses(const PilRun& run);
std::vector<MspReply> replies(const PilRun& run, std::uint8_t command);
std::optional<Status> status_before(const PilRun& run, double t);  // the last answered before t

// A STATUS request every `period_s` from `from_s` to `to_s`, as a ground station polls.
void poll_status(PilOptions& o, double from_s, double to_s, double period_s = 0.02);

double first_enabled(const PilRun& run, double from_s = 0);  // negative: never
// Drivers enabled before this are the reset state, not an arming: the A4988
// carrier pulls ENABLE low until the firmware drives the pin.
inline constexpr double kResetState_s = 0.05;
double first_armed(const PilRun& run);  // first_enabled after the reset state; negative: never
double first_disabled(const PilRun& run, double from_s);     // negative: never
bool enabled_at(const PilRun& run, double t);

// The bench stand: body clamped upright, wheels free; the outcome is the firmware's alone.
PilOptions stand_options(double seconds);

// Boot (the sensor's 100 ms reset), then the later of the gyro calibration
// (kCalibrationSamples steps) and the battery monitor's first verdict (it
// starts low and needs kBatteryTripMs of good samples), then the
// supervisor's re-arm hold (kRearmHoldMs).
double earliest_enable_s(const RobotSpec& spec, const FirmwareConstants& constants);
inline double earliest_enable_s(const FaultContext& c) { return earliest_enable_s(c.spec, c.constants); }
// The earliest enable plus the set-up beyond the sensor's reset (EEPROM,
// registers: a few ms) and the step the hold completes in and the next.
double arming_deadline_s(const RobotSpec& spec, const FirmwareConstants& constants);
inline double arming_deadline_s(const FaultContext& c) { return arming_deadline_s(c.spec, c.constants); }

// Control steps per simulated second since the timer started, from the debug pin.
double control_steps_per_s(const PilRun& run);
// Rising edge to rising edge within 1 % of the control period (wake-up
// jitter behind a step-pulse interrupt is far below a missed tick).
bool steady_period(const PilRun& run, const RobotSpec& spec);

inline double step_s(const RobotSpec& spec) { return 1.0 / spec.mcu.control_rate_hz; }

}  // namespace upright::faults
