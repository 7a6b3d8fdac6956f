#include "upright/mil.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "upright/actuator_laws.hpp"
#include "upright/mpu6050.hpp"
#include "upright/scenarios.hpp"
#include "upright/step_pulses.hpp"

namespace upright::verify {

namespace {

bool is_stepper(const RobotSpec& spec) { return spec.actuator.type == ActuatorType::stepper; }

// The raw inputs a firmware reads at a control instant.
ControllerInputs read_inputs(const Mpu6050& imu, const Plant& plant, bool stepper) {
  const Mpu6050Sample s = imu.latest_sample();
  ControllerInputs in;
  in.accel_x = s.accel_counts[0];
  in.accel_z = s.accel_counts[2];
  in.gyro_y = s.gyro_counts[1];
  // The stepper firmware counts the pulses it sends; the dc firmware its encoders.
  in.wheel_counts_left = static_cast<int32_t>(stepper ? plant.commanded_microsteps(0) : plant.encoder_counts(0));
  in.wheel_counts_right = static_cast<int32_t>(stepper ? plant.commanded_microsteps(1) : plant.encoder_counts(1));
  return in;
}

PlantInputs actuator_inputs(const ControllerOutputs& u) {
  PlantInputs p;
  if (!u.motors_enabled) return p;  // step rate 0 holds the rotor; duty 0 coasts
  p.step_rate_hz = {u.step_rate_left_hz, u.step_rate_right_hz};
  p.duty = {u.duty_left, u.duty_right};
  return p;
}

// Moves the plant and the sensor over one control interval of MIL's clock,
// the actuators holding the output applied over it: at the commanded rates in
// one plant step, or (MilOptions::stepper_pulses) at the pulses of the
// firmware's timer, the plant stepped pulse to pulse with the field held at
// the count between them, and at the end of each lock-step window, where the
// sensor sees it (as the PIL board does).
class Actuation {
 public:
  Actuation(const RobotSpec& spec, const MilOptions& options, Plant& plant, Mpu6050& imu, double plant_offset_s,
            double sensor_offset_s)
      : plant_(plant), imu_(imu), plant_offset_s_(plant_offset_s), sensor_offset_s_(sensor_offset_s) {
    if (!options.stepper_pulses || !is_stepper(spec)) return;
    const StepTimer timer = StepTimer::from_spec(spec);
    pulses_.emplace(std::array<StepPulseTrain, 2>{StepPulseTrain(timer, plant.commanded_microsteps(0)),
                                                  StepPulseTrain(timer, plant.commanded_microsteps(1))});
    windows_ = std::max(1L, static_cast<long>(std::ceil(spec.mcu.control_period_s() / options.pulse_lockstep_s - 1e-9)));
  }

  void advance(double from_s, double to_s, const ControllerOutputs& applied, double push_N_s) {
    PlantInputs inputs = actuator_inputs(applied);
    if (!pulses_) {
      if (push_N_s != 0) plant_.push_next_interval(push_N_s);
      plant_.step_to(to_s - plant_offset_s_, inputs);
      sense(to_s);
      return;
    }
    auto& trains = *pulses_;
    for (int w = 0; w < 2; ++w) trains[w].command(from_s, inputs.step_rate_hz[w]);
    std::array<long, 2> counts{trains[0].position_at(from_s), trains[1].position_at(from_s)};
    double t = from_s;
    // The push is spread over the interval, in proportion to each plant step.
    auto hold_to = [&](double until_s) {
      if (!(until_s > t)) return;
      if (push_N_s != 0) plant_.push_next_interval(push_N_s * (until_s - t) / (to_s - from_s));
      PlantInputs held;
      held.microstep_hold = counts;
      plant_.step_to(until_s - plant_offset_s_, held);
      t = until_s;
    };
    for (long j = 1; j <= windows_; ++j) {
      // Window ends as fractions of the interval, so they land on its end exactly.
      const double window_end = j == windows_ ? to_s : from_s + (to_s - from_s) * static_cast<double>(j) / windows_;
      for (;;) {
        const double pulse = std::min(trains[0].next_pulse_s(), trains[1].next_pulse_s());
        if (pulse > window_end) break;
        hold_to(pulse);
        counts = {trains[0].position_at(pulse), trains[1].position_at(pulse)};
      }
      hold_to(window_end);
      // A pulse on the window's end moves the count the controller reads there.
      if (counts[0] != plant_.commanded_microsteps(0) || counts[1] != plant_.commanded_microsteps(1))
        plant_.jump_microsteps_to(counts);
      sense(window_end);
    }
  }

 private:
  void sense(double t) { imu_.advance_to(sensor_offset_s_ + t, plant_.imu_kinematics()); }

  Plant& plant_;
  Mpu6050& imu_;
  double plant_offset_s_, sensor_offset_s_;
  std::optional<std::array<StepPulseTrain, 2>> pulses_;
  long windows_ = 1;
};

// The electromagnetic torque on each wheel and what the motor could give at that speed.
void record_torques(const Plant& plant, const RobotSpec& spec, const ControllerOutputs& applied, MilSample& s) {
  for (int w = 0; w < 2; ++w) {
    const double speed = plant.wheel_rate_rad_s(w);
    if (is_stepper(spec)) {
      const StepperLaw law = StepperLaw::from_spec(spec.actuator);
      s.motor_torque_N_m[w] = law.torque_N_m(plant.wheel_angle_rad(w), plant.commanded_angle_rad(w), speed, false);
      s.available_torque_N_m[w] = law.pull_out_torque_N_m(speed);
    } else {
      const DcMotorLaw law = DcMotorLaw::from_spec(spec.actuator);
      const double duty = applied.motors_enabled ? (w == 0 ? applied.duty_left : applied.duty_right) : 0.0;
      s.motor_torque_N_m[w] = law.torque_N_m(duty, speed, false);
      s.available_torque_N_m[w] = law.available_torque_N_m(s.motor_torque_N_m[w], speed);
    }
  }
}

MilSample observe(const Plant& plant, const RobotSpec& spec, const ControllerOutputs& applied) {
  MilSample s;
  s.time_s = plant.time_s();
  s.tilt_rad = plant.tilt_rad();
  s.tilt_rate_rad_s = plant.tilt_rate_rad_s();
  for (int w = 0; w < 2; ++w) {
    s.wheel_rad[w] = plant.wheel_angle_rad(w);
    s.wheel_rate_rad_s[w] = plant.wheel_rate_rad_s(w);
    if (is_stepper(spec)) {
      s.commanded_microsteps[w] = plant.commanded_angle_rad(w) / plant.microstep_angle_rad();
      s.actual_microsteps[w] = plant.actual_microsteps(w);
    }
  }
  const double wheel_rate = 0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]);
  s.ground_speed_m_s = spec.wheels.radius_m() * (wheel_rate + s.tilt_rate_rad_s);
  if (applied.motors_enabled) {
    s.step_rate_hz = {applied.step_rate_left_hz, applied.step_rate_right_hz};
    s.duty = {applied.duty_left, applied.duty_right};
  }
  record_torques(plant, spec, applied, s);
  return s;
}

}  // namespace

ImuKinematics held_still_kinematics(double tilt_rad) {
  ImuKinematics k;
  k.specific_force_m_s2 = {-standard_gravity_m_s2 * std::sin(tilt_rad), 0.0, standard_gravity_m_s2 * std::cos(tilt_rad)};
  k.angular_rate_rad_s = {0, 0, 0};
  return k;
}

namespace {

// Calibration: held still, one gyro reading per control period; the mean pitch-rate reading.
double calibrate_gyro(Mpu6050& imu, const ImuKinematics& held, long steps, double T) {
  double gyro_sum = 0;
  for (long i = 1; i <= steps; ++i) {
    imu.advance_to(i * T, held);
    gyro_sum += imu.latest_sample().gyro_counts[1];
  }
  return gyro_sum / steps;
}

// What a scenario does to the robot at its step k (0 at its start): the
// ground station's speed command, resent every command interval, and the push,
// spread over kPushDuration_s.
class ScenarioScript {
 public:
  ScenarioScript(const Scenario& sc, const MilOptions& options, double T)
      : sc_(sc),
        command_every_(std::max(1L, std::lround(options.command_interval_s / T))),
        speed_command_mm_s_(static_cast<int16_t>(std::lround(sc.speed_step_m_s * 1000))),
        push_(sc, T) {}

  void command(long k, MilSample& s) const {
    if (sc_.speed_step_m_s == 0 || k < 0) return;
    s.inputs.command_received = k % command_every_ == 0;
    s.inputs.speed_command_mm_s = speed_command_mm_s_;
    s.speed_command_m_s = sc_.speed_step_m_s;
  }

  double push_N_s(long k) const { return push_.impulse_N_s(k); }

 private:
  const Scenario& sc_;
  long command_every_;
  int16_t speed_command_mm_s_;
  PushSchedule push_;
};

}  // namespace

MilRun run_mil(const RobotSpec& spec, const Scenario& scenario,
               LoopController& controller, const MilOptions& options, const std::string& corner) {
  const double T = spec.mcu.control_period_s();
  const bool stepper = is_stepper(spec);
  MilRun run;
  run.scenario = scenario.name;
  run.corner = corner;
  run.period_s = T;

  Plant plant(spec, stepper && options.stepper_pulses ? pulse_driven(options.plant) : options.plant);
  PlantPoint start;
  start.tilt_rad = scenario.initial_tilt_rad;
  plant.reset(start);
  Mpu6050 imu = Mpu6050::configured_from_spec(spec.imu, options.sensor_seed);

  const ImuKinematics held = held_still_kinematics(scenario.initial_tilt_rad);
  const long calibration_steps = std::max(1L, std::lround(options.calibration_s / T));
  run.gyro_bias_lsb = calibrate_gyro(imu, held, calibration_steps, T);
  const double sensor_offset_s = calibration_steps * T;  // the chip's clock ran during calibration
  controller.reset(run.gyro_bias_lsb);

  const double duration = options.duration_s > 0 ? options.duration_s : scenario.duration_s;
  const long steps = std::lround(duration / T);
  const ScenarioScript script(scenario, options, T);

  ControllerOutputs applied;  // computed one period ago; zero before the first output
  const long trim_steps = scenario.starts_balanced() ? std::lround(options.trim_s / T) : 0;
  // A robot started from a tilt is held by hand until its motors come on,
  // with the first output at t = T, as PIL's hand lets go at driver enable:
  // over [0, T) the plant rests and its clock starts at T.
  const bool held_first_period = !scenario.starts_balanced();
  const double plant_offset_s = held_first_period ? T : 0;
  Actuation actuation(spec, options, plant, imu, plant_offset_s, sensor_offset_s);
  run.samples.reserve(steps);
  for (long i = 0; i < trim_steps + steps; ++i) {
    const long k = i - trim_steps;  // the scenario's own step count: 0 at its start
    MilSample s = observe(plant, spec, applied);
    s.time_s = k * T;
    s.inputs = read_inputs(imu, plant, stepper);
    script.command(k, s);
    s.outputs = controller.step(s.inputs);
    // Instants as i * T, never accumulated, so they do not drift.
    if (held_first_period && i == 0) {
      imu.advance_to(sensor_offset_s + T, held);
    } else {
      actuation.advance(i * T, (i + 1) * T, applied, script.push_N_s(k));
    }
    applied = s.outputs;
    if (k >= 0) run.samples.push_back(s);
    if (plant.fallen() && !run.metrics.fell) {
      run.metrics.fell = true;
      run.metrics.fell_at_s = (k + 1) * T;  // the plant's time, from the scenario's start
    }
    if (plant.fallen() && options.stop_when_fallen) break;
  }
  run.metrics = finished_metrics(run, scenario, spec);
  return run;
}

MilMetrics finished_metrics(const MilRun& run, const Scenario& scenario, const RobotSpec& spec) {
  MilMetrics metrics = compute_metrics(run.samples, run.period_s, scenario, spec);
  metrics.fell = run.metrics.fell;
  metrics.fell_at_s = run.metrics.fell_at_s;
  return metrics;
}

MilMetrics compute_metrics(const std::vector<MilSample>& samples, double T, const Scenario& sc, const RobotSpec& spec) {
  MilMetrics m;
  const auto& req = spec.requirements;
  const bool stepper = is_stepper(spec);
  const int microsteps = stepper ? spec.actuator.stepper_driver.microsteps : 1;
  const double encoder_counts_per_rad = stepper ? 0.0 : spec.actuator.dc_motor.encoder_counts_per_wheel_rev() / (2 * pi);
  long last_outside = -1;
  double opposite = 0, speed_over = 0;
  const double tilt_sign = sc.initial_tilt_rad > 0 ? 1 : -1;
  const double speed_sign = sc.speed_step_m_s > 0 ? 1 : -1;
  for (size_t k = 0; k < samples.size(); ++k) {
    const MilSample& s = samples[k];
    const double speed_error = s.ground_speed_m_s - sc.speed_step_m_s;
    if (std::fabs(s.tilt_rad) > req.settling_band_rad || std::fabs(speed_error) > req.settling_band_speed_m_s)
      last_outside = static_cast<long>(k);
    m.peak_tilt_rad = std::max(m.peak_tilt_rad, std::fabs(s.tilt_rad));
    if (sc.initial_tilt_rad != 0) opposite = std::max(opposite, -s.tilt_rad * tilt_sign);
    if (sc.speed_step_m_s != 0) speed_over = std::max(speed_over, speed_error * speed_sign);
    for (int w = 0; w < 2; ++w) {
      const double rate = stepper ? std::fabs(s.step_rate_hz[w]) : std::fabs(s.wheel_rate_rad_s[w]) * encoder_counts_per_rad;
      m.peak_step_rate_hz = std::max(m.peak_step_rate_hz, rate);
      if (s.available_torque_N_m[w] > 0)
        m.peak_torque_fraction =
            std::max(m.peak_torque_fraction, std::fabs(s.motor_torque_N_m[w]) / s.available_torque_N_m[w]);
      if (!stepper) continue;
      // Past two full steps the rotor is pulled to the next equilibrium, four
      // full steps (one rotor tooth) away: count the teeth it slipped.
      const double error = std::fabs(s.commanded_microsteps[w] - s.actual_microsteps[w]);
      m.max_step_error_microsteps = std::max(m.max_step_error_microsteps, error);
      const int slipped = 4 * static_cast<int>(std::floor((error + 2.0 * microsteps) / (4.0 * microsteps)));
      m.lost_full_steps = std::max(m.lost_full_steps, slipped);
    }
  }
  m.settled = !samples.empty() && last_outside < static_cast<long>(samples.size()) - 1;
  m.settling_time_s = (last_outside + 1) * T;
  if (sc.initial_tilt_rad != 0) m.overshoot_fraction = opposite / std::fabs(sc.initial_tilt_rad);
  else if (sc.speed_step_m_s != 0) m.overshoot_fraction = speed_over / std::fabs(sc.speed_step_m_s);
  return m;
}

std::string mil_csv(const MilRun& run) {
  std::string out =
      "time_s,tilt_rad,tilt_rate_rad_s,ground_speed_m_s,speed_command_m_s,"
      "wheel_left_rad,wheel_right_rad,wheel_rate_left_rad_s,wheel_rate_right_rad_s,"
      "commanded_left_microsteps,commanded_right_microsteps,actual_left_microsteps,actual_right_microsteps,"
      "step_rate_left_hz,step_rate_right_hz,duty_left,duty_right,"
      "torque_left_N_m,torque_right_N_m,available_torque_left_N_m,available_torque_right_N_m,"
      "accel_x_lsb,accel_z_lsb,gyro_y_lsb,wheel_counts_left,wheel_counts_right,"
      "speed_command_mm_s,turn_command_dps,command_received,"
      "out_step_rate_left_hz,out_step_rate_right_hz,out_duty_left,out_duty_right,out_motors_enabled,"
      "estimated_tilt_rad,tilt_setpoint_rad\n";
  auto g = [](double v) { return fmt::format("{:.9g}", v == 0 ? 0.0 : v); };  // no "-0"
  for (const MilSample& s : run.samples) {
    const ControllerInputs& i = s.inputs;
    const ControllerOutputs& o = s.outputs;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},", g(s.time_s), g(s.tilt_rad),
                       g(s.tilt_rate_rad_s), g(s.ground_speed_m_s), g(s.speed_command_m_s), g(s.wheel_rad[0]),
                       g(s.wheel_rad[1]), g(s.wheel_rate_rad_s[0]), g(s.wheel_rate_rad_s[1]),
                       g(s.commanded_microsteps[0]), g(s.commanded_microsteps[1]), g(s.actual_microsteps[0]),
                       g(s.actual_microsteps[1]), g(s.step_rate_hz[0]), g(s.step_rate_hz[1]), g(s.duty[0]),
                       g(s.duty[1]), g(s.motor_torque_N_m[0]), g(s.motor_torque_N_m[1]),
                       g(s.available_torque_N_m[0]), g(s.available_torque_N_m[1]));
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i.accel_x, i.accel_z, i.gyro_y,
                       i.wheel_counts_left, i.wheel_counts_right, i.speed_command_mm_s, i.turn_command_dps,
                       i.command_received ? 1 : 0, g(o.step_rate_left_hz), g(o.step_rate_right_hz), g(o.duty_left),
                       g(o.duty_right), o.motors_enabled ? 1 : 0, g(o.tilt_rad), g(o.tilt_setpoint_rad));
  }
  return out;
}

}  // namespace upright::verify
