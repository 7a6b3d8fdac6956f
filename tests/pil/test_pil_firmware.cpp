// The real firmware on the PIL board: it configures the MPU6050 as the spec
// says, calibrates, arms, puts out step pulses and answers MSP. Balancing
// depends on the tuned gains, so closed-loop outcomes are printed, not
// asserted; what the firmware must do whatever the gains is asserted.
#include <cstdio>

#include "pil_test_support.hpp"
#include "upright/mpu6050.hpp"

namespace upright::test {
namespace {

std::string controller_step_symbol(const RobotSpec& spec) {
  std::string ns = spec.name;
  for (char& c : ns)
    if (c == '-') c = '_';
  return ns + "::step";
}

bool wrote_register(const PilRun& run, std::uint8_t reg, std::uint8_t value) {
  for (const TwiTransaction& t : run.twi)
    if (!t.read && t.acknowledged && t.bytes.size() == 2 && t.bytes[0] == reg && t.bytes[1] == value) return true;
  return false;
}

TEST(PilFirmware, ConfiguresCalibratesArmsStepsAndAnswers) {
  const RobotSpec spec = seed_spec();
  PilOptions o = stand_options(2.0);
  poll_status(o, 0.05, 2.0, 0.05);
  o.uart.push_back({1.9, msp_request(kMspIdent)});
  o.profile_functions = {controller_step_symbol(spec), "upright::fw::robot_step", "__vector_11"};
  const PilRun run = run_pil(spec, seed_firmware(), o);
  ASSERT_EQ(run.stop_reason, "time");

  // The MPU6050 got the spec's configuration, and holds it.
  const mpu6050::RegisterSettings want = mpu6050::register_settings_for(spec.imu);
  EXPECT_TRUE(wrote_register(run, 0x6B, 0x80));  // device reset at boot
  EXPECT_TRUE(wrote_register(run, 0x6B, want.pwr_mgmt_1));
  EXPECT_TRUE(wrote_register(run, 0x19, want.smplrt_div));
  EXPECT_TRUE(wrote_register(run, 0x1A, want.config));
  EXPECT_TRUE(wrote_register(run, 0x1B, want.gyro_config));
  EXPECT_TRUE(wrote_register(run, 0x1C, want.accel_config));
  PilBoard check(spec, seed_firmware(), stand_options(0.3));
  check.run_until(0.3);
  EXPECT_EQ(check.sensor().peek_register(0x6B), want.pwr_mgmt_1);
  EXPECT_EQ(check.sensor().peek_register(0x19), want.smplrt_div);
  EXPECT_EQ(check.sensor().peek_register(0x1A), want.config);
  EXPECT_EQ(check.sensor().peek_register(0x1B), want.gyro_config);
  EXPECT_EQ(check.sensor().peek_register(0x1C), want.accel_config);

  // Disarmed through calibration, armed within boot + calibration + hold.
  const double armed_at = first_enabled(run);
  EXPECT_GT(armed_at, earliest_enable_s(spec) - 0.02);
  EXPECT_LT(armed_at, arming_deadline_s(spec));
  const auto status = status_before(run, 1.95);
  ASSERT_TRUE(status);
  EXPECT_TRUE(status->armed);
  EXPECT_EQ(status->fault, kNone);
  EXPECT_EQ(status->i2c_errors, 0);
  EXPECT_EQ(status->sensors & 1, 1);
  EXPECT_GT(status->cycle_time_us, 0);
  EXPECT_LT(status->cycle_time_us, 1e6 / spec.mcu.control_rate_hz);

  // Step pulses only while enabled, within the A4988's timing.
  for (const StepCounter& wheel : run.counters.steps) {
    EXPECT_GT(wheel.rising_edges, 0u);
    EXPECT_EQ(wheel.steps_while_disabled, 0u);
    EXPECT_EQ(wheel.short_pulses, 0u);
    EXPECT_EQ(wheel.dir_setup_violations, 0u);
    EXPECT_GE(static_cast<double>(wheel.first_edge_cycle) / spec.mcu.clock_hz, armed_at - 1e-3);
  }

  // IDENT as MultiWii 2.3 / BalancingWii.
  const auto ident = replies(run, kMspIdent);
  ASSERT_EQ(ident.size(), 1u);
  ASSERT_EQ(ident[0].payload.size(), 7u);
  EXPECT_EQ(ident[0].payload[0], 230);
  EXPECT_EQ(ident[0].payload[1], 3);

  // One control step per period; the step fits in it.
  const double period_cycles = spec.mcu.clock_hz / spec.mcu.control_rate_hz;
  const DebugPinStats& d = run.counters.debug_pin;
  EXPECT_NEAR(control_steps_per_s(run), spec.mcu.control_rate_hz, 0.01 * spec.mcu.control_rate_hz);
  EXPECT_TRUE(steady_period(run, spec)) << d.min_period_cycles << " .. " << d.max_period_cycles;
  EXPECT_LT(d.max_high_cycles, period_cycles);  // never overruns (the goal, 50 %, is reported by bench/pil)
  ASSERT_EQ(run.profiles.size(), 3u);
  const FunctionProfile& controller = run.profiles[0];
  const FunctionProfile& loop = run.profiles[1];
  const FunctionProfile& step_isr = run.profiles[2];
  EXPECT_GE(controller.calls, 400u);  // fresh samples only, from the first read on
  EXPECT_NEAR(static_cast<double>(loop.calls), static_cast<double>(d.pulses), 1.0);
  EXPECT_GT(step_isr.calls, 0u);
  EXPECT_LT(controller.max_cycles, loop.max_cycles);
  std::printf("cycles: controller %s min %llu mean %.0f max %llu; robot_step min %llu mean %.0f max %llu; "
              "debug pin high mean %.0f max %llu; step ISR min %llu max %llu; load %.1f %% at %.0f Hz\n",
              controller.name.c_str(), (unsigned long long)controller.min_cycles, controller.mean_cycles,
              (unsigned long long)controller.max_cycles, (unsigned long long)loop.min_cycles, loop.mean_cycles,
              (unsigned long long)loop.max_cycles, d.mean_high_cycles, (unsigned long long)d.max_high_cycles,
              (unsigned long long)step_isr.min_cycles, (unsigned long long)step_isr.max_cycles,
              100.0 * d.mean_high_cycles / period_cycles, spec.mcu.control_rate_hz);
  std::printf("PIL speed: %.2f simulated s per wall s\n", run.speed_ratio);
}

// Whatever the gains, the supervisor must not arm a robot leaning beyond the
// re-arm angle, and a robot moving during calibration is refused (fault 9).
TEST(PilFirmware, FromTenDegreesUnheldItNeverArms) {
  const RobotSpec spec = seed_spec();
  PilOptions o;
  o.seconds = 1.5;
  o.initial_tilt_rad = radians_from_degrees(10);
  o.stop_when_fallen = false;
  poll_status(o, 0.05, 1.5, 0.05);
  const PilRun run = run_pil(spec, seed_firmware(), o);
  EXPECT_LT(first_enabled(run, 0.05), 0);
  EXPECT_EQ(run.counters.steps[0].rising_edges + run.counters.steps[1].rising_edges, 0u);
  const auto status = status_before(run, 1.5);
  ASSERT_TRUE(status);
  EXPECT_FALSE(status->armed);
  std::printf("unheld from 10 deg: fell=%d at %.2f s, fault %d (9: moved during calibration)\n", run.fallen,
              run.fallen_at_s, status->fault);
}

// The closed loop on the floor from upright: it must arm; whether it then
// balances is the gains' business (printed).
TEST(PilFirmware, ArmsOnTheFloorAndReportsTheClosedLoop) {
  const RobotSpec spec = seed_spec();
  PilOptions o;
  o.seconds = 4.0;
  o.stop_when_fallen = false;
  poll_status(o, 0.05, 4.0, 0.1);
  const PilRun run = run_pil(spec, seed_firmware(), o);
  const double armed_at = first_enabled(run);
  EXPECT_GT(armed_at, 0);
  EXPECT_LT(armed_at, arming_deadline_s(spec));
  double max_tilt = 0;
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s > armed_at) max_tilt = std::max(max_tilt, std::fabs(s.tilt_rad));
  const auto status = status_before(run, 4.0);
  ASSERT_TRUE(status);
  std::printf("floor, upright start: armed at %.3f s; max |tilt| after arming %.2f deg; fell=%d; "
              "final status armed=%d fault %d; PIL speed %.2f x real time\n",
              armed_at, degrees_from_radians(max_tilt), run.fallen, status->armed, status->fault, run.speed_ratio);
  // Fallen (the plant's 80 deg) while the drivers still run would be a cut-off failure.
  if (run.fallen) {
    EXPECT_FALSE(enabled_at(run, run.fallen_at_s));
  }
}

}  // namespace
}  // namespace upright::test
