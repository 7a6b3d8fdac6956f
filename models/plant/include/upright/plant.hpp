// The robot as a Simbody multibody system, built from its spec.
//
//   Ground --Planar (x, y, yaw)--> base (massless, at axle height)
//          base --Pin (pitch)--> body (chassis, battery, boards)
//          body --Pin--> left wheel, body --Pin--> right wheel
//   Rolling without slip at both contacts and no lateral slip: three
//   nonholonomic equations in one constraint element (RollingModel), or
//   Simbody's NoSlip1D per contact for comparison.
//   Motor torques act on the wheel pins, so they react on the body.
//   Fallen, the chassis' top rests on the floor: a compliant contact with
//   friction (FloorContact), no force at all until it touches.
//
// Frames: x forward, y left, z up; the body frame's origin is the axle
// midpoint. Tilt is the body's pitch about +y (positive: leaning forward).
// Wheel index 0 is the left wheel (+y), 1 the right. Wheel angles, speeds,
// microstep positions and motor torques are those of the wheel relative to the
// body (what the motor shaft and its encoder or step counter see), positive
// driving the robot forward, for both wheels.
#pragma once

#include <array>
#include <memory>
#include <optional>

#include "upright/mpu6050.hpp"
#include "upright/spec.hpp"

namespace upright {

enum class WheelDrive {
  actuator,  // the spec's actuator: stepper torque law or DC gear motor
  ideal,     // kinematic wheel: the wheel's acceleration relative to the body is prescribed
  torque,    // the wheel torque is the input (analysis and tests)
};

enum class Mount {
  floor,     // rolling on a flat floor
  stand,     // body clamped at axle height, wheels spinning free (a bench test)
};

// Measured on the seed robot (bench/plant and the ringing test): a stepper
// held half a microstep off its command rings at ~30 Hz with zeta ~0.01.
enum class PlantIntegrator {
  semi_explicit_euler_fixed, // default, 1 ms: one evaluation per step; keeps the damping of a
                             // lightly damped mode (its per-step decay is the exact one to first
                             // order), ringing within ~8 % over 0.3 s; > 20x real time
  merson_fixed,              // RK-Merson, 4th order, fixed 2 ms: ringing within 0.2 %; ~2.5x dearer
  runge_kutta_3_fixed,       // 3rd order, fixed: at 2 ms it over-damps the stepper mode (~25 % in 0.3 s)
  runge_kutta_merson,        // error controlled (accuracy): reference runs, energy checks
};

enum class RollingModel {
  mobility_equations,  // one constraint element: forward, lateral and yaw rolling equations
  no_slip_1d,          // Simbody NoSlip1D at each contact (+ one lateral): agrees rolling straight,
                       // but does work when turning (tests/plant/test_energy.cpp); ~1.6x dearer
};

struct PlantOptions {
  WheelDrive drive = WheelDrive::actuator;
  Mount mount = Mount::floor;
  RollingModel rolling = RollingModel::mobility_equations;
  bool motors_enabled = true;     // false: drivers off, no motor torque at all
  bool friction = true;           // stepper damping, DC friction
  // A fallen robot lies on its chassis' top (BodySpec::chassis_top_m) at
  // upright::lying_tilt_rad; false: the chassis passes through the floor and
  // the body swings about the axle as a pendulum (the energy checks).
  bool chassis_contact = true;
  double fallen_angle_rad = radians_from_degrees(80.0);
  PlantIntegrator integrator = PlantIntegrator::semi_explicit_euler_fixed;
  double max_step_s = 1e-3;       // fixed-step integrators: the largest step (each control interval is
                                  // split into equal steps no longer than this)
  double accuracy = 1e-6;         // error-controlled integrators
};

// The options of a stepper plant driven pulse by pulse (the PIL board, MIL's
// stepper_pulses): the field is a staircase and the plant is stepped from
// one STEP edge to the next, in intervals as uneven as the pulses. There the
// fixed-step semi-explicit Euler integrator, converged for the swept field
// (MIL's settling times agree with 0.25 ms steps within 4 ms), is not: its
// error does not average out over steps as uneven as the pulses and leaves a
// steady error in the accelerometer's view of the chassis. At a heavy corner of the seed,
// driving at 0.2 m/s, the accelerometer's tilt was 0.060 rad off the true one
// where the swept field's is 0.023 (the sensor's bias; 0.037 with 0.1 ms
// steps), the estimate followed it and 5 of 27 pulse-level MIL runs failed.
// The error-controlled RK-Merson reads within 0.001 rad of the swept field
// and passes all 27 (tests/verify/test_step_pulses.cpp). It costs about five
// evaluations per pulse interval, so the PIL board keeps Euler on the stand,
// where the body is clamped and the wheels spin at the top step rate.
PlantOptions pulse_driven(PlantOptions options);

// Held over one control interval (from the current time to step_to's target).
struct PlantInputs {
  // Stepper: signed STEP pulse rate per wheel (microsteps per second). The
  // driver's position advances by whole pulses; evenly spaced pulses make
  // the commanded rotor angle move linearly over the interval.
  std::array<double, 2> step_rate_hz{};
  // Stepper, instead of the rate: the field held at this whole
  // microstep count over the interval, jumping there at its start. An A4988
  // moves its coil currents to the next microstep within microseconds of a
  // STEP rising edge, so stepping the plant at each edge with the count after
  // it (the PIL board, MIL's stepper_pulses) drives the rotor with the
  // staircase the real field is.
  std::optional<std::array<long, 2>> microstep_hold;
  // DC gear motor: PWM duty per wheel in [-1, 1] (sign = direction).
  std::array<double, 2> duty{};
  // Ideal wheel: wheel acceleration relative to the body.
  std::array<double, 2> wheel_accel_rad_s2{};
  // Torque drive: wheel torque from the body.
  std::array<double, 2> wheel_torque_N_m{};
};

// What an IMU rigidly mounted on the body at spec.imu.position_m senses, in
// the body frame (x forward, y left, z up): upright::ImuKinematics of the
// MPU6050 model (upright/mpu6050.hpp); at rest upright, specific force (0, 0, +g).

struct StepResult {
  double time_s = 0;
  bool fallen = false;            // |tilt| reached the fallen angle at some control instant
};

// The independent coordinates the linear model and initial conditions use.
struct PlantPoint {
  double tilt_rad = 0;
  double tilt_rate_rad_s = 0;
  std::array<double, 2> wheel_rad{};        // relative to the body
  std::array<double, 2> wheel_rate_rad_s{}; // relative to the body
};

class Plant {
 public:
  Plant(const RobotSpec& spec, PlantOptions options = {});
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Starts over at time zero in `point`, at rest on the floor at the origin
  // facing +x (floor mount); the base velocities follow from the rolling
  // constraints. Commanded microstep positions are set to the rotor's.
  void reset(const PlantPoint& point);

  // Integrates to `time_s` (the next control instant) with `inputs` held.
  StepResult step_to(double time_s, const PlantInputs& inputs);

  // Stepper: a STEP edge at the current instant. The driver's count jumps to
  // `counts` and the field holds there until the next step_to's inputs say
  // otherwise (an edge that falls on the end of an interval).
  void jump_microsteps_to(const std::array<long, 2>& counts);

  // A horizontal push on the body at its centre of mass, forward (+x of the
  // floor), delivered as a constant force over the next step_to interval.
  void push_next_interval(double impulse_N_s);

  // Sensors and state, at the current time.
  double time_s() const;
  double tilt_rad() const;
  double tilt_rate_rad_s() const;
  double wheel_angle_rad(int wheel) const;
  double wheel_rate_rad_s(int wheel) const;
  double yaw_rad() const;
  std::array<double, 2> floor_position_m() const;    // axle midpoint
  long commanded_microsteps(int wheel) const;        // stepper: the driver's position
  double commanded_angle_rad(int wheel) const;       // stepper: the rotor's magnetic equilibrium now
  double actual_microsteps(int wheel) const;         // stepper: rotor angle in microsteps
  long encoder_counts(int wheel) const;              // DC motor with encoder
  double motor_torque_N_m(int wheel) const;          // on the wheel, from the body
  ImuKinematics imu_kinematics() const;
  bool fallen() const;
  double energy_J() const;                           // kinetic + gravitational

  const RobotSpec& spec() const;
  const PlantOptions& options() const;
  double microstep_angle_rad() const;

  // Internal: the Simbody model, for the linearisation in this library.
  class Model;
  Model& model();

 private:
  std::unique_ptr<Model> model_;
};

}  // namespace upright
