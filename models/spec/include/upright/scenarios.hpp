// What the spec's scenarios mean to every stage that runs them (the tuner's
// linear model, MIL/SIL, the LQR reference, PIL): the robustness corners the
// plant is varied over, how long a push and the trim before a balanced start
// last, and which scenario a stage picks.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "upright/spec.hpp"

namespace upright {

// The spec at each robustness corner: nominal first, then every sign
// combination of mass, CoM height and inertia.
struct Corner {
  std::string name;
  RobotSpec spec;
};
std::vector<Corner> robustness_corners(const RobotSpec& spec);

// A push is a hand's shove: its impulse spread evenly over this long, in
// the linear model and on the nonlinear plant alike.
inline constexpr double kPushDuration_s = 0.02;
// The control intervals a push of duration_s spreads over (at least one).
int push_intervals(double duration_s, double period_s);

// A scenario's push as the impulse of each control interval: its N s spread
// evenly over kPushDuration_s from push_at_s; none for a scenario without one.
class PushSchedule {
 public:
  PushSchedule(const Scenario& scenario, double period_s);
  double impulse_N_s(long step) const;  // step 0 at the scenario's start

 private:
  double push_N_s_;
  long first_step_;  // -1: no push
  int steps_;
};

// A scenario that starts balanced (a push, a speed step) follows this long
// of balancing from boot, in the linear model and on the nonlinear plant
// (MilOptions::trim_s) alike: whatever of the accelerometer bias's start-up
// transient is left after it is part of the scenario.
inline constexpr double kTrimDuration_s = 6.0;

// What a scenario asks the robot to recover from.
enum class Excitation { initial_tilt, push, speed_step };
bool has_excitation(const Scenario& scenario, Excitation excitation);

// The first scenario, in the spec's order, with any of `excitations`;
// nullptr when none has.
const Scenario* first_scenario_with(const RobotSpec& spec, std::initializer_list<Excitation> excitations);

// The scenario called `name`; throws std::runtime_error when there is none.
const Scenario& scenario_named(const RobotSpec& spec, const std::string& name);

}  // namespace upright
