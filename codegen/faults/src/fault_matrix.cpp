// The cases of the fault matrix. Sensor, bus, link and battery faults run on
// the bench stand (body clamped), where the outcome is the firmware's alone;
// the push beyond recovery and the overload run on the floor. Detection
// bounds are the firmware's built constants plus one or two control steps.
#include <fmt/format.h>

#include <algorithm>
#include <utility>
#include <cmath>

#include "upright/pil_observations.hpp"
#include "upright/spec_summary.hpp"

namespace upright::faults {

namespace {

// A fault while balancing comes this long after the latest arming: the
// controller has run a while, and "armed before the fault" (one step before
// the onset) is not a race with the arming step.
constexpr double kBalancingBeforeFault_s = 0.1;
double fault_onset_s(const FaultContext& c) { return arming_deadline_s(c) + kBalancingBeforeFault_s; }

// STATUS is polled every kStatusPoll_s; a verdict is read from the answers
// that follow it, so a run goes on for this many polls after it.
constexpr double kStatusPoll_s = 0.02;
constexpr int kPollsAfterVerdict = 5;
double poll_allowance_s() { return kPollsAfterVerdict * kStatusPoll_s; }

double sensor_bound_s(const FaultContext& c) { return c.constants.at("kSensorFaultDetectMs") * 1e-3; }
// Motors off within a detection bound: the firmware decides on the bound's
// last sample and stops at once, or at the next tick at the latest.
double off_within_s(const FaultContext& c, double bound_s) { return bound_s + 2 * step_s(c.spec); }
// A run with a fault from onset_s ends when the bound has passed and the
// STATUS answers after it are in.
double run_past_bound_s(const FaultContext& c, double onset_s, double bound_s) {
  return onset_s + off_within_s(c, bound_s) + poll_allowance_s();
}

PilSetup on_stand_with_fault_at(const FaultContext& c, double at_s, const Mpu6050Faults& f, double seconds) {
  PilSetup s{c.spec, stand_options(seconds)};
  s.options.sensor_faults.push_back({at_s, f});
  poll_status(s.options, 0.05, seconds, kStatusPoll_s);
  return s;
}

// Armed before the fault, motors off within the bound after it, `fault` reported.
void expect_disarmed_within(const FaultContext& c, const PilRun& run, double at_s, double bound_s, int fault,
                            Checks& k) {
  if (!k.that("armed before the fault", enabled_at(run, at_s - step_s(c.spec)),
              fmt::format("first enabled at {:.3f} s, onset {:.3f} s", first_enabled(run), at_s)))
    return;
  const double off = first_disabled(run, at_s);
  if (!k.gt("motors disabled after the onset (s)", off, 0)) return;
  k.le("motors off after onset (s) within the bound + 2 steps", off - at_s, off_within_s(c, bound_s));
  const auto status = status_before(run, run.simulated_s);
  if (!k.that("MSP STATUS answered", status.has_value())) return;
  k.that("STATUS says disarmed", !status->armed);
  k.eq("STATUS fault code", status->fault, fault);
  k.note(fmt::format("fault {}: motors off {:.1f} ms after onset (bound {:.0f} ms + 2 steps)", fault,
                     (off - at_s) * 1e3, bound_s * 1e3));
}

void expect_refused(const PilRun& run, int fault, Checks& k) {
  k.lt("drivers never enabled (first enable s)", first_armed(run), 0);
  k.eq("STEP pulses sent", static_cast<long>(run.counters.steps[0].rising_edges + run.counters.steps[1].rising_edges),
       0);
  const auto status = status_before(run, run.simulated_s);
  if (!k.that("MSP STATUS answered", status.has_value())) return;
  k.that("STATUS says disarmed", !status->armed);
  k.eq("STATUS fault code", status->fault, fault);
  k.note(fmt::format("arming refused, fault {}", status->fault));
}

// The control loop's rate from the debug pin. The DC build has no debug pin
// (D7 carries an encoder line), so there it is not measured, and the note says so.
void expect_loop_rate(const FaultContext& c, const PilRun& run, Checks& k, bool with_period = true) {
  if (c.spec.actuator.type != ActuatorType::stepper && run.counters.debug_pin.pulses == 0) {
    k.note("loop rate not measured (no debug pin in the DC build)");
    return;
  }
  k.near("control steps per second", control_steps_per_s(run), c.spec.mcu.control_rate_hz,
         0.01 * c.spec.mcu.control_rate_hz);
  if (with_period) k.that("control period steady within 1 %", steady_period(run, c.spec));
}

Mpu6050Faults sensor(void (*set)(Mpu6050Faults&)) {
  Mpu6050Faults f;
  set(f);
  return f;
}

FaultCase sensor_refusal(const std::string& name, const std::string& fault, void (*set)(Mpu6050Faults&), int code,
                         bool expect_nacks = false) {
  FaultCase fc;
  fc.name = name;
  fc.fault = fault + " from power-on";
  fc.expected = fmt::format("arming refused, no STEP pulse, STATUS fault {}", code);
  // Observed past the time the robot would have armed by.
  fc.setup = [set](const FaultContext& c) {
    return std::vector<PilSetup>{on_stand_with_fault_at(c, 0, sensor(set), fault_onset_s(c))};
  };
  fc.evaluate = [code, expect_nacks](const FaultContext&, const std::vector<FaultRun>& runs, Checks& k) {
    expect_refused(runs[0].pil, code, k);
    if (expect_nacks) k.gt("TWI addresses not acknowledged", runs[0].pil.counters.twi_nacks, 0);
  };
  return fc;
}

FaultCase sensor_while_armed(const std::string& name, const std::string& fault, void (*set)(Mpu6050Faults&), int code) {
  FaultCase fc;
  fc.name = name;
  fc.fault = fault + fmt::format(" from {:.0f} ms after the arming deadline, while balancing",
                                 kBalancingBeforeFault_s * 1e3);
  fc.expected = fmt::format("motors off within kSensorFaultDetectMs + 2 steps, STATUS fault {}", code);
  fc.setup = [set](const FaultContext& c) {
    const double onset_s = fault_onset_s(c);
    return std::vector<PilSetup>{
        on_stand_with_fault_at(c, onset_s, sensor(set), run_past_bound_s(c, onset_s, sensor_bound_s(c)))};
  };
  fc.evaluate = [code](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    expect_disarmed_within(c, runs[0].pil, fault_onset_s(c), sensor_bound_s(c), code, k);
  };
  return fc;
}

// SDA held low: reads fail, the loop keeps its rate and the link, and once
// the bus is released the firmware recovers it and re-arms.
constexpr int kMinAnswersWhileHeld = 10;

// Held until the motors are off and the STATUS answers while held are in.
double bus_held_s(const FaultContext& c) {
  return off_within_s(c, sensor_bound_s(c)) + (kMinAnswersWhileHeld + kPollsAfterVerdict) * kStatusPoll_s;
}

// After the release the firmware retries the bus (every kRecoveryIntervalSteps,
// firmware/app/robot.cpp), the I2C fault decays one level a good sample from
// kI2cErrorWeight x the detection bound's samples (safety/health_monitor.hpp),
// then the supervisor holds kRearmHoldMs before it arms.
double rearm_after_release_within_s(const FaultContext& c) {
  constexpr int recovery_interval_steps = 25, i2c_error_weight = 4;
  return recovery_interval_steps * step_s(c.spec) + i2c_error_weight * sensor_bound_s(c) +
         c.constants.at("kRearmHoldMs") * 1e-3 + 2 * step_s(c.spec);
}

struct BusHeldTimes {
  double onset_s, release_s, seconds;
};

BusHeldTimes bus_held_times(const FaultContext& c) {
  const double onset_s = fault_onset_s(c), release_s = onset_s + bus_held_s(c);
  return {onset_s, release_s, release_s + rearm_after_release_within_s(c) + poll_allowance_s()};
}

// STATUS is answered from the telemetry of the step before: the answers
// count from two steps after the motors went off.
void expect_disarmed_while_held(const FaultContext& c, const PilRun& run, double off_s, double release_s, Checks& k,
                                int& answered) {
  answered = 0;
  int armed = 0, unfaulted = 0;
  for (const Status& s : statuses(run))
    if (s.time_s > off_s + 2 * step_s(c.spec) && s.time_s < release_s) {
      ++answered;
      armed += s.armed ? 1 : 0;
      unfaulted += s.fault == kNone ? 1 : 0;
    }
  k.that("every STATUS while held says disarmed", armed == 0, fmt::format("{} of {} say armed", armed, answered));
  k.that("every STATUS while held names a fault", unfaulted == 0,
         fmt::format("{} of {} name none", unfaulted, answered));
  k.ge("STATUS answers while held", answered, kMinAnswersWhileHeld);
}

FaultCase bus_held_low() {
  FaultCase fc;
  fc.name = "bus_held_low";
  fc.fault = fmt::format("MPU6050 holds SDA low from {:.0f} ms after the arming deadline until the motors are off and "
                         "{} STATUS answers are in", kBalancingBeforeFault_s * 1e3, kMinAnswersWhileHeld);
  fc.expected = "motors off within the sensor bound, the loop keeps its rate and answers STATUS, re-arms after release "
                "within the bus retry, the I2C fault's decay and kRearmHoldMs";
  fc.setup = [](const FaultContext& c) {
    const BusHeldTimes t = bus_held_times(c);
    PilSetup s{c.spec, stand_options(t.seconds)};
    Mpu6050Faults held;
    held.sda_held_low = true;
    s.options.sensor_faults = {{t.onset_s, held}, {t.release_s, Mpu6050Faults()}};
    poll_status(s.options, 0.05, t.seconds, kStatusPoll_s);
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& run = runs[0].pil;
    const BusHeldTimes t = bus_held_times(c);
    if (!k.that("armed before the fault", enabled_at(run, t.onset_s - step_s(c.spec)),
                fmt::format("first enabled at {:.3f} s, onset {:.3f} s", first_enabled(run), t.onset_s)))
      return;
    const double off = first_disabled(run, t.onset_s);
    if (!k.gt("motors disabled after the onset (s)", off, 0)) return;
    k.le("motors off after onset (s) within the bound + 2 steps", off - t.onset_s, off_within_s(c, sensor_bound_s(c)));
    int answered_while_held = 0;
    expect_disarmed_while_held(c, run, off, t.release_s, k, answered_while_held);
    expect_loop_rate(c, run, k);
    const double rearmed = first_enabled(run, t.release_s);
    if (!k.gt("re-armed after the release (first enable s)", rearmed, 0)) return;
    k.le("re-armed after the release within (s)", rearmed - t.release_s, rearm_after_release_within_s(c));
    const auto last = status_before(run, t.seconds);
    if (!k.that("MSP STATUS answered", last.has_value())) return;
    k.note(fmt::format("off after {:.1f} ms, {} STATUS answers while held, re-armed {:.3f} s after release (bound "
                       "{:.3f} s), final fault {}", (off - t.onset_s) * 1e3, answered_while_held, rearmed - t.release_s,
                       rearm_after_release_within_s(c), last->fault));
  };
  return fc;
}

// SET_RAW_RC every 100 ms, then the link goes silent: the command must hold
// until the spec's timeout and be centred after it (MSP RC reports what is in force).
constexpr double kRcFramePeriod_s = 0.1;  // EZ-GUI's
constexpr int kRcFrames = 5;
// RC is asked this long before and after the timeout: several control steps
// either side at 125 Hz, well inside the timeout.
constexpr double kRcQueryOffset_s = 0.04;

FaultCase link_loss_while_driving() {
  FaultCase fc;
  fc.name = "link_loss_while_driving";
  fc.fault = "SET_RAW_RC pitch 1700 every 100 ms, then the Bluetooth link goes silent";
  fc.expected = "the command holds until kLinkTimeoutMs and is centred after it";
  fc.setup = [](const FaultContext& c) {
    const double timeout_s = c.constants.at("kLinkTimeoutMs") * 1e-3;
    const double first_frame_s = fault_onset_s(c);
    const double last_frame_s = first_frame_s + (kRcFrames - 1) * kRcFramePeriod_s;
    PilSetup s{c.spec, stand_options(last_frame_s + timeout_s + 2 * kRcQueryOffset_s + poll_allowance_s())};
    RcFrame forward;
    forward.channels[1] = 1700;  // pitch stick forward
    for (int n = 0; n < kRcFrames; ++n) {
      forward.at_s = first_frame_s + n * kRcFramePeriod_s;
      s.options.drive.push_back(forward);
    }
    // Silent from half a frame period after the last frame to one period before the timeout.
    s.options.link_lost.push_back({last_frame_s + kRcFramePeriod_s / 2, last_frame_s + timeout_s - kRcFramePeriod_s});
    s.options.uart.push_back({last_frame_s + kRcFramePeriod_s, msp_request(kMspStatus)});  // lost with the link
    s.options.uart.push_back({last_frame_s + timeout_s - kRcQueryOffset_s, msp_request(kMspRc)});
    s.options.uart.push_back({last_frame_s + timeout_s + kRcQueryOffset_s, msp_request(kMspRc)});
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [](const FaultContext&, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& run = runs[0].pil;
    const auto rc = replies(run, kMspRc);
    if (!k.eq("MSP RC replies", static_cast<long>(rc.size()), 2)) return;
    k.eq("pitch in force before the timeout (us)", u16(rc[0].payload, 2), 1700);
    k.eq("pitch in force after the timeout (us)", u16(rc[1].payload, 2), 1500);
    k.gt("bytes lost with the link", run.counters.uart_rx_lost_link, 0);
    k.that("no STATUS answered (its request was lost)", statuses(run).empty());
    k.note(fmt::format("held 1700 us {0:.0f} ms before the timeout, centred 1500 us {0:.0f} ms after; {1} bytes lost "
                       "with the link", kRcQueryOffset_s * 1e3, run.counters.uart_rx_lost_link));
  };
  return fc;
}

// Random bytes at full baud for 1 s with malformed frames among them: every
// control step still runs on time, no watchdog reset, valid frames answered.
// The times count from power-on: the loop runs from the end of set-up
// (0.1 s) whether the robot has armed or not, and nothing here needs it armed.
FaultCase malformed_and_random_msp() {
  FaultCase fc;
  fc.name = "malformed_and_random_msp";
  fc.fault = "1 s of random bytes at full baud, a bad checksum, an over-long length, a reply frame, 300 '$'";
  fc.expected = "every control step on time, no watchdog reset, valid frames answered afterwards";
  fc.setup = [](const FaultContext& c) {
    PilSetup s{c.spec, stand_options(2.4)};
    PilOptions& o = s.options;
    o.random_bytes.push_back({{0.5, 1.5}, 7});
    std::vector<std::uint8_t> bad = msp_request(kMspStatus);
    bad.back() ^= 0x5A;                                                   // wrong checksum
    o.uart.push_back({1.55, bad});
    o.uart.push_back({1.6, {'$', 'M', '<', 255, kMspIdent, 1, 2, 3}});   // length beyond any buffer, cut short
    o.uart.push_back({1.65, {'$', 'M', '>', 0, kMspIdent, kMspIdent}});  // a reply sent to the robot
    o.uart.push_back({1.7, std::vector<std::uint8_t>(300, '$')});
    poll_status(o, 2.0, 2.4);
    o.uart.push_back({2.3, msp_request(kMspIdent)});
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& run = runs[0].pil;
    const RobotSpec& spec = c.spec;
    if (!k.that("the AVR ran to the end", run.stop_reason == "time", run.stop_reason)) return;
    expect_loop_rate(c, run, k);
    long device_resets = 0;  // one per boot: a watchdog reset would show a second
    for (const TwiTransaction& t : run.twi)
      if (!t.read && t.bytes.size() == 2 && t.bytes[0] == 0x6B && t.bytes[1] == 0x80) ++device_resets;
    k.eq("MPU6050 resets (one per boot)", device_resets, 1);
    k.ge("STATUS answers afterwards", statuses(run).size(), 15);
    k.eq("IDENT answers", static_cast<long>(replies(run, kMspIdent).size()), 1);
    // simavr takes a byte per 11 bit times into a 64-byte FIFO (pil_board.hpp):
    // at least 40 % of the line's bytes reached the firmware.
    k.gt("bytes delivered to the firmware", run.counters.uart_rx_delivered, 0.4 * spec.link.baud / 10);
    k.note(fmt::format("{} bytes delivered, {} replies, {} lost to simavr's FIFO", run.counters.uart_rx_delivered,
                       run.msp_replies.size(), run.counters.uart_rx_fifo_full));
  };
  return fc;
}

// The pack sags below the cut-off by as much as the recovery threshold lies
// above it: clearly low, as clearly as a recovered pack is clearly not.
double low_battery_V(const FaultContext& c) {
  const double hysteresis_V = (c.constants.at("kBatteryRecoverMv") - c.constants.at("kBatteryCutoffMv")) * 1e-3;
  return c.constants.at("kBatteryCutoffMv") * 1e-3 - hysteresis_V;
}

double battery_trip_s(const FaultContext& c) { return c.constants.at("kBatteryTripMs") * 1e-3; }

FaultCase low_battery() {
  FaultCase fc;
  fc.name = "low_battery";
  fc.fault = fmt::format("battery below the cut-off by the recovery hysteresis, from {:.0f} ms after the arming deadline",
                         kBalancingBeforeFault_s * 1e3);
  fc.expected = "motors off after more than half of kBatteryTripMs (sag filtered) and within it, STATUS fault 8";
  fc.setup = [](const FaultContext& c) {
    const double onset_s = fault_onset_s(c);
    PilSetup s{c.spec, stand_options(run_past_bound_s(c, onset_s, battery_trip_s(c)))};
    s.options.battery.push_back({onset_s, low_battery_V(c)});
    poll_status(s.options, 0.05, s.options.seconds, kStatusPoll_s);
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& run = runs[0].pil;
    const double onset_s = fault_onset_s(c);
    expect_disarmed_within(c, run, onset_s, battery_trip_s(c), kLowBattery, k);
    k.gt("motors off after onset (s), not instant", first_disabled(run, onset_s) - onset_s, 0.5 * battery_trip_s(c));
    k.note(fmt::format("pack at {:.2f} V (cut-off {:.2f} V)", low_battery_V(c), c.constants.at("kBatteryCutoffMv") * 1e-3));
  };
  return fc;
}

// A 5 deg/s extra gyro bias is absorbed by the calibration: the robot arms,
// and its attitude on the stand matches the run without the extra bias.
constexpr double kExtraGyroBias_dps = 5;
// Read this long after the fault onset: half a second of the filter running
// from its re-seed at arming, where an unabsorbed bias drifts it by degrees.
constexpr double kBiasObservedAfterOnset_s = 0.5;
// The raw reading must show the bias (not measure it): 30 % tells 5 deg/s from none.
constexpr double kRawBiasTolerance = 0.3;

// Two ATTITUDE readings, each rounded to MSP's 0.1 deg, each from an estimate
// within the spec's fixed-point tilt budget of the double one.
double attitude_tolerance_deg(const FaultContext& c) {
  constexpr double msp_attitude_resolution_deg = 0.1;
  return 2 * (msp_attitude_resolution_deg + degrees_from_radians(c.spec.fixed_point.tilt_error_budget_rad));
}

struct BiasTimes {
  double seconds, attitude_at_s, raw_imu_at_s;
};
BiasTimes bias_times(const FaultContext& c) {
  const double seconds = fault_onset_s(c) + kBiasObservedAfterOnset_s;
  return {seconds, seconds - 5 * kStatusPoll_s, seconds - 4 * kStatusPoll_s};
}

PilSetup gyro_bias_run(const FaultContext& c, double extra_dps) {
  const BiasTimes t = bias_times(c);
  PilSetup s{c.spec, stand_options(t.seconds)};
  Mpu6050Faults f;
  f.extra_gyro_bias_rad_s[1] = radians_from_degrees(extra_dps);
  s.options.sensor_faults.push_back({0, f});
  poll_status(s.options, 0.05, t.seconds, 5 * kStatusPoll_s);
  s.options.uart.push_back({t.attitude_at_s, msp_request(kMspAttitude)});
  s.options.uart.push_back({t.raw_imu_at_s, msp_request(kMspRawImu)});
  return s;
}

bool expect_armed_without_fault(const std::string& which, const PilRun& run, double seconds, Checks& k) {
  k.gt(which + "drivers enabled (first enable s)", first_enabled(run), 0);
  const auto s = status_before(run, seconds);
  if (!k.that(which + "MSP STATUS answered", s.has_value())) return false;
  k.that(which + "STATUS says armed", s->armed);
  k.eq(which + "STATUS fault code", s->fault, kNone);
  return true;
}

FaultCase gyro_bias() {
  FaultCase fc;
  fc.name = "gyro_bias";
  fc.fault = fmt::format("an extra {:.0f} deg/s gyro bias from power-on (against a run without it)", kExtraGyroBias_dps);
  fc.expected = "calibrated away: arms, no fault, attitude within 2 x (0.1 deg + the fixed-point tilt budget) of the "
                "unbiased run";
  fc.setup = [](const FaultContext& c) {
    return std::vector<PilSetup>{gyro_bias_run(c, 0), gyro_bias_run(c, kExtraGyroBias_dps)};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& plain = runs[0].pil;
    const PilRun& biased = runs[1].pil;
    const double seconds = bias_times(c).seconds;
    if (!expect_armed_without_fault("unbiased run: ", plain, seconds, k)) return;
    if (!expect_armed_without_fault("biased run: ", biased, seconds, k)) return;
    const auto att_plain = replies(plain, kMspAttitude), att_biased = replies(biased, kMspAttitude);
    const auto imu_plain = replies(plain, kMspRawImu), imu_biased = replies(biased, kMspRawImu);
    if (!k.that("ATTITUDE and RAW_IMU answered in both runs",
                !att_plain.empty() && !att_biased.empty() && !imu_plain.empty() && !imu_biased.empty()))
      return;
    const double pitch_plain = s16(att_plain[0].payload, 2) * 0.1;
    const double pitch_biased = s16(att_biased[0].payload, 2) * 0.1;
    const double bias_lsb = kExtraGyroBias_dps * c.spec.imu.gyro_lsb_per_dps();
    const int gyro_y_diff = s16(imu_biased[0].payload, 8) - s16(imu_plain[0].payload, 8);
    k.near("raw gyro y difference (LSB): the bias is really there", gyro_y_diff, bias_lsb, kRawBiasTolerance * bias_lsb);
    k.near("attitude with the bias against without (deg)", pitch_biased, pitch_plain, attitude_tolerance_deg(c));
    k.note(fmt::format("raw gyro y +{} LSB, attitude {:.1f} vs {:.1f} deg (tolerance {:.2f} deg)", gyro_y_diff,
                       pitch_biased, pitch_plain, attitude_tolerance_deg(c)));
  };
  return fc;
}

// Ten times the datasheet noise: the calibration either absorbs it or
// refuses (fault 9); it never arms on a refused calibration, and the loop runs.
FaultCase noise_x10() {
  FaultCase fc;
  fc.name = "noise_x10";
  fc.fault = "ten times the MPU6050's noise densities from power-on";
  fc.expected = "armed with no fault, or refused with fault 9 (calibration); the loop keeps its rate";
  fc.setup = [](const FaultContext& c) {
    Mpu6050Faults f;
    f.noise_multiplier = 10;
    return std::vector<PilSetup>{on_stand_with_fault_at(c, 0, f, fault_onset_s(c))};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& run = runs[0].pil;
    const auto s = status_before(run, fault_onset_s(c));
    if (!k.that("MSP STATUS answered", s.has_value())) return;
    k.that("armed with no fault, or disarmed with fault 9", s->armed ? s->fault == kNone : s->fault == kCalibration,
           fmt::format("armed {} fault {}", s->armed, s->fault));
    k.that("drivers enabled exactly when armed", (first_enabled(run) > 0) == s->armed);
    expect_loop_rate(c, run, k, false);
    k.note(fmt::format("armed={} fault {}", s->armed, s->fault));
  };
  return fc;
}

// When the motors were first off after the tilt crossed `cutoff_rad`, and
// when the robot reached the floor: the cut-off must come in between.
struct FallTimes {
  double armed = -1, crossed = -1, off = -1, floor = -1;
  int reported = -1;  // the fault of the first STATUS after the cut-off
};

FallTimes fall_times(const FaultContext& c, const PilRun& run, double fallen_angle_rad) {
  FallTimes f;
  f.armed = first_enabled(run);
  if (f.armed < 0) return f;
  const double cutoff_rad = radians_from_degrees(c.constants.at("kFallCutoffDecideg") * 0.1);
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s > f.armed && std::fabs(s.tilt_rad) > cutoff_rad) {
      f.crossed = s.avr_time_s;
      break;
    }
  f.off = first_disabled(run, f.armed);
  for (const PilSample& s : run.trajectory)
    if (f.crossed > 0 && s.avr_time_s > f.crossed && std::fabs(s.tilt_rad) > fallen_angle_rad) {
      f.floor = s.avr_time_s;
      break;
    }
  for (const Status& s : statuses(run))
    if (f.off > 0 && s.time_s > f.off + 2 * step_s(c.spec) && !s.armed) {
      f.reported = s.fault;
      break;
    }
  return f;
}

// Fallen, the robot lies on its chassis' top: from the floor on, the tilt
// stays within the impact's overshoot of the lying tilt, and at the run's end
// it lies there still.
void expect_lying(const FaultContext& c, const PilRun& run, double floor_s, Checks& k) {
  const double lying_deg = degrees_from_radians(lying_tilt_rad(c.spec));
  double peak_deg = 0;
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= floor_s) peak_deg = std::max(peak_deg, degrees_from_radians(std::fabs(s.tilt_rad)));
  const double end_deg = degrees_from_radians(std::fabs(run.trajectory.back().tilt_rad));
  k.lt(fmt::format("|tilt| on the floor (deg) within the lying tilt {:.1f} + 2", lying_deg), peak_deg, lying_deg + 2);
  k.near("|tilt| at the end (deg): lying", end_deg, lying_deg, 1.0);
  k.note(fmt::format("lying at {:.1f} deg at the end (at most {:.1f})", end_deg, peak_deg));
}

// The cut-off: motors off before the robot reaches the floor, never
// re-enabled, fault 7 reported; then it lies on the floor.
bool expect_fall_cutoff(const FaultContext& c, const PilRun& run, double seconds, Checks& k, FallTimes& f) {
  f = fall_times(c, run, PlantOptions().fallen_angle_rad);
  if (!k.gt("armed (first enable s)", f.armed, 0)) return false;
  if (!k.gt("tilt beyond the cut-off (s)", f.crossed, 0)) return false;
  if (!k.gt("motors disabled (s)", f.off, 0)) return false;
  // The filter lags the true tilt while it falls fast (beyond the gyro's
  // range it saturates): the motors must be off before it reaches the floor.
  if (!k.gt("robot reached the floor (s)", f.floor, 0)) return false;
  k.lt("motors off (s) before the robot reached the floor", f.off, f.floor);
  k.that("motors still off at the end", !enabled_at(run, seconds - 0.01));
  k.eq("first STATUS fault after the cut-off", f.reported, kFall);
  expect_lying(c, run, f.floor, k);
  return true;
}

// The push beyond recovery, from the capture point of the linear inverted
// pendulum: a point mass at the CoM height l over wheels whose axle
// accelerates at most a (the spec's wheel acceleration limit, which the
// controller's slew enforces) is caught only while the divergent component
// x + v / w (w = sqrt(g / l)) stays within a / w^2 of the axle. Pushed from
// upright (x = 0), that is a CoM speed v under a / w = a sqrt(l / g); the
// impulse giving the whole robot that speed is M a sqrt(l / g) (M: body and
// wheels). The real body's pitch inertia makes it a slower pendulum than the
// point mass, so the push is kPushBeyondCapture times the bound; the case's
// own checks confirm the robot falls past the cut-off. Not much more: the
// larger the push, the faster the fall (the gyro saturates, the estimate
// lags) and the less time the cut-off has before the floor. Measured, pushed
// 0.1 s after the arming deadline: the seed (bound 0.59 N s) falls from
// 0.5 N s, motors off 30 ms before the floor at 1.4 x, 7 ms at 1.5 x, after
// it at 1.6 N s; the DC robot (bound 0.52 N s) recovers from 0.6 N s, falls
// from 0.65 N s, motors off 45 ms before the floor at 1.4 x.
constexpr double kPushBeyondCapture = 1.4;

double capture_push_N_s(const RobotSpec& spec) {
  const double total_mass_kg = spec.body.mass_kg + 2 * spec.wheels.mass_kg;
  const double max_axle_accel_m_s2 = spec.controller.limits.max_wheel_accel_rad_s2 * spec.wheels.radius_m();
  return total_mass_kg * max_axle_accel_m_s2 * std::sqrt(spec.body.com_height_m / standard_gravity_m_s2);
}

double push_beyond_recovery_N_s(const RobotSpec& spec) { return kPushBeyondCapture * capture_push_N_s(spec); }

double largest_required_push_N_s(const RobotSpec& spec) {
  double largest = 0;
  for (const Scenario& s : spec.requirements.scenarios) largest = std::max(largest, std::fabs(s.push_N_s));
  return largest;
}

// Time for the robot to fall: ten time constants of the body as a pendulum
// about its axle (its pitch inertia included), from any tilt rate a push leaves.
double fall_allowance_s(const RobotSpec& spec) {
  const BodySpec& b = spec.body;
  const double about_axle_kg_m2 = b.pitch_inertia_kg_m2 + b.mass_kg * b.com_height_m * b.com_height_m;
  return 10 * std::sqrt(about_axle_kg_m2 / (b.mass_kg * standard_gravity_m_s2 * b.com_height_m));
}

// On the floor: armed upright, then a push no controller recovers from. The
// fall cut-off must disable the motors before the robot hits the floor, with
// fault 7, whatever the gains.
FaultCase push_beyond_recovery() {
  FaultCase fc;
  fc.name = "push_beyond_recovery";
  fc.fault = fmt::format("a push of {:.1f} x the capture-point bound M a sqrt(l / g), on the floor, {:.0f} ms after "
                         "the arming deadline", kPushBeyondCapture, kBalancingBeforeFault_s * 1e3);
  fc.expected = "fall cut-off: motors off after the tilt passes kFallCutoffDecideg and before the floor, fault 7";
  fc.setup = [](const FaultContext& c) {
    PilSetup s{c.spec, PilOptions()};
    s.options.push_at_s = fault_onset_s(c);
    s.options.push_N_s = push_beyond_recovery_N_s(c.spec);
    s.options.seconds = s.options.push_at_s + fall_allowance_s(c.spec);
    s.options.stop_when_fallen = false;
    poll_status(s.options, 0.05, s.options.seconds, kStatusPoll_s);
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const double push_N_s = push_beyond_recovery_N_s(c.spec);
    k.gt("push (N s) beyond the largest the requirements recover from", push_N_s, largest_required_push_N_s(c.spec));
    FallTimes f;
    if (!expect_fall_cutoff(c, runs[0].pil, runs[0].pil.simulated_s, k, f)) return;
    k.lt("armed (s) before the push", f.armed, fault_onset_s(c));
    k.ge("motors off (s) not before the tilt passed the cut-off - 50 ms (the push alone is no fault)", f.off,
         f.crossed - 0.05);
    k.note(fmt::format("{:.3f} N s at {:.3f} s (capture bound {:.3f} N s), armed at {:.3f} s, beyond the cut-off at "
                       "{:.3f} s, motors off at {:.3f} s, on the floor at {:.3f} s, fault {}",
                       push_N_s, fault_onset_s(c), capture_push_N_s(c.spec), f.armed, f.crossed, f.off, f.floor,
                       f.reported));
  };
  return fc;
}

// Overload: the A4988s' current limit (the trimmer on each driver) set to a
// tenth of the spec's, so the steppers give a tenth of their torque: the
// rotors slip behind the STEP count. Open-loop steppers cannot sense lost
// steps, and the firmware does not pretend to: what it must do is what it
// can see — the robot then leans past the cut-off, and the fall cut-off
// disables the motors before it reaches the floor, with fault 7; the loop
// never misses a tick meanwhile. The board counts the lost steps from the
// plant's rotor angle against the driver's position. A gently tuned robot
// balancing at rest needs little torque and may stand on a tenth of it (a
// relaxed copy of quarter-step-4s did), so the overloaded robot also takes
// the largest push its requirements ask it to recover from at full torque
// (half the capture-point bound when they ask none).
constexpr double kOverloadCurrentFraction = 0.1;

double overload_push_N_s(const RobotSpec& spec) {
  const double required = largest_required_push_N_s(spec);
  return required > 0 ? required : 0.5 * capture_push_N_s(spec);
}

FaultCase overload_lost_steps() {
  FaultCase fc;
  fc.name = "overload_lost_steps";
  fc.fault = fmt::format("A4988 current limit at {:.0f} % of the spec's (the steppers' torque with it), on the floor, "
                         "and the largest push the requirements ask",
                         100 * kOverloadCurrentFraction);
  fc.expected = "steps lost (counted by the board), then the fall cut-off: motors off before the floor, fault 7, "
                "the control loop at its rate throughout";
  fc.setup = [](const FaultContext& c) {
    PilSetup s{c.spec, PilOptions()};
    s.board_spec.actuator.stepper_driver.current_limit_A *= kOverloadCurrentFraction;
    // Arms, is pushed, loses steps, leans and falls: the push case's fall after the arming.
    s.options.push_at_s = fault_onset_s(c);
    s.options.push_N_s = overload_push_N_s(c.spec);
    s.options.seconds = fault_onset_s(c) + fall_allowance_s(c.spec);
    s.options.stop_when_fallen = false;
    poll_status(s.options, 0.05, s.options.seconds);
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const FaultRun& r = runs[0];
    FallTimes f;
    const bool fell_as_expected = expect_fall_cutoff(c, r.pil, r.pil.simulated_s, k, f);
    k.gt("full steps lost (worst wheel)", std::max(r.lost_full_steps[0], r.lost_full_steps[1]), 0);
    // The cause comes first: the rotor slipped while armed, then the cut-off
    // (its tilt estimate may pass 45 deg before the true tilt does: the
    // accelerometer sees the slipping wheels' jolts).
    if (fell_as_expected) {
      k.gt("first lost tooth (s) after arming", r.first_slip_s, f.armed);
      k.lt("first lost tooth (s) before the motors went off", r.first_slip_s, f.off);
    }
    expect_loop_rate(c, r.pil, k);
    if (!fell_as_expected) return;
    k.note(fmt::format("armed at {:.3f} s, first tooth lost at {:.3f} s, {} / {} full steps lost (rotor lag up to "
                       "{:.0f} microsteps), motors off at {:.3f} s, true tilt past the cut-off at {:.3f} s, on the "
                       "floor at {:.3f} s, fault {}",
                       f.armed, r.first_slip_s, r.lost_full_steps[0], r.lost_full_steps[1], r.max_rotor_lag_microsteps,
                       f.off, f.crossed, f.floor, f.reported));
  };
  return fc;
}

// The board wired wrong on purpose, the wiring self-test (MSP 73,
// firmware/safety/wiring_check.hpp) asked for during the gyro calibration
// with the robot in the hand. The test waits for the calibration, holds
// kRearmHoldMs, then pulses each wheel for 120 ms; the first pulse enables
// the drivers and the board's hand lets go (Hand), so the body's reaction is
// the plant's on the floor. Outcome: the code in STATUS from the verdict to
// the end, never armed.
constexpr std::uint8_t kMspWiringTest = 73;
constexpr double kWiringRequest_s = 0.15;
constexpr double kWiringObservation_s = 0.12;  // per wheel (firmware/app/robot.cpp, WiringLimits)

double wiring_verdict_by_s(const FaultContext& c) {
  const double boot_s = 0.1;  // the sensor's reset
  const double calibration_s = c.constants.at("kCalibrationSamples") * step_s(c.spec);
  return boot_s + calibration_s + c.constants.at("kRearmHoldMs") * 1e-3 + 2 * kWiringObservation_s +
         4 * step_s(c.spec);
}

FaultCase miswired(const std::string& name, const std::string& fault, void (*wire)(BoardPins&), int code) {
  FaultCase fc;
  fc.name = name;
  fc.fault = fault + ", wiring self-test (MSP 73) asked in the hand during the calibration";
  fc.expected = fmt::format("STATUS fault {} from the verdict (calibration + kRearmHoldMs + 2 x 120 ms) on, "
                            "never armed", code);
  fc.setup = [wire](const FaultContext& c) {
    PilSetup s{c.spec, PilOptions()};
    s.options.seconds = wiring_verdict_by_s(c) + poll_allowance_s();
    s.options.hand.hold = true;
    s.options.stop_when_fallen = false;  // released by the first pulse, disarmed, it falls: STATUS still counts
    wire(s.options.pins);
    s.options.uart.push_back({kWiringRequest_s, msp_request(kMspWiringTest)});
    poll_status(s.options, 0.05, s.options.seconds, kStatusPoll_s);
    return std::vector<PilSetup>{s};
  };
  fc.evaluate = [code](const FaultContext& c, const std::vector<FaultRun>& runs, Checks& k) {
    const PilRun& run = runs[0].pil;
    const double verdict_by_s = wiring_verdict_by_s(c);
    int armed = 0, after = 0, wrong = 0;
    for (const Status& s : statuses(run)) {
      armed += s.armed ? 1 : 0;
      if (s.time_s < verdict_by_s) continue;
      ++after;
      wrong += s.fault == code ? 0 : 1;
    }
    k.eq("STATUS answers saying armed", armed, 0);
    if (!k.ge("STATUS answers after the verdict", after, kPollsAfterVerdict - 1)) return;
    k.that(fmt::format("every STATUS after the verdict names fault {}", code), wrong == 0,
           fmt::format("{} of {} name another", wrong, after));
    k.note(fmt::format("fault {} by {:.3f} s, never armed; drivers first on at {:.3f} s (the first pulse)", code,
                       verdict_by_s, first_armed(run)));
  };
  return fc;
}

}  // namespace

std::vector<FaultCase> fault_matrix(const RobotSpec& spec) {
  std::vector<FaultCase> cases = {
      sensor_refusal("all_zeros_at_boot", "MPU6050 output registers read all zeros (the seed's failure)",
                     [](Mpu6050Faults& f) { f.all_zeros = true; }, kAllZero),
      sensor_while_armed("all_zeros_while_armed", "MPU6050 output registers read all zeros",
                         [](Mpu6050Faults& f) { f.all_zeros = true; }, kAllZero),
      sensor_refusal("absent", "MPU6050 absent (its address NACKed)", [](Mpu6050Faults& f) { f.absent = true; },
                     kAbsent, true),
      sensor_refusal("wrong_who_am_i", "WHO_AM_I reads 0x70", [](Mpu6050Faults& f) { f.who_am_i = 0x70; }, kWrongId),
      sensor_while_armed("frozen", "MPU6050 samples frozen", [](Mpu6050Faults& f) { f.frozen = true; }, kFrozen),
      bus_held_low(),
      link_loss_while_driving(),
      malformed_and_random_msp(),
      low_battery(),
      gyro_bias(),
      noise_x10(),
      push_beyond_recovery(),
      miswired("miswired_imu_upside_down", "the MPU6050 board fitted upside down (rotated 180 deg about x)",
               [](BoardPins& p) { p.imu_mounting = ImuMounting::upside_down; }, kImuMounting),
      miswired("miswired_imu_rotated", "the MPU6050 board fitted rotated 180 deg about z (the pitch axis reversed)",
               [](BoardPins& p) { p.imu_mounting = ImuMounting::rotated_180_about_z; }, kImuMounting),
  };
  if (spec.actuator.type == ActuatorType::stepper) {
    cases.push_back(overload_lost_steps());
    cases.push_back(miswired("miswired_dir_reversed", "the right A4988's DIR line reversed",
                             [](BoardPins& p) { p.stepper.dir_level_forward[1] = 0; }, kMotorReversed));
    // Both wheels pitching the body forward is what an IMU turned 180 deg
    // about z shows; without encoders it is named so.
    cases.push_back(miswired("miswired_both_dir_reversed", "both A4988s' DIR lines reversed",
                             [](BoardPins& p) { p.stepper.dir_level_forward = {0, 0}; }, kImuMounting));
  } else {
    cases.push_back(miswired("miswired_motors_swapped", "the left and right TB6612 pin sets (PWM, IN1, IN2) swapped",
                             [](BoardPins& p) {
                               std::swap(p.dc.pwm[0], p.dc.pwm[1]);
                               std::swap(p.dc.in1[0], p.dc.in1[1]);
                               std::swap(p.dc.in2[0], p.dc.in2[1]);
                             },
                             kMotorsSwapped));
    cases.push_back(miswired("miswired_leads_reversed", "the right motor's IN1 and IN2 exchanged",
                             [](BoardPins& p) { std::swap(p.dc.in1[1], p.dc.in2[1]); }, kMotorReversed));
    cases.push_back(miswired("miswired_encoder_swapped", "the left encoder's A and B lines exchanged",
                             [](BoardPins& p) { std::swap(p.dc.encoder_a[0], p.dc.encoder_b[0]); }, kEncoderSwapped));
  }
  return cases;
}

}  // namespace upright::faults
