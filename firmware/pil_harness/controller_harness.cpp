// The generated controller alone on the AVR, for PIL's bit-exact check
// (`upright verify SPEC --level pil`): the host writes one request into the
// mailbox through simavr's view of RAM, the AVR runs it and clears the
// command byte when the result is in place. No peripheral is involved, so the
// check does not depend on how simavr models the TWI or the UART.
//
// The host waits for upright_harness_ready before its first request (the
// start-up code clears .bss, the mailbox with it).
//
// Mailbox (little-endian, as the AVR stores integers):
//   request[0]   command: 0 idle/done, 1 reset, 2 step
//   reset:  request[1..4]  gyro bias, gyro LSB x 2^-8 (int32)
//   step:   request[1..]   accel_x, accel_z, gyro_y (int16), wheel counts
//                          left, right (int32), speed_command_mm_s,
//                          turn_command_dps (int16), command_received (byte)
//   result[0..16]          output 0 and 1 (step rate or duty, int32), tilt,
//                          tilt_setpoint (int32), motors_enabled (byte)
#include <stdint.h>

#include "controller.hpp"
#include "upright_firmware_config.hpp"  // the generated namespace

namespace gen = UPRIGHT_GENERATED_NAMESPACE;

extern "C" {
volatile uint8_t upright_harness_request[20];
volatile uint8_t upright_harness_result[17];
volatile uint8_t upright_harness_ready;  // set once the C start-up has cleared RAM
}

namespace {

gen::State g_state;

int32_t take(uint8_t& at, uint8_t bytes) {
  uint32_t v = 0;
  for (uint8_t i = 0; i < bytes; ++i) v |= static_cast<uint32_t>(upright_harness_request[at + i]) << (8 * i);
  at = static_cast<uint8_t>(at + bytes);
  if (bytes == 2) return static_cast<int16_t>(v);
  return static_cast<int32_t>(v);
}

void put(uint8_t& at, int32_t value) {
  const uint32_t v = static_cast<uint32_t>(value);
  for (uint8_t i = 0; i < 4; ++i) upright_harness_result[at + i] = static_cast<uint8_t>(v >> (8 * i));
  at = static_cast<uint8_t>(at + 4);
}

// Kept out of line so that the step's cycles can be timed on its own.
__attribute__((noinline)) gen::Outputs run_step(const gen::Inputs& in) { return gen::step(g_state, in); }

void step() {
  uint8_t at = 1;
  gen::Inputs in = gen::Inputs();
  in.accel_x = static_cast<int16_t>(take(at, 2));
  in.accel_z = static_cast<int16_t>(take(at, 2));
  in.gyro_y = static_cast<int16_t>(take(at, 2));
  in.wheel_counts_left = take(at, 4);
  in.wheel_counts_right = take(at, 4);
  in.speed_command_mm_s = static_cast<int16_t>(take(at, 2));
  in.turn_command_dps = static_cast<int16_t>(take(at, 2));
  in.command_received = upright_harness_request[at] != 0;
  const gen::Outputs out = run_step(in);
  uint8_t o = 0;
#if UPRIGHT_GENERATED_DC_MOTOR
  put(o, out.duty_left);
  put(o, out.duty_right);
#else
  put(o, out.step_rate_left);
  put(o, out.step_rate_right);
#endif
  put(o, out.tilt);
  put(o, out.tilt_setpoint);
  upright_harness_result[o] = out.motors_enabled ? 1 : 0;
}

}  // namespace

int main() {
  upright_harness_ready = 1;
  for (;;) {
    const uint8_t command = upright_harness_request[0];
    if (command == 0) continue;
    if (command == 1) {
      uint8_t at = 1;
      gen::reset(g_state, take(at, 4));
    } else if (command == 2) {
      step();
    }
    upright_harness_request[0] = 0;
  }
}
