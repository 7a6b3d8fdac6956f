// The firmware's build-time config header: the spec-derived constants the
// AVR firmware needs that are not controller gains (register values, timer
// reloads, baud divisor, safety thresholds), computed and range-checked
// here and rendered through templates/firmware_config.hpp.mustache.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "upright/spec.hpp"

namespace upright::avr {

// A spec the ATmega328P firmware cannot realise (e.g. a baud rate the UART
// cannot make within 2.5 %, a control rate Timer2 cannot divide exactly).
struct FirmwareConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Timer2Setting {
  int clock_select = 0;  // TCCR2B CS22..CS20
  int prescaler = 0;
  int top = 0;           // OCR2A; the period is prescaler * (top + 1) cycles
};

struct UartSetting {
  int ubrr = 0;          // double-speed mode
  double actual_baud = 0;
  double error_fraction = 0;
};

// Timer2 CTC setting for rate_hz at clock_hz, exact, with the smallest prescaler.
Timer2Setting control_timer(double clock_hz, double rate_hz);
UartSetting uart_setting(double clock_hz, int baud);
// TWBR at prescaler 1: SCL = clock / (16 + 2 TWBR).
int twi_bit_rate(double clock_hz, double scl_hz);
// A4988 MS1..MS3 levels for 1, 2, 4, 8 or 16 microsteps.
std::array<bool, 3> a4988_microstep_pins(int microsteps);
// 16-bit id of the spec for the EEPROM record (first bytes of its sha256).
unsigned config_id(const RobotSpec& spec);

// The rendered header; throws FirmwareConfigError, or std::runtime_error
// when the template cannot be read.
std::string render_firmware_config(const RobotSpec& spec, const std::string& templates_dir,
                                   const std::string& tool_version);

}  // namespace upright::avr
