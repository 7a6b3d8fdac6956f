// AVR bench program: the generated fixed-point controller of one robot
// (UPRIGHT_GENERATED_NAMESPACE, stepper or DC), one call per bench input;
// the PIL board times each call exactly. Ends by sleeping with interrupts off.
#include <avr/interrupt.h>
#include <avr/sleep.h>

#include "bench_inputs.hpp"
#include "controller.hpp"

namespace gen = UPRIGHT_GENERATED_NAMESPACE;

volatile int32_t g_sink;

int main() {
  gen::State state;
  gen::reset(state, 0);
  uint32_t random = 1;
  for (uint16_t k = 0; k < upright_bench::kBenchSteps; ++k) {
    const upright_bench::RawInputs raw = upright_bench::bench_input(k, random);
    gen::Inputs in = gen::Inputs();
    in.accel_x = raw.accel_x;
    in.accel_z = raw.accel_z;
    in.gyro_y = raw.gyro_y;
    in.speed_command_mm_s = raw.speed_command_mm_s;
    in.turn_command_dps = raw.turn_command_dps;
    in.command_received = raw.command_received;
    // The DC robot's encoders turn a count or two per step, as when balancing.
    in.wheel_counts_left = k + (k >> 1);
    in.wheel_counts_right = k + (k >> 2);
    const gen::Outputs out = gen::step(state, in);
#if UPRIGHT_GENERATED_DC_MOTOR
    g_sink = out.duty_left ^ out.duty_right ^ out.tilt;
#else
    g_sink = out.step_rate_left ^ out.step_rate_right ^ out.tilt;
#endif
  }
  cli();
  sleep_enable();
  sleep_cpu();
}
