// MIL: one scenario of the spec on the nonlinear Simbody plant, sensed by the
// MPU6050 model (noise on, fixed seed) and closed by a controller with the
// ReferenceController interface, at the spec's control rate.
//
//   t_k:   the MPU6050's latest sample (and the wheel counts) -> controller
//          -> output u_k, applied over [t_{k+1}, t_{k+2})   (one period of
//          computation delay: the firmware computes during the period and
//          writes the step rates at the next tick)
//   before t = 0: the robot is held still at the initial tilt for the
//          calibration time; the plant is not stepped, only the sensor runs,
//          and the mean raw gyro_y is the controller's gyro bias
//   speed_step: a drive command frame at t = 0 and every 100 ms (EZ-GUI)
//   push: its impulse spread evenly over kPushDuration_s of control intervals
//   stepper: the rotor field sweeps at the commanded rate, or
//          (stepper_pulses) follows the firmware's counted STEP pulses
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "upright/controller_design.hpp"
#include "upright/plant.hpp"
#include "upright/reference_controller.hpp"
#include "upright/scenarios.hpp"
#include "upright/spec.hpp"

namespace upright::verify {

// What the runner needs of a controller: ReferenceController, SilController.
class LoopController {
 public:
  virtual ~LoopController() = default;
  virtual void reset(double gyro_bias_lsb) = 0;
  virtual ControllerOutputs step(const ControllerInputs& in) = 0;
};

class ReferenceLoopController : public LoopController {
 public:
  explicit ReferenceLoopController(const ControllerDesign& design) : controller_(design) {}
  void reset(double gyro_bias_lsb) override { controller_.reset(gyro_bias_lsb); }
  ControllerOutputs step(const ControllerInputs& in) override { return controller_.step(in); }

 private:
  ReferenceController controller_;
};

struct MilOptions {
  std::uint64_t sensor_seed = 1;
  double calibration_s = 0.5;
  double command_interval_s = 0.1;   // EZ-GUI sends SET_RAW_RC every 100 ms
  double duration_s = 0;             // 0: the scenario's duration
  // A scenario that starts balanced (Scenario::starts_balanced) is preceded by
  // this long of balancing from upright: the speed integrator takes up the
  // accelerometer's bias before the push or the speed step. Not recorded.
  double trim_s = kTrimDuration_s;  // codegen/tuner's loop model assumes the same
  // A fallen robot lies on the floor (the plant's chassis contact): the run
  // goes on to the scenario's end and shows it lying; true stops at the fall.
  bool stop_when_fallen = false;
  // Stepper: drive the plant with the firmware's STEP pulses, as the PIL board
  // does (upright/step_pulses.hpp): the rates go to an emulation of the
  // firmware's pulse timer at each control tick, and the plant is stepped at
  // each pulse, the rotor field held at the count between pulses (the
  // driver's staircase), and at least every pulse_lockstep_s (a whole number
  // of windows per control period, as PilOptions::lockstep_period_s), where
  // the sensor sees the plant. false: the field sweeps linearly at the
  // commanded rate over each control interval (the fractional position).
  bool stepper_pulses = false;
  double pulse_lockstep_s = 1e-3;
  PlantOptions plant;
};

// One control instant t_k: the plant's state at t_k, what the controller read
// and computed at t_k, and what the actuators were given over [t_k, t_{k+1}).
struct MilSample {
  double time_s = 0;
  double tilt_rad = 0, tilt_rate_rad_s = 0;
  double ground_speed_m_s = 0;                    // r (mean wheel rate + tilt rate)
  double speed_command_m_s = 0;                   // what the link has asked for so far
  std::array<double, 2> wheel_rad{}, wheel_rate_rad_s{};
  std::array<double, 2> commanded_microsteps{};   // stepper: the driver's position (fractional unless pulsed)
  std::array<double, 2> actual_microsteps{};      // stepper: the rotor
  std::array<double, 2> step_rate_hz{};           // applied over [t_k, t_{k+1})
  std::array<double, 2> duty{};                   // dc_motor, applied over [t_k, t_{k+1})
  std::array<double, 2> motor_torque_N_m{};       // electromagnetic (stepper: without damping)
  std::array<double, 2> available_torque_N_m{};   // pull-out at that speed (dc: full duty)
  ControllerInputs inputs;                        // raw, for SIL replay
  ControllerOutputs outputs;                      // computed at t_k (applied from t_{k+1})
};

struct MilMetrics {
  double settling_time_s = 0;       // tilt and speed inside the bands from then on
  bool settled = false;             // inside the bands at the end of the run
  double overshoot_fraction = 0;    // as codegen/tuner's evaluate_response
  double peak_tilt_rad = 0;
  double peak_step_rate_hz = 0;     // stepper; dc: peak wheel speed in encoder counts/s
  double peak_torque_fraction = 0;  // of the torque available at that speed
  double max_step_error_microsteps = 0;
  int lost_full_steps = 0;          // rotor slipped to another equilibrium (blocks of 4 full steps)
  bool fell = false;
  double fell_at_s = 0;
};

struct MilRun {
  std::string scenario, corner;
  double gyro_bias_lsb = 0;         // the calibration's estimate
  double period_s = 0;
  std::vector<MilSample> samples;
  MilMetrics metrics;
};

// The sensor as it reads with the robot held still at `tilt_rad`.
ImuKinematics held_still_kinematics(double tilt_rad);

// `spec` is the plant's (a robustness corner); the controller carries its own design.
MilRun run_mil(const RobotSpec& spec, const Scenario& scenario,
               LoopController& controller, const MilOptions& options = {}, const std::string& corner = "nominal");

// Metrics of a recorded trajectory against the spec's bands and actuator
// (fell and fell_at_s are the runner's: they come from the plant).
MilMetrics compute_metrics(const std::vector<MilSample>& samples, double period_s, const Scenario& scenario,
                           const RobotSpec& spec);

// A finished run's metrics from its samples, keeping the runner's fell and
// fell_at_s.
MilMetrics finished_metrics(const MilRun& run, const Scenario& scenario, const RobotSpec& spec);

// Rows of the CSV written by `upright verify --csv-dir`.
std::string mil_csv(const MilRun& run);

}  // namespace upright::verify
