// STEP/DIR/ENABLE decoding, the debug pin and the battery ADC.
#include <gtest/gtest.h>

#include <cstdlib>

#include "board_test_support.hpp"

namespace upright::test {
namespace {

TEST(PilBoardPins, StepPulsesAtAKnownRateBecomeExactMicrostepCounts) {
  const RobotSpec spec = seed_spec();
  const auto board = started_board(spec);
  // 300 pulses at 2 kHz with both DIR lines high: both forward (firmware/board/pins.hpp).
  EXPECT_EQ(exchange(*board, {'s', 0x03, 44, 1}, 1, 0.3), (Bytes{'S'}));
  const std::size_t first_burst_end = board->record().trajectory.size();
  // Then 100 with both low.
  EXPECT_EQ(exchange(*board, {'s', 0x00, 100, 0}, 1, 0.2), (Bytes{'S'}));
  run_windows_to(*board, board->time_s() + 0.005);

  const PilCounters& c = board->record().counters;
  EXPECT_EQ(c.steps[0].position, 300 - 100);
  EXPECT_EQ(c.steps[1].position, 300 - 100);
  for (const StepCounter& wheel : c.steps) {
    EXPECT_EQ(wheel.rising_edges, 400u);
    EXPECT_EQ(wheel.dir_setup_violations, 0u);
    EXPECT_EQ(wheel.short_pulses, 0u);
    EXPECT_EQ(wheel.steps_while_disabled, 0u);
  }
  // Within a burst the pulses are exactly 8000 cycles apart; the gap between
  // bursts only lowers the mean over all 400.
  EXPECT_LT(c.steps[0].mean_rate_hz(spec.mcu.clock_hz), 2000.0);
  EXPECT_GT(c.steps[0].mean_rate_hz(spec.mcu.clock_hz), 1900.0);

  // Per window the count moves by the 2 pulses that fit in 1 ms at 2 kHz.
  const auto& trajectory = board->record().trajectory;
  long largest_jump = 0;
  for (std::size_t k = 1; k < trajectory.size(); ++k)
    largest_jump = std::max(largest_jump, std::labs(trajectory[k].microsteps[0] - trajectory[k - 1].microsteps[0]));
  EXPECT_LE(largest_jump, 3);
  EXPECT_EQ(trajectory[first_burst_end - 1].microsteps[0], 300);
  EXPECT_TRUE(trajectory[first_burst_end - 10].drivers_enabled);
  EXPECT_FALSE(trajectory.back().drivers_enabled);

  // The plant got the counted positions and its free rotors followed them.
  EXPECT_EQ(board->plant().commanded_microsteps(0), 200);
  EXPECT_EQ(board->plant().commanded_microsteps(1), 200);
  EXPECT_NEAR(board->plant().actual_microsteps(0), 200, spec.actuator.stepper_driver.microsteps);
  EXPECT_NEAR(board->plant().actual_microsteps(1), 200, spec.actuator.stepper_driver.microsteps);
}

TEST(PilBoardPins, StepRateFromEdgeTimeStampsIsExact) {
  const RobotSpec spec = seed_spec();
  const auto board = started_board(spec);
  EXPECT_EQ(exchange(*board, {'s', 0x01, 200, 0}, 1, 0.2), (Bytes{'S'}));
  const StepCounter& left = board->record().counters.steps[0];
  EXPECT_EQ(left.rising_edges, 200u);
  // Timer-driven: 8000 cycles apart, up to the interrupt latency jitter.
  EXPECT_NEAR(static_cast<double>(left.last_edge_cycle - left.first_edge_cycle), 199.0 * 8000.0, 4.0);
  EXPECT_NEAR(left.mean_rate_hz(spec.mcu.clock_hz), 2000.0, 0.01);
}

TEST(PilBoardPins, DebugPinPulseWidthInCycles) {
  const auto board = started_board(seed_spec());
  EXPECT_EQ(exchange(*board, {'p'}, 1), (Bytes{'p'}));
  const DebugPinStats& d = board->record().counters.debug_pin;
  EXPECT_EQ(d.pulses, 1u);
  // _delay_loop_2(400): 4 cycles per iteration, plus the port writes around it.
  EXPECT_GE(d.min_high_cycles, 1600u);
  EXPECT_LE(d.max_high_cycles, 1610u);
}

std::uint16_t adc_reading(const RobotSpec& spec, double battery_V) {
  PilOptions options = bench_options();
  options.battery_V = battery_V;
  const auto board = started_board(spec, options);
  const Bytes reply = exchange(*board, {'a'}, 3);
  EXPECT_EQ(reply.size(), 3u);
  if (reply.size() != 3) return 0;
  EXPECT_EQ(reply[0], 'a');
  return static_cast<std::uint16_t>(reply[1] | (reply[2] << 8));
}

TEST(PilBoardPins, BatteryVoltageReachesTheAdcThroughTheDivider) {
  const RobotSpec spec = seed_spec();
  for (double volts : {11.1, 10.0}) {
    const double pin_mV = std::round(volts / spec.battery.adc_divider_ratio * 1000.0);
    const double expected = std::floor(pin_mV * 1023.0 / (spec.battery.adc_reference_V * 1000.0));
    EXPECT_EQ(adc_reading(spec, volts), expected) << volts << " V";
  }
}

}  // namespace
}  // namespace upright::test

namespace upright::test {
namespace {

TEST(PilBoardPins, EncoderLinesFollowTheDcPlantsWheelsOneWindowLate) {
  const RobotSpec spec = load_spec(UPRIGHT_DC_SPEC);
  ASSERT_EQ(spec.actuator.type, ActuatorType::dc_motor);
  PilOptions options;
  options.seconds = 0.25;
  options.initial_tilt_rad = radians_from_degrees(10);
  options.plant.friction = false;  // the gearbox would hold the wheels; let the fall turn them
  const PilRun run = run_pil(spec, test_firmware(), options);
  ASSERT_EQ(run.trajectory.size(), 250u);
  const double counts_per_rad = spec.actuator.dc_motor.encoder_counts_per_wheel_rev() / (2 * pi);
  long largest = 0;
  for (std::size_t k = 1; k < run.trajectory.size(); ++k) {
    const PilSample& s = run.trajectory[k];
    for (int w = 0; w < 2; ++w) {
      // The edges of window k-1 are put out, evenly spaced, during window k.
      const auto expected = static_cast<long>(std::floor(run.trajectory[k - 1].wheel_rad[w] * counts_per_rad));
      EXPECT_EQ(s.encoder_counts[w], expected) << "window " << k << " wheel " << w;
      largest = std::max(largest, std::labs(s.encoder_counts[w]));
    }
    // The test firmware never drives the TB6612: no duty, standby low.
    EXPECT_EQ(s.duty[0], 0.0);
    EXPECT_FALSE(s.drivers_enabled);
  }
  EXPECT_GT(largest, 10);  // the wheels did turn while the robot toppled
}

// The TB6612's PWM from Timer0 in phase-correct mode, which simavr 1.6 does
// not run: the board reads the duty from OCR0A/OCR0B (PwmDutyMeter).
TEST(PilBoardPins, PhaseCorrectPwmDutyReachesTheMotors) {
  const RobotSpec spec = load_spec(UPRIGHT_DC_SPEC);
  PilOptions options;
  options.seconds = 0.1;
  options.uart.push_back({0.02, {'m', 64, 191}});
  const PilRun run = run_pil(spec, test_firmware(), options);
  int windows = 0;
  for (const PilSample& s : run.trajectory) {
    if (s.avr_time_s < 0.03) continue;  // the command has arrived and taken effect
    ASSERT_TRUE(s.drivers_enabled) << s.avr_time_s;
    EXPECT_NEAR(s.duty[0], 64 / 255.0, 1e-12) << s.avr_time_s;
    EXPECT_NEAR(s.duty[1], 191 / 255.0, 1e-12) << s.avr_time_s;
    ++windows;
  }
  EXPECT_GT(windows, 60);
  EXPECT_GT(run.trajectory.back().wheel_rate_rad_s[0], 0);  // the motors turn the wheels forward
}

}  // namespace
}  // namespace upright::test
