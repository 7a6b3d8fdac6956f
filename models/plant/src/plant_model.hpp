// The Simbody side of upright::Plant (private to upright_plant).
#pragma once

#include <Simbody.h>

#include <array>
#include <memory>

#include "upright/actuator_laws.hpp"
#include "upright/plant.hpp"

namespace upright {

// What drives the wheel pins in a given state; held in discrete state
// variables so that a change between control instants is seen by the
// integrator as a change of the State, not of hidden members.
struct WheelCommand {
  // Stepper: commanded rotor angle theta_cmd(t) = angle + rate * (t - t0).
  double command_angle_rad = 0;
  double command_rate_rad_s = 0;
  double command_t0_s = 0;
  double duty = 0;                 // DC gear motor
  double torque_N_m = 0;           // direct wheel torque (analysis)
  double accel_rad_s2 = 0;         // ideal wheel
};

enum class MotorKind { stepper, dc_motor, torque, ideal };

class WheelMotors;  // the motor force element, in plant.cpp

class Plant::Model {
 public:
  Model(const RobotSpec& spec, PlantOptions options, MotorKind kind);

  // Builds a State at `point`, on the floor at the origin facing +x, with the
  // base velocities that satisfy the rolling constraints; commands as given.
  SimTK::State make_state(const PlantPoint& point, const std::array<WheelCommand, 2>& commands) const;
  PlantPoint point_of(const SimTK::State& state) const;

  void set_commands(SimTK::State& state, const std::array<WheelCommand, 2>& commands) const;
  WheelCommand command(const SimTK::State& state, int wheel) const;

  // Motor torque on the wheel (from the body) in a state realised to Velocity;
  // for the ideal wheel, the torque the prescribed motion needs (Acceleration).
  double wheel_torque_N_m(const SimTK::State& state, int wheel) const;
  double commanded_angle_rad(const SimTK::State& state, int wheel) const;

  ImuKinematics imu_kinematics(const SimTK::State& state) const;  // realises Acceleration
  double tilt_rad(const SimTK::State& state) const;
  double tilt_rate_rad_s(const SimTK::State& state) const;
  double tilt_accel_rad_s2(const SimTK::State& state) const;      // realised to Acceleration
  double wheel_angle_rad(const SimTK::State& state, int wheel) const;
  double wheel_rate_rad_s(const SimTK::State& state, int wheel) const;
  double wheel_accel_rad_s2(const SimTK::State& state, int wheel) const;

  RobotSpec spec;
  PlantOptions options;
  MotorKind kind;
  StepperLaw stepper;
  DcMotorLaw dc_motor;
  double wheel_radius_m = 0;
  double half_track_m = 0;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::MobilizedBody::Planar base;      // floor mount only
  SimTK::MobilizedBody body;              // Pin (floor) or Weld (stand)
  std::array<SimTK::MobilizedBody::Pin, 2> wheels;
  SimTK::Force::DiscreteForces push_force;
  WheelMotors* motors = nullptr;  // owned by the force subsystem

  // The run: integrator and driver positions.
  std::unique_ptr<SimTK::Integrator> integrator;
  std::array<long, 2> microsteps{};
  std::array<double, 2> step_position{};   // exact driver position, microsteps (floor = pulses sent)
  double pending_push_N_s = 0;
  bool has_fallen = false;
};

MotorKind motor_kind(const RobotSpec& spec, const PlantOptions& options);

}  // namespace upright
