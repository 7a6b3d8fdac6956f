#include "upright/config_id.hpp"
#include "upright/firmware_config.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <kainjow/mustache.hpp>
#include <sstream>

#include "upright/generate.hpp"

namespace upright::avr {

namespace {

using kainjow::mustache::data;
using kainjow::mustache::mustache;

// Firmware policy that the spec does not (yet) carry; named here so that the
// report and the README can state them.
const int kSensorFaultDetectMs = 20;      // zero, frozen, I2C errors: motors off within this
const int kAccelNormDetectMs = 100;       // |a| outside 1 g +- tolerance for this long
const int kAccelNormTolerancePermille = 500;
const int kCalibrationSamples = 256;
const double kCalibrationStillDps = 2.0;  // gyro spread allowed while calibrating
const int kRearmHoldMs = 500;
const double kBatteryRecoverMarginV = 0.3;
const int kBatteryTripMs = 1000;          // motor current sags the pack for milliseconds
const double kLedSlotS = 0.128;
const int kStepTimerPrescaler = 8;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hex2(int v) { return fmt::format("{:02X}", v); }
std::string flag(bool b) { return b ? "true" : "false"; }

int range_select(int value, std::initializer_list<int> allowed, const char* what) {
  int i = 0;
  for (int a : allowed) {
    if (a == value) return i;
    ++i;
  }
  throw FirmwareConfigError(fmt::format("{} {} is not one the MPU6050 offers", what, value));
}

// SMPLRT_DIV: the gyro output rate is 1 kHz with the DLPF on (DLPF_CFG 1..6),
// 8 kHz with it off (0 or 7).
int sample_rate_divider(const ImuSpec& imu) {
  const double output_hz = (imu.dlpf_cfg == 0 || imu.dlpf_cfg == 7) ? 8000.0 : 1000.0;
  const double div = output_hz / imu.sample_rate_hz - 1.0;
  const long rounded = std::lround(div);
  if (rounded < 0 || rounded > 255 || std::abs(div - rounded) > 1e-9)
    throw FirmwareConfigError(fmt::format("imu.sample_rate_hz {} is not {} Hz / (1 + SMPLRT_DIV)",
                                          imu.sample_rate_hz, output_hz));
  return static_cast<int>(rounded);
}

void set_stepper(data& d, const RobotSpec& spec) {
  const StepperDriverSpec& drv = spec.actuator.stepper_driver;
  const auto ms = a4988_microstep_pins(drv.microsteps);
  const double counts_per_rad = spec.actuator.stepper.full_steps_per_rev * drv.microsteps / (2 * pi);
  const double delta = spec.controller.limits.max_wheel_accel_rad_s2 * counts_per_rad / spec.mcu.control_rate_hz;
  const double tick_hz = spec.mcu.clock_hz / kStepTimerPrescaler;
  if (drv.max_step_rate_hz < 1 || drv.max_step_rate_hz > 32767 || tick_hz / drv.max_step_rate_hz < 50)
    throw FirmwareConfigError(fmt::format("actuator.driver.max_step_rate_hz {} outside 1..32767 or under 50 timer "
                                          "ticks per step", drv.max_step_rate_hz));
  data s;
  s.set("microsteps", std::to_string(drv.microsteps));
  // One wheel turn a second, or the driver's limit: the wiring self-test's pulse.
  s.set("wiring_pulse_step_rate_hz",
        std::to_string(std::min<long>(std::lround(spec.actuator.stepper.full_steps_per_rev * drv.microsteps),
                                      std::lround(drv.max_step_rate_hz / 4))));
  s.set("ms1", flag(ms[0]));
  s.set("ms2", flag(ms[1]));
  s.set("ms3", flag(ms[2]));
  s.set("max_step_rate_hz", std::to_string(std::lround(drv.max_step_rate_hz)));
  s.set("step_timer_hz", std::to_string(std::lround(tick_hz)));
  s.set("max_step_rate_delta", std::to_string(std::max(1L, std::min(65535L, std::lround(delta)))));
  d.set("stepper", s);
  d.set("dc_motor", data(false));
  d.set("dc_motor_flag", "0");
}

void set_dc_motor(data& d, const RobotSpec& spec) {
  const DcDriverSpec& drv = spec.actuator.dc_driver;
  // Timer0 phase-correct 8-bit PWM at prescaler 1: clock / 510.
  const double pwm_hz = spec.mcu.clock_hz / 510.0;
  if (drv.pwm_resolution_counts != 255)
    throw FirmwareConfigError(fmt::format("actuator.driver.pwm_resolution_counts {}: Timer0's 8-bit PWM has 255",
                                          drv.pwm_resolution_counts));
  if (std::abs(drv.pwm_frequency_hz - pwm_hz) > 0.01 * pwm_hz)
    throw FirmwareConfigError(fmt::format("actuator.driver.pwm_frequency_hz {}: Timer0 phase-correct PWM gives {:.0f} Hz",
                                          drv.pwm_frequency_hz, pwm_hz));
  data s;
  s.set("pwm_frequency_hz", fmt::format("{:.0f}", pwm_hz));
  s.set("pwm_top", "255");
  s.set("pwm_resolution_counts", std::to_string(drv.pwm_resolution_counts));
  d.set("dc_motor", s);
  d.set("stepper", data(false));
  d.set("dc_motor_flag", "1");
}

// The tool, the spec and the robot the header is for.
void set_identity(data& d, const RobotSpec& spec, const std::string& tool_version) {
  d.set("tool_version", tool_version);
  d.set("spec_file", std::filesystem::path(spec.source_path).filename().string());
  d.set("spec_sha256", spec.source_sha256);
  d.set("robot", spec.name);
  d.set("controller_namespace", fixedpoint::robot_identifier(spec.name));
  d.set("config_id_hex", fmt::format("{:04X}", config_id(spec)));
}

// The clock and Timer2's control interrupt.
void set_control_timer(data& d, const McuSpec& mcu) {
  const Timer2Setting t2 = control_timer(mcu.clock_hz, mcu.control_rate_hz);
  d.set("clock_hz", std::to_string(std::lround(mcu.clock_hz)));
  d.set("control_rate_hz", std::to_string(std::lround(mcu.control_rate_hz)));
  d.set("control_clock_select", std::to_string(t2.clock_select));
  d.set("control_prescaler", std::to_string(t2.prescaler));
  d.set("control_timer_top", std::to_string(t2.top));
  d.set("control_timer_counts", std::to_string(t2.top + 1));
  d.set("control_period_us", std::to_string(std::lround(1e6 / mcu.control_rate_hz)));
}

// The MPU6050's bus, registers and scales, and the firmware's sensor checks.
void set_imu(data& d, const McuSpec& mcu, const ImuSpec& imu) {
  const double gyro_lsb_per_dps = imu.gyro_lsb_per_dps();
  d.set("imu_address_hex", hex2(imu.i2c_address));
  d.set("i2c_clock_hz", std::to_string(std::lround(imu.i2c_clock_hz)));
  d.set("twi_bit_rate", std::to_string(twi_bit_rate(mcu.clock_hz, imu.i2c_clock_hz)));
  d.set("smplrt_div", std::to_string(sample_rate_divider(imu)));
  d.set("imu_sample_rate_hz", std::to_string(std::lround(imu.sample_rate_hz)));
  if (imu.dlpf_cfg < 0 || imu.dlpf_cfg > 6) throw FirmwareConfigError("imu.dlpf_cfg outside 0..6");
  d.set("mpu_config", std::to_string(imu.dlpf_cfg));
  d.set("gyro_config_hex", hex2(range_select(imu.gyro_range_dps, {250, 500, 1000, 2000}, "gyro range") << 3));
  d.set("accel_config_hex", hex2(range_select(imu.accel_range_g, {2, 4, 8, 16}, "accelerometer range") << 3));
  d.set("gyro_range_dps", std::to_string(imu.gyro_range_dps));
  d.set("accel_range_g", std::to_string(imu.accel_range_g));
  d.set("accel_lsb_per_g", std::to_string(std::lround(imu.accel_lsb_per_g())));
  d.set("gyro_lsb_per_dps_x10", std::to_string(std::lround(10 * gyro_lsb_per_dps)));
  d.set("sensor_fault_detect_ms", std::to_string(kSensorFaultDetectMs));
  d.set("accel_norm_detect_ms", std::to_string(kAccelNormDetectMs));
  d.set("accel_norm_tolerance_permille", std::to_string(kAccelNormTolerancePermille));
  d.set("calibration_samples", std::to_string(kCalibrationSamples));
  d.set("calibration_still_spread_lsb", std::to_string(std::lround(kCalibrationStillDps * gyro_lsb_per_dps)));
}

// The HC-05's UART and the commands it carries, with their limits.
void set_link_and_limits(data& d, const RobotSpec& spec) {
  const UartSetting uart = uart_setting(spec.mcu.clock_hz, spec.link.baud);
  const double rad_to_decideg = 1800.0 / pi;
  d.set("baud", std::to_string(spec.link.baud));
  d.set("ubrr", std::to_string(uart.ubrr));
  d.set("baud_actual", fmt::format("{:.0f}", uart.actual_baud));
  d.set("baud_error_permille", fmt::format("{:.1f}", 1000 * uart.error_fraction));
  d.set("link_timeout_ms", std::to_string(std::lround(spec.link.timeout_s * 1000)));
  d.set("max_speed_mm_s", std::to_string(std::lround(spec.controller.limits.max_speed_m_s * 1000)));
  d.set("max_turn_dps", std::to_string(std::lround(degrees_from_radians(spec.controller.limits.max_turn_rate_rad_s))));
  d.set("fall_cutoff_decideg", std::to_string(std::lround(spec.controller.limits.fall_cutoff_rad * rad_to_decideg)));
  d.set("rearm_tilt_decideg", std::to_string(std::lround(spec.controller.limits.rearm_tilt_rad * rad_to_decideg)));
  d.set("rearm_hold_ms", std::to_string(kRearmHoldMs));
}

// The battery's cut-off, its divider into the ADC, and the status LED's slots.
void set_battery_and_led(data& d, const RobotSpec& spec) {
  const BatterySpec& bat = spec.battery;
  d.set("battery_cutoff_mv", std::to_string(std::lround(bat.low_cutoff_V * 1000)));
  d.set("battery_recover_mv", std::to_string(std::lround((bat.low_cutoff_V + kBatteryRecoverMarginV) * 1000)));
  d.set("battery_divider_permille", std::to_string(std::lround(bat.adc_divider_ratio * 1000)));
  d.set("adc_reference_mv", std::to_string(std::lround(bat.adc_reference_V * 1000)));
  d.set("battery_trip_ms", std::to_string(kBatteryTripMs));
  if ((bat.low_cutoff_V + kBatteryRecoverMarginV) / bat.adc_divider_ratio >= bat.adc_reference_V)
    throw FirmwareConfigError("battery: the cut-off voltage through the divider exceeds the ADC reference");
  d.set("led_slot_shift", std::to_string(std::max(0L, std::lround(std::log2(kLedSlotS * spec.mcu.control_rate_hz)))));
}

data template_data(const RobotSpec& spec, const std::string& tool_version) {
  if (spec.mcu.control_rate_hz > spec.imu.sample_rate_hz)
    throw FirmwareConfigError(fmt::format("mcu.control_rate_hz {} above imu.sample_rate_hz {}: samples would repeat",
                                          spec.mcu.control_rate_hz, spec.imu.sample_rate_hz));
  // In the order of the checks each makes, so that a spec with several
  // faults is told the same first one.
  data d;
  set_control_timer(d, spec.mcu);
  set_link_and_limits(d, spec);
  set_identity(d, spec, tool_version);
  set_imu(d, spec.mcu, spec.imu);
  set_battery_and_led(d, spec);
  if (spec.actuator.type == ActuatorType::stepper) {
    set_stepper(d, spec);
  } else {
    set_dc_motor(d, spec);
  }
  return d;
}

}  // namespace

Timer2Setting control_timer(double clock_hz, double rate_hz) {
  // Timer2's prescalers and their CS22..CS20 codes.
  const std::array<std::pair<int, int>, 7> prescalers = {
      {{1, 1}, {8, 2}, {32, 3}, {64, 4}, {128, 5}, {256, 6}, {1024, 7}}};
  for (const auto& [prescaler, cs] : prescalers) {
    const double counts = clock_hz / (prescaler * rate_hz);
    const long n = std::lround(counts);
    if (n >= 2 && n <= 256 && std::abs(counts - n) < 1e-9) return Timer2Setting{cs, prescaler, static_cast<int>(n - 1)};
  }
  throw FirmwareConfigError(fmt::format("mcu.control_rate_hz {}: Timer2 cannot divide {} Hz into it exactly",
                                        rate_hz, clock_hz));
}

UartSetting uart_setting(double clock_hz, int baud) {
  if (baud <= 0) throw FirmwareConfigError("link.baud must be positive");
  const long ubrr = std::lround(clock_hz / (8.0 * baud)) - 1;
  if (ubrr < 0 || ubrr > 4095) throw FirmwareConfigError(fmt::format("link.baud {} outside the UART's range", baud));
  UartSetting u;
  u.ubrr = static_cast<int>(ubrr);
  u.actual_baud = clock_hz / (8.0 * (ubrr + 1));
  u.error_fraction = u.actual_baud / baud - 1.0;
  // Both ends' errors add up; 2.5 % is what 8N1 frames tolerate from one side.
  if (std::abs(u.error_fraction) > 0.025)
    throw FirmwareConfigError(fmt::format("link.baud {}: the UART makes {:.0f} baud ({:+.1f} %)", baud, u.actual_baud,
                                          100 * u.error_fraction));
  return u;
}

int twi_bit_rate(double clock_hz, double scl_hz) {
  const long twbr = std::lround((clock_hz / scl_hz - 16.0) / 2.0);
  if (twbr < 10 || twbr > 255)
    throw FirmwareConfigError(fmt::format("imu.i2c_clock_hz {}: TWBR {} outside 10..255", scl_hz, twbr));
  return static_cast<int>(twbr);
}

std::array<bool, 3> a4988_microstep_pins(int microsteps) {
  switch (microsteps) {
    case 1: return {false, false, false};
    case 2: return {true, false, false};
    case 4: return {false, true, false};
    case 8: return {true, true, false};
    case 16: return {true, true, true};
  }
  throw FirmwareConfigError(fmt::format("actuator.driver.microsteps {}: the A4988 offers 1, 2, 4, 8, 16", microsteps));
}

unsigned config_id(const RobotSpec& spec) { return spec_config_id(spec); }

std::string render_firmware_config(const RobotSpec& spec, const std::string& templates_dir,
                                   const std::string& tool_version) {
  const data d = template_data(spec, tool_version);
  mustache tmpl{read_text(std::filesystem::path(templates_dir) / "firmware_config.hpp.mustache")};
  if (!tmpl.is_valid()) throw std::runtime_error("firmware_config.hpp.mustache: " + tmpl.error_message());
  std::string text = tmpl.render(d);
  if (!tmpl.is_valid()) throw std::runtime_error("firmware_config.hpp.mustache: " + tmpl.error_message());
  return text;
}

}  // namespace upright::avr
