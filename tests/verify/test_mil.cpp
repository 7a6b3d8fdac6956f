// The MIL runner: one period of computation delay, gyro calibration, exact
// replay of the recorded inputs, a failing design reported as failing, and
// the metrics against a hand-computed trajectory. Whether the committed gains
// meet the spec is for `upright verify` to report, not for these tests.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "test_support.hpp"
#include "upright/spec_summary.hpp"
#include "upright/verify.hpp"

namespace {

using namespace upright;
using namespace upright::verify;

constexpr double kDeg = radians_per_degree;

TEST(Mil, OutputIsAppliedOnePeriodLate) {
  const auto r = test::seed_robot();
  const MilRun run = test::probe_run(r);
  const double T = r.spec.mcu.control_period_s();
  ASSERT_EQ(run.samples.size(), 30u);
  EXPECT_EQ(run.samples[0].step_rate_hz[0], 0.0);
  for (size_t k = 0; k + 1 < run.samples.size(); ++k) {
    // Computed at t_k, applied over [t_{k+1}, t_{k+2}).
    EXPECT_EQ(run.samples[k + 1].step_rate_hz[0], run.samples[k].outputs.step_rate_left_hz) << k;
    EXPECT_EQ(run.samples[k + 1].step_rate_hz[1], run.samples[k].outputs.step_rate_right_hz) << k;
  }
  // The first non-zero output (computed at step 10) moves the driver from t_11 on.
  EXPECT_EQ(run.samples[11].commanded_microsteps[0], run.samples[10].commanded_microsteps[0]);
  EXPECT_NEAR(run.samples[12].commanded_microsteps[0] - run.samples[11].commanded_microsteps[0], 1000 * T, 1e-9);
  EXPECT_EQ(run.samples[21].commanded_microsteps[1], run.samples[0].commanded_microsteps[1]);
  EXPECT_NEAR(run.samples[22].commanded_microsteps[1] - run.samples[21].commanded_microsteps[1], -500 * T, 1e-9);
}

TEST(Mil, CalibrationEstimatesTheGyroBias) {
  const auto r = test::seed_robot();
  Scenario sc = scenario_named(r.spec, "initial_tilt_10deg");
  sc.duration_s = 0.01;
  ReferenceLoopController controller(r.design);
  const MilRun run = run_mil(r.spec, sc, controller);
  const double bias_dps = run.gyro_bias_lsb / r.spec.imu.gyro_lsb_per_dps();
  const double spec_dps = r.spec.imu.gyro_bias_rad_s[1] / kDeg;
  std::cout << "calibrated gyro_y bias " << bias_dps << " deg/s, spec " << spec_dps << " deg/s\n";
  EXPECT_NEAR(bias_dps, spec_dps, 0.2);
}

TEST(Mil, RecordedInputsReplayBitForBit) {
  const auto r = test::seed_robot();
  Scenario sc = scenario_named(r.spec, "speed_step");
  sc.duration_s = 1.0;
  ReferenceLoopController controller(r.design);
  MilOptions options;
  options.trim_s = 0;  // every step the controller took is recorded
  const MilRun run = run_mil(r.spec, sc, controller, options);
  ASSERT_GT(run.samples.size(), 10u);
  ReferenceController replay(r.design);
  replay.reset(run.gyro_bias_lsb);
  int commands = 0;
  for (size_t k = 0; k < run.samples.size(); ++k) {
    const MilSample& s = run.samples[k];
    commands += s.inputs.command_received;
    const ControllerOutputs out = replay.step(s.inputs);
    ASSERT_EQ(out.step_rate_left_hz, s.outputs.step_rate_left_hz) << k;
    ASSERT_EQ(out.step_rate_right_hz, s.outputs.step_rate_right_hz) << k;
    ASSERT_EQ(out.tilt_rad, s.outputs.tilt_rad) << k;
    ASSERT_EQ(out.tilt_setpoint_rad, s.outputs.tilt_setpoint_rad) << k;
    ASSERT_EQ(out.motors_enabled, s.outputs.motors_enabled) << k;
  }
  // One EZ-GUI frame every 100 ms from t = 0 (unless the robot fell first).
  EXPECT_EQ(commands, static_cast<int>((run.samples.size() + 49) / 50));
  EXPECT_EQ(run.samples[0].inputs.speed_command_mm_s, 200);
}

TEST(Mil, ZeroGainsFallAndFail) {
  const auto r = test::seed_robot();
  const ControllerDesign zero = make_controller_design(r.spec, CascadeGains{});
  ReferenceLoopController controller(zero);
  const Scenario& sc = scenario_named(r.spec, "initial_tilt_10deg");
  VerifiedRun v;
  v.run = run_mil(r.spec, sc, controller);
  v.checks = check_requirements(v.run.metrics, r.spec);
  EXPECT_TRUE(v.run.metrics.fell);
  // Released at 10 deg with the motors holding, it topples in well under 2 s.
  EXPECT_GT(v.run.metrics.fell_at_s, 0.2);
  EXPECT_LT(v.run.metrics.fell_at_s, 2.0);
  EXPECT_FALSE(v.run.metrics.settled);
  EXPECT_FALSE(v.passed());
  const std::string table = requirements_table({v}, r.spec, "MIL");
  std::cout << table;
  EXPECT_NE(table.find("yes!"), std::string::npos);
  EXPECT_NE(table.find("FAIL initial_tilt_10deg @ nominal"), std::string::npos);
  EXPECT_NE(table.find("fell at"), std::string::npos);
}

// After the fall the run goes on to the scenario's end with the robot lying
// on its chassis: the tilt never passes the lying tilt by more than the
// impact's overshoot and ends within 1 deg of it, both robots, the
// controller's cut-off holding the motors.
TEST(Mil, AFallenRobotLiesOnTheFloorToTheRunsEnd) {
  for (const char* robot : {"seed-robot", "dc-encoder-robot"}) {
    const RobotSpec spec = load_spec(test::repo(std::string("models/") + robot + ".yaml"));
    const ControllerDesign zero = make_controller_design(spec, CascadeGains{});
    ReferenceLoopController controller(zero);
    const Scenario& sc = scenario_named(spec, "initial_tilt_10deg");
    const MilRun run = run_mil(spec, sc, controller);
    const double T = spec.mcu.control_period_s();
    const double lying = lying_tilt_rad(spec);
    ASSERT_TRUE(run.metrics.fell) << robot;
    EXPECT_EQ(run.samples.size(), static_cast<size_t>(std::lround(sc.duration_s / T))) << robot;
    double peak = 0;
    for (const MilSample& s : run.samples) peak = std::max(peak, std::fabs(s.tilt_rad));
    std::printf("%s: fell at %.3f s, peak |tilt| %.2f deg, at the end %.2f deg (lying %.2f)\n", robot,
                run.metrics.fell_at_s, peak / kDeg, run.samples.back().tilt_rad / kDeg, lying / kDeg);
    EXPECT_LT(run.metrics.fell_at_s, 2.0) << robot;  // the first crossing, not the last lying sample
    EXPECT_LT(peak, lying + 2 * kDeg) << robot;
    EXPECT_NEAR(run.samples.back().tilt_rad, lying, 1 * kDeg) << robot;
    EXPECT_NEAR(run.metrics.peak_tilt_rad, peak, 1e-12) << robot;
  }
}

MilSample sample(double t, double tilt, double speed) {
  MilSample s;
  s.time_s = t;
  s.tilt_rad = tilt;
  s.ground_speed_m_s = speed;
  return s;
}

TEST(Metrics, InitialTiltTrajectoryAsHandComputed) {
  RobotSpec spec = test::seed_robot().spec;  // 16 microsteps
  spec.requirements.settling_band_rad = 0.01;
  spec.requirements.settling_band_speed_m_s = 0.05;
  Scenario sc;
  sc.initial_tilt_rad = 0.1;
  std::vector<MilSample> s = {sample(0.0, 0.1, 0),      sample(0.1, 0.05, 0),  sample(0.2, -0.02, 0),
                              sample(0.3, 0.005, 0.06), sample(0.4, 0.005, 0), sample(0.5, -0.008, 0.01)};
  s[1].step_rate_hz = {1000, -3000};
  s[2].motor_torque_N_m = {0.05, -0.1};
  s[2].available_torque_N_m = {0.2, 0.125};
  s[4].commanded_microsteps = {100, 0};
  s[4].actual_microsteps = {80, 0};   // 20 microsteps behind: inside two full steps
  s[5].commanded_microsteps = {0, 200};
  s[5].actual_microsteps = {0, 160};  // 40 behind: past two full steps, one tooth (4 full steps) slipped
  const MilMetrics m = compute_metrics(s, 0.1, sc, spec);
  EXPECT_NEAR(m.settling_time_s, 0.4, 1e-12);  // last outside at 0.3 s (speed)
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.overshoot_fraction, 0.2, 1e-12);  // 0.02 opposite / 0.1
  EXPECT_NEAR(m.peak_tilt_rad, 0.1, 1e-12);
  EXPECT_NEAR(m.peak_step_rate_hz, 3000, 1e-9);
  EXPECT_NEAR(m.peak_torque_fraction, 0.8, 1e-12);
  EXPECT_NEAR(m.max_step_error_microsteps, 40, 1e-12);
  EXPECT_EQ(m.lost_full_steps, 4);
  const auto checks = check_requirements(m, spec);
  EXPECT_TRUE(checks[0].passed);   // 0.4 s <= 2 s
  EXPECT_TRUE(checks[1].passed);   // 20 % <= 40 %
  EXPECT_TRUE(checks[3].passed);   // 80 % < 100 %
  EXPECT_FALSE(checks[4].passed);  // lost steps
}

TEST(Metrics, SpeedStepTrajectoryAsHandComputed) {
  RobotSpec spec = test::seed_robot().spec;
  spec.requirements.settling_band_rad = 0.01;
  spec.requirements.settling_band_speed_m_s = 0.05;
  Scenario sc;
  sc.speed_step_m_s = 0.2;
  std::vector<MilSample> s = {sample(0.0, 0, 0), sample(0.1, 0, 0.1), sample(0.2, 0, 0.26), sample(0.3, 0, 0.21),
                              sample(0.4, 0, 0.2)};
  MilMetrics m = compute_metrics(s, 0.1, sc, spec);
  EXPECT_NEAR(m.settling_time_s, 0.3, 1e-12);        // 0.26 is the last outside
  EXPECT_NEAR(m.overshoot_fraction, 0.3, 1e-12);     // 0.06 / 0.2
  EXPECT_TRUE(m.settled);
  s.back().ground_speed_m_s = 0.1;                   // outside at the end: never settled
  m = compute_metrics(s, 0.1, sc, spec);
  EXPECT_FALSE(m.settled);
  EXPECT_NEAR(m.settling_time_s, 0.5, 1e-12);
  EXPECT_FALSE(check_requirements(m, spec)[0].passed);
}

TEST(Mil, CommittedDesignRunsToItsEnd) {
  // Plumbing with whatever gains are committed: the run covers the scenario
  // at the control instants to its end, fallen or not (a fallen robot lies).
  const auto r = test::seed_robot();
  const Scenario& sc = scenario_named(r.spec, "initial_tilt_10deg");
  ReferenceLoopController controller(r.design);
  VerifiedRun v;
  v.run = run_mil(r.spec, sc, controller);
  v.checks = check_requirements(v.run.metrics, r.spec);
  std::cout << requirements_table({v}, r.spec, "MIL");
  const double T = r.spec.mcu.control_period_s();
  ASSERT_FALSE(v.run.samples.empty());
  for (size_t k = 0; k < v.run.samples.size(); ++k) ASSERT_NEAR(v.run.samples[k].time_s, k * T, 1e-9);
  EXPECT_NEAR(v.run.samples[0].tilt_rad, sc.initial_tilt_rad, 1e-12);
  EXPECT_EQ(v.run.samples.size(), static_cast<size_t>(std::lround(sc.duration_s / T)));
  if (v.run.metrics.fell) {
    EXPECT_NEAR(std::fabs(v.run.samples.back().tilt_rad), lying_tilt_rad(r.spec), 1 * kDeg);
  }
}

TEST(Mil, PushIsSpreadOverTwentyMilliseconds) {
  // Motors holding (zero gains), upright: only the push moves the robot.
  const auto r = test::seed_robot();
  const ControllerDesign zero = make_controller_design(r.spec, CascadeGains{});
  ReferenceLoopController controller(zero);
  Scenario sc = scenario_named(r.spec, "push");
  sc.duration_s = sc.push_at_s + 0.05;
  const MilRun run = run_mil(r.spec, sc, controller);
  const double T = r.spec.mcu.control_period_s();
  const size_t at = static_cast<size_t>(std::lround(sc.push_at_s / T));
  const size_t end = at + static_cast<size_t>(std::lround(0.02 / T));
  ASSERT_GT(run.samples.size(), end + 5);
  EXPECT_LT(std::fabs(run.samples[at].tilt_rad), 0.01 * kDeg);
  EXPECT_LT(std::fabs(run.samples[at].tilt_rate_rad_s), 0.01 * kDeg);
  // The rate grows at every interval of the push...
  for (size_t k = at; k < end; ++k) EXPECT_GT(run.samples[k + 1].tilt_rate_rad_s, run.samples[k].tilt_rate_rad_s) << k;
  // ... and the robot leans forward after it.
  EXPECT_GT(run.samples[end + 5].tilt_rad, 0.2 * kDeg);
  // Magnitude: angular momentum about the contact line, J (h + r) = I_contact w,
  // for the robot rolling as one rigid body (motors holding). The magnetic
  // spring lets the wheels give a little, so the body turns somewhat faster.
  const auto& b = r.spec.body;
  const double wr = r.spec.wheels.radius_m(), arm = b.com_height_m + wr;
  const double contact_inertia = b.pitch_inertia_kg_m2 + b.mass_kg * arm * arm +
                                 2 * (r.spec.wheels.axial_inertia_kg_m2() + r.spec.wheels.mass_kg * wr * wr);
  const double rigid_rate = sc.push_N_s * arm / contact_inertia;
  std::cout << "tilt rate after the push " << run.samples[end].tilt_rate_rad_s << " rad/s, rigid estimate "
            << rigid_rate << " rad/s\n";
  EXPECT_GT(run.samples[end].tilt_rate_rad_s, 0.8 * rigid_rate);
  EXPECT_LT(run.samples[end].tilt_rate_rad_s, 1.5 * rigid_rate);
}

TEST(Suite, EveryScenarioAtEveryCorner) {
  const auto r = test::seed_robot();
  std::vector<std::string> progress;
  const auto runs = run_scenarios(
      r.spec, [&r] { return std::make_unique<ReferenceLoopController>(r.design); }, {},
      [&progress](const std::string& line) { progress.push_back(line); });
  const size_t expected = 9 * r.spec.requirements.scenarios.size();
  ASSERT_EQ(runs.size(), expected);
  ASSERT_EQ(progress.size(), expected);
  EXPECT_EQ(runs.front().run.corner, "nominal");
  EXPECT_EQ(progress.front(), "[1/27] initial_tilt_10deg @ nominal");
  for (const auto& v : runs) EXPECT_EQ(v.checks.size(), 6u);
  const std::string table = requirements_table(runs, r.spec, "MIL");
  std::cout << table;
  // One row per run, and the verdict line agrees with all_passed.
  size_t rows = 0;
  for (size_t at = 0; (at = table.find("PASS\n", at)) != std::string::npos; ++at) ++rows;
  for (size_t at = 0; (at = table.find("FAIL\n", at)) != std::string::npos; ++at) ++rows;
  EXPECT_EQ(rows, expected);
  EXPECT_EQ(table.find("all 27 runs meet the requirements") != std::string::npos, all_passed(runs));
}

}  // namespace

namespace {

// Issue 4's proof: the committed (tuned) seed design meets every requirement
// of the seed spec in every scenario at every robustness corner on the
// nonlinear plant with the MPU6050 model, noise on.
TEST(Mil, CommittedSeedDesignMeetsTheSpecAtEveryCorner) {
  const auto r = test::seed_robot();
  const auto runs = run_scenarios(r.spec, [&r] { return std::make_unique<ReferenceLoopController>(r.design); });
  std::cout << requirements_table(runs, r.spec, "MIL");
  ASSERT_EQ(runs.size(), 27u);
  double worst_settling = 0;
  for (const VerifiedRun& v : runs) {
    EXPECT_FALSE(v.run.metrics.fell) << v.run.scenario << " @ " << v.run.corner;
    EXPECT_EQ(v.run.metrics.lost_full_steps, 0) << v.run.scenario << " @ " << v.run.corner;
    EXPECT_LE(v.run.metrics.overshoot_fraction, r.spec.requirements.max_overshoot_fraction);
    worst_settling = std::max(worst_settling, v.run.metrics.settling_time_s);
  }
  EXPECT_TRUE(all_passed(runs));
  EXPECT_LE(worst_settling, r.spec.requirements.settling_time_s);
}

}  // namespace
