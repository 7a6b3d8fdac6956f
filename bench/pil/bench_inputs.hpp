// The inputs both AVR bench programs feed their controller, step by step:
// a robot near upright with sensor-like scatter (MPU6050 at +-4 g, 8192 LSB/g;
// +-250 deg/s, 131 LSB per deg/s), a drive command every 50th step. Plain
// C++ for avr-g++ and the host alike.
#pragma once

#include <stdint.h>

namespace upright_bench {

struct RawInputs {
  int16_t accel_x, accel_z, gyro_y;
  int16_t speed_command_mm_s, turn_command_dps;
  bool command_received;
};

inline uint16_t next_random(uint32_t& state) {
  state = state * 1664525u + 1013904223u;
  return static_cast<uint16_t>(state >> 16);
}

inline RawInputs bench_input(uint16_t k, uint32_t& state) {
  RawInputs in;
  in.accel_x = static_cast<int16_t>(static_cast<int16_t>(next_random(state) % 2001) - 1000);  // +-7 deg of lean
  in.accel_z = static_cast<int16_t>(8192 - static_cast<int16_t>(next_random(state) % 200));
  in.gyro_y = static_cast<int16_t>(static_cast<int16_t>(next_random(state) % 4001) - 2000);   // +-15 deg/s
  in.command_received = k % 50 == 0;
  in.speed_command_mm_s = static_cast<int16_t>(static_cast<int16_t>(next_random(state) % 601) - 300);
  in.turn_command_dps = static_cast<int16_t>(static_cast<int16_t>(next_random(state) % 181) - 90);
  return in;
}

const uint16_t kBenchSteps = 400;

}  // namespace upright_bench
