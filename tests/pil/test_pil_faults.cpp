// The fault matrix on the real firmware (label fault). Sensor, bus, link and
// battery faults run on the bench stand (body clamped), where the outcome is
// the firmware's alone; the push beyond recovery runs on the floor. Bounds
// come from the firmware's built config (detection within kSensorFaultDetectMs,
// battery trip kBatteryTripMs, link timeout kLinkTimeoutMs) plus one step.
#include <cstdio>

#include "pil_test_support.hpp"

namespace upright::test {
namespace {

constexpr double kFaultAt_s = 1.8;  // after arming (arming_deadline_s is ~1.66 s)

double step_s(const RobotSpec& spec) { return 1.0 / spec.mcu.control_rate_hz; }
double sensor_bound_s() { return firmware_constant("kSensorFaultDetectMs") * 1e-3; }

PilRun run_with_fault_at(double at_s, const Mpu6050Faults& f, double seconds) {
  PilOptions o = stand_options(seconds);
  o.sensor_faults.push_back({at_s, f});
  poll_status(o, 0.05, seconds);
  return run_pil(seed_spec(), seed_firmware(), o);
}

// Armed before the fault, motors off within the bound after it, with `fault` reported.
void expect_disarmed_within(const PilRun& run, double at_s, double bound_s, int fault) {
  const RobotSpec spec = seed_spec();
  ASSERT_TRUE(enabled_at(run, at_s - 0.01)) << "not armed before the fault";
  const double off = first_disabled(run, at_s);
  ASSERT_GT(off, 0) << "motors never disabled";
  EXPECT_LE(off - at_s, bound_s + 2 * step_s(spec));
  const auto status = status_before(run, run.simulated_s);
  ASSERT_TRUE(status);
  EXPECT_FALSE(status->armed);
  EXPECT_EQ(status->fault, fault);
  std::printf("fault %d: motors off %.1f ms after onset (bound %.0f ms)\n", fault, (off - at_s) * 1e3, bound_s * 1e3);
}

void expect_refused(const PilRun& run, int fault) {
  EXPECT_LT(first_enabled(run, 0.05), 0);
  EXPECT_EQ(run.counters.steps[0].rising_edges + run.counters.steps[1].rising_edges, 0u);
  const auto status = status_before(run, run.simulated_s);
  ASSERT_TRUE(status) << "MSP STATUS not answered";
  EXPECT_FALSE(status->armed);
  EXPECT_EQ(status->fault, fault);
}

TEST(PilFault, AllZerosAtBootRefusesArming) {
  Mpu6050Faults f;
  f.all_zeros = true;
  expect_refused(run_with_fault_at(0, f, 1.8), kAllZero);
}

TEST(PilFault, AllZerosWhileArmedDisablesTheMotorsWithinTheBound) {
  Mpu6050Faults f;
  f.all_zeros = true;
  expect_disarmed_within(run_with_fault_at(kFaultAt_s, f, 2.1), kFaultAt_s, sensor_bound_s(), kAllZero);
}

TEST(PilFault, AbsentSensorRefusesArming) {
  Mpu6050Faults f;
  f.absent = true;
  const PilRun run = run_with_fault_at(0, f, 1.8);
  expect_refused(run, kAbsent);
  EXPECT_GT(run.counters.twi_nacks, 0u);
}

TEST(PilFault, WrongWhoAmIRefusesArming) {
  Mpu6050Faults f;
  f.who_am_i = 0x70;
  expect_refused(run_with_fault_at(0, f, 1.8), kWrongId);
}

TEST(PilFault, FrozenSamplesDisableTheMotorsWithinTheBound) {
  Mpu6050Faults f;
  f.frozen = true;
  expect_disarmed_within(run_with_fault_at(kFaultAt_s, f, 2.1), kFaultAt_s, sensor_bound_s(), kFrozen);
}

// SDA held low: reads fail, the loop keeps its rate and the link, and once
// the bus is released the firmware recovers it and re-arms.
TEST(PilFault, BusHeldLowDisablesMotorsKeepsTheLoopAndRecovers) {
  const RobotSpec spec = seed_spec();
  const double release_s = kFaultAt_s + 0.3, seconds = release_s + 1.2;
  PilOptions o = stand_options(seconds);
  Mpu6050Faults held;
  held.sda_held_low = true;
  o.sensor_faults = {{kFaultAt_s, held}, {release_s, Mpu6050Faults()}};
  poll_status(o, 0.05, seconds);
  const PilRun run = run_pil(spec, seed_firmware(), o);
  ASSERT_TRUE(enabled_at(run, kFaultAt_s - 0.01));
  const double off = first_disabled(run, kFaultAt_s);
  ASSERT_GT(off, 0);
  EXPECT_LE(off - kFaultAt_s, sensor_bound_s() + 2 * step_s(spec));
  int answered_while_held = 0;
  for (const Status& s : statuses(run))
    if (s.time_s > off && s.time_s < release_s) {
      ++answered_while_held;
      EXPECT_FALSE(s.armed);
      EXPECT_NE(s.fault, kNone);
    }
  EXPECT_GE(answered_while_held, 10);
  EXPECT_NEAR(control_steps_per_s(run), spec.mcu.control_rate_hz, 0.01 * spec.mcu.control_rate_hz);
  EXPECT_TRUE(steady_period(run, spec));
  const double rearmed = first_enabled(run, release_s);
  EXPECT_GT(rearmed, 0) << "no recovery after the bus was released";
  const auto last = status_before(run, seconds);
  ASSERT_TRUE(last);
  std::printf("bus held low: off after %.1f ms, %d STATUS answers while held, re-armed %.3f s after release, "
              "final fault %d\n", (off - kFaultAt_s) * 1e3, answered_while_held, rearmed - release_s, last->fault);
}

// SET_RAW_RC every 100 ms, then the link goes silent: the command must hold
// until the spec's timeout and be centred after it (MSP RC reports what is in force).
TEST(PilFault, LinkLossWhileDrivingExpiresTheCommandAfterTheTimeout) {
  const RobotSpec spec = seed_spec();
  const double timeout_s = firmware_constant("kLinkTimeoutMs") * 1e-3;
  PilOptions o = stand_options(kFaultAt_s + 0.4 + timeout_s + 0.2);
  RcFrame forward;
  forward.channels[1] = 1700;  // pitch stick forward
  const double last_frame_s = kFaultAt_s + 0.4;
  for (double t = kFaultAt_s; t <= last_frame_s + 1e-9; t += 0.1) {
    forward.at_s = t;
    o.drive.push_back(forward);
  }
  o.link_lost.push_back({last_frame_s + 0.05, last_frame_s + timeout_s - 0.1});
  o.uart.push_back({last_frame_s + 0.1, msp_request(kMspStatus)});  // lost with the link
  const double before_s = last_frame_s + timeout_s - 0.04, after_s = last_frame_s + timeout_s + 0.04;
  o.uart.push_back({before_s, msp_request(kMspRc)});
  o.uart.push_back({after_s, msp_request(kMspRc)});
  const PilRun run = run_pil(spec, seed_firmware(), o);
  const auto rc = replies(run, kMspRc);
  ASSERT_EQ(rc.size(), 2u);
  EXPECT_EQ(u16(rc[0].payload, 2), 1700) << "command expired before the timeout";
  EXPECT_EQ(u16(rc[1].payload, 2), 1500) << "command still in force after the timeout";
  EXPECT_GT(run.counters.uart_rx_lost_link, 0u);
  EXPECT_TRUE(statuses(run).empty());
}

// Random bytes at full baud for 1 s with malformed frames among them: every
// control step still runs on time, no watchdog reset, valid frames answered.
TEST(PilFault, MalformedAndRandomMspBytesNeverHangTheLoop) {
  const RobotSpec spec = seed_spec();
  PilOptions o = stand_options(2.4);
  o.random_bytes.push_back({{0.5, 1.5}, 7});
  std::vector<std::uint8_t> bad = msp_request(kMspStatus);
  bad.back() ^= 0x5A;                                                   // wrong checksum
  o.uart.push_back({1.55, bad});
  o.uart.push_back({1.6, {'$', 'M', '<', 255, kMspIdent, 1, 2, 3}});   // length beyond any buffer, cut short
  o.uart.push_back({1.65, {'$', 'M', '>', 0, kMspIdent, kMspIdent}});  // a reply sent to the robot
  o.uart.push_back({1.7, std::vector<std::uint8_t>(300, '$')});
  poll_status(o, 2.0, 2.4);
  o.uart.push_back({2.3, msp_request(kMspIdent)});
  const PilRun run = run_pil(spec, seed_firmware(), o);
  ASSERT_EQ(run.stop_reason, "time");
  EXPECT_NEAR(control_steps_per_s(run), spec.mcu.control_rate_hz, 0.01 * spec.mcu.control_rate_hz);
  EXPECT_TRUE(steady_period(run, spec));
  int device_resets = 0;  // one per boot: a watchdog reset would show a second
  for (const TwiTransaction& t : run.twi)
    if (!t.read && t.bytes.size() == 2 && t.bytes[0] == 0x6B && t.bytes[1] == 0x80) ++device_resets;
  EXPECT_EQ(device_resets, 1);
  EXPECT_GE(statuses(run).size(), 15u);
  EXPECT_EQ(replies(run, kMspIdent).size(), 1u);
  // simavr takes a byte per 11 bit times into a 64-byte FIFO (pil_board.hpp): at
  // least 40 % of the line's bytes reached the firmware.
  EXPECT_GT(run.counters.uart_rx_delivered, 0.4 * spec.link.baud / 10);
  std::printf("line noise: %llu bytes delivered, %zu replies, %llu lost to simavr's FIFO\n",
              (unsigned long long)run.counters.uart_rx_delivered, run.msp_replies.size(),
              (unsigned long long)run.counters.uart_rx_fifo_full);
}

TEST(PilFault, LowBatteryDisablesTheMotors) {
  const RobotSpec spec = seed_spec();
  const double trip_s = firmware_constant("kBatteryTripMs") * 1e-3;
  PilOptions o = stand_options(kFaultAt_s + trip_s + 0.2);
  o.battery.push_back({kFaultAt_s, spec.battery.low_cutoff_V - 0.3});
  poll_status(o, 0.05, o.seconds);
  const PilRun run = run_pil(spec, seed_firmware(), o);
  expect_disarmed_within(run, kFaultAt_s, trip_s, kLowBattery);
  EXPECT_GT(first_disabled(run, kFaultAt_s) - kFaultAt_s, 0.5 * trip_s);  // sag filtered, not instant
}

// A 5 deg/s extra gyro bias is absorbed by the calibration: the robot arms,
// and its attitude on the stand matches the run without the extra bias.
TEST(PilFault, GyroBiasIsCalibratedAway) {
  const RobotSpec spec = seed_spec();
  auto run = [&](double extra_dps) {
    PilOptions o = stand_options(2.4);
    Mpu6050Faults f;
    f.extra_gyro_bias_rad_s[1] = extra_dps * pi / 180;
    o.sensor_faults.push_back({0, f});
    poll_status(o, 0.05, 2.4, 0.1);
    o.uart.push_back({2.3, msp_request(kMspAttitude)});
    o.uart.push_back({2.32, msp_request(kMspRawImu)});
    return run_pil(spec, seed_firmware(), o);
  };
  const PilRun plain = run(0), biased = run(5);
  for (const PilRun* r : {&plain, &biased}) {
    EXPECT_GT(first_enabled(*r), 0);
    const auto s = status_before(*r, 2.4);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->armed);
    EXPECT_EQ(s->fault, kNone);
  }
  const double pitch_plain = s16(replies(plain, kMspAttitude).at(0).payload, 2) * 0.1;
  const double pitch_biased = s16(replies(biased, kMspAttitude).at(0).payload, 2) * 0.1;
  const double gyro_lsb_per_dps = 32768.0 / 250;
  const int gyro_y_diff = s16(replies(biased, kMspRawImu).at(0).payload, 8) - s16(replies(plain, kMspRawImu).at(0).payload, 8);
  EXPECT_NEAR(gyro_y_diff, 5 * gyro_lsb_per_dps, 0.3 * 5 * gyro_lsb_per_dps);  // the bias is really there
  EXPECT_NEAR(pitch_biased, pitch_plain, 0.3);
  std::printf("gyro bias 5 deg/s: raw gyro y +%d LSB, attitude %.1f vs %.1f deg\n", gyro_y_diff, pitch_biased,
              pitch_plain);
}

// Ten times the datasheet noise: the calibration either absorbs it or
// refuses (fault 9); it never arms on a refused calibration, and the loop runs.
TEST(PilFault, TenfoldNoiseEitherCalibratesOrIsRefused) {
  const RobotSpec spec = seed_spec();
  Mpu6050Faults f;
  f.noise_multiplier = 10;
  const PilRun run = run_with_fault_at(0, f, 2.0);
  const auto s = status_before(run, 2.0);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->armed ? s->fault == kNone : s->fault == kCalibration) << "fault " << s->fault;
  EXPECT_EQ(first_enabled(run) > 0, s->armed);
  EXPECT_NEAR(control_steps_per_s(run), spec.mcu.control_rate_hz, 0.01 * spec.mcu.control_rate_hz);
  std::printf("noise x10: armed=%d fault %d\n", s->armed, s->fault);
}

// On the floor: armed upright, then a push no controller recovers from. The
// fall cut-off must disable the motors before the robot hits the floor, with
// fault 7, whatever the gains.
TEST(PilFault, PushBeyondRecoveryTripsTheFallCutoff) {
  const RobotSpec spec = seed_spec();
  PilOptions o;
  o.seconds = 2.6;
  o.stop_when_fallen = false;
  o.push_at_s = arming_deadline_s(spec) + 0.05;
  o.push_N_s = 0.8;
  poll_status(o, 0.05, o.seconds);
  const PilRun run = run_pil(spec, seed_firmware(), o);
  const double armed_at = first_enabled(run);
  ASSERT_GT(armed_at, 0);
  const double cutoff_rad = firmware_constant("kFallCutoffDecideg") * 0.1 * pi / 180;
  double crossed = -1;
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s > armed_at && std::fabs(s.tilt_rad) > cutoff_rad) {
      crossed = s.avr_time_s;
      break;
    }
  ASSERT_GT(crossed, 0) << "the push did not take it beyond the cut-off";
  const double off = first_disabled(run, armed_at);
  ASSERT_GT(off, 0);
  // The filter lags the true tilt while it falls fast (beyond 250 deg/s the
  // gyro saturates): the motors must be off before it reaches the floor.
  double late = -1;
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s > crossed && std::fabs(s.tilt_rad) > o.plant.fallen_angle_rad) {
      late = s.avr_time_s;
      break;
    }
  ASSERT_GT(late, 0);
  EXPECT_GE(off, crossed - 0.05);  // not before it leaned far (the push alone is no fault)
  EXPECT_LT(off, late);
  EXPECT_FALSE(enabled_at(run, o.seconds - 0.01));
  int reported = -1;  // the first STATUS after the cut-off
  for (const Status& s : statuses(run))
    if (s.time_s > off + 2 * step_s(spec) && !s.armed) {
      reported = s.fault;
      break;
    }
  EXPECT_EQ(reported, kFall);
  std::printf("push %.1f N s at %.2f s: beyond %.0f deg at %.3f s, motors off at %.3f s, on the floor at %.3f s, "
              "fault %d\n", o.push_N_s, o.push_at_s, cutoff_rad * 180 / pi, crossed, off, late, reported);
}

}  // namespace
}  // namespace upright::test
