// The stepper on a bench: body clamped, wheels free. Below the pull-out
// curve the rotor tracks its command; above it, it slips — the law alone
// decides, nothing counts steps as lost.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "seed_spec.hpp"
#include "upright/plant.hpp"

namespace upright {
namespace {

struct Tracking {
  double max_error_microsteps = 0;
  double final_error_microsteps = 0;
};

// Ramps the step rate at `accel_hz_s` up to `top_rate_hz`, then holds it.
Tracking run_ramp(double accel_hz_s, double top_rate_hz, double seconds) {
  const RobotSpec spec = test::seed_spec();
  PlantOptions options;
  options.mount = Mount::stand;
  Plant plant(spec, options);
  const double period = spec.mcu.control_period_s();
  Tracking tracking;
  for (int k = 1; k * period <= seconds + 1e-12; ++k) {
    PlantInputs inputs;
    const double rate = std::min(top_rate_hz, accel_hz_s * (k - 0.5) * period);
    inputs.step_rate_hz = {rate, -rate};
    plant.step_to(k * period, inputs);
    for (int wheel = 0; wheel < 2; ++wheel) {
      // The driver's exact position (the pulse count is its floor).
      const double commanded = plant.commanded_angle_rad(wheel) / plant.microstep_angle_rad();
      const double error = commanded - plant.actual_microsteps(wheel);
      tracking.max_error_microsteps = std::max(tracking.max_error_microsteps, std::abs(error));
      tracking.final_error_microsteps = std::abs(error);
    }
  }
  return tracking;
}

TEST(StepperBench, BelowPullOutTracksWithinOneMicrostep) {
  // 1.5 rev/s reached at 30 rev/s^2: the rotor's inertia needs ~4 mN m, the
  // damping ~10 mN m, far under the 0.22 N m the curve gives there.
  const double microsteps_per_rev = 3200;
  const Tracking t = run_ramp(30 * microsteps_per_rev, 1.5 * microsteps_per_rev, 0.5);
  EXPECT_LT(t.max_error_microsteps, 1.0);
}

TEST(StepperBench, AbovePullOutLosesSteps) {
  // 25 rev/s in one control period: beyond the curve (0.05 N m at 15 rev/s)
  // and beyond what the holding torque can accelerate the rotor to.
  const double microsteps_per_rev = 3200;
  const Tracking t = run_ramp(1e9, 25 * microsteps_per_rev, 0.3);
  // Whole blocks of four full steps (64 microsteps) slip; by far more than one.
  EXPECT_GT(t.final_error_microsteps, 10 * 64);
}

TEST(StepperBench, CommandedPositionFollowsStepCounts) {
  const RobotSpec spec = test::seed_spec();
  PlantOptions options;
  options.mount = Mount::stand;
  Plant plant(spec, options);
  PlantInputs inputs;
  inputs.microstep_hold = std::array<long, 2>{5, -3};
  plant.step_to(0.002, inputs);
  EXPECT_EQ(plant.commanded_microsteps(0), 5);
  EXPECT_EQ(plant.commanded_microsteps(1), -3);
  PlantInputs rate;
  rate.step_rate_hz = {1250, 0};  // 2.5 microsteps per 2 ms: 2, then 3
  plant.step_to(0.004, rate);
  EXPECT_EQ(plant.commanded_microsteps(0), 7);
  plant.step_to(0.006, rate);
  EXPECT_EQ(plant.commanded_microsteps(0), 10);
}

// The staircase (PlantInputs::microstep_hold): the field is at the held count
// from the interval's start, where the sweep at the rate that reaches it only
// gets there at the end; a STEP edge on an interval's end (jump_microsteps_to)
// moves it at once.
TEST(StepperCommand, HeldCountJumpsAtTheIntervalStart) {
  const RobotSpec spec = test::seed_spec();
  PlantOptions options;
  options.mount = Mount::stand;
  Plant held(spec, options), swept(spec, options);
  PlantInputs hold, target;
  hold.microstep_hold = std::array<long, 2>{1, -1};
  target.step_rate_hz = {500, -500};  // one microstep in the 2 ms
  held.step_to(2e-3, hold);
  swept.step_to(2e-3, target);
  EXPECT_EQ(held.commanded_microsteps(0), 1);
  EXPECT_EQ(held.commanded_microsteps(1), -1);
  // One microstep ahead of the rotor from the start: the torque has pulled
  // the held rotor forward, the swept one only half as far or less.
  EXPECT_GT(held.wheel_angle_rad(0), 1.8 * swept.wheel_angle_rad(0));
  EXPECT_GT(swept.wheel_angle_rad(0), 0);
  EXPECT_LT(held.wheel_angle_rad(1), 0);
  held.jump_microsteps_to({2, -2});
  EXPECT_EQ(held.commanded_microsteps(0), 2);
  EXPECT_DOUBLE_EQ(held.commanded_angle_rad(1), -2 * held.microstep_angle_rad());
  EXPECT_LT(held.motor_torque_N_m(1), 0);
}

// On the floor, a rotor let go half a microstep off its command rings in the
// ~30-40 Hz, zeta ~0.01 stepper modes. The default fixed-step integrator must
// follow that ringing as a tight error-controlled reference does.
std::vector<double> ringing(PlantOptions options) {
  const RobotSpec spec = test::seed_spec();
  Plant plant(spec, options);
  PlantPoint start;
  const double half_microstep = 0.5 * 2 * pi / 3200;
  start.wheel_rad = {half_microstep, half_microstep};
  plant.reset(start);
  const PlantInputs hold;  // no pulses: the command stays where reset put it
  std::vector<double> wheel_spin;
  for (int k = 1; k <= 150; ++k) {
    plant.step_to(k * 2e-3, hold);
    wheel_spin.push_back(plant.wheel_angle_rad(0) + plant.tilt_rad());
  }
  return wheel_spin;
}

TEST(StepperMode, DefaultIntegratorResolvesTheRinging) {
  PlantOptions reference;
  reference.integrator = PlantIntegrator::runge_kutta_merson;
  reference.accuracy = 1e-10;
  reference.max_step_s = 2e-3;
  const std::vector<double> exact = ringing(reference);
  const std::vector<double> fast = ringing(PlantOptions{});
  double amplitude = 0, error = 0;
  for (size_t k = 0; k < exact.size(); ++k) {
    amplitude = std::max(amplitude, std::abs(exact[k]));
    error = std::max(error, std::abs(fast[k] - exact[k]));
  }
  EXPECT_LT(error / amplitude, 0.1);  // measured 0.08 over 0.3 s (about ten periods)
}

}  // namespace
}  // namespace upright
