#include "upright/lqr_reference.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "upright/actuator_laws.hpp"
#include "upright/lqr.hpp"
#include "upright/plant.hpp"
#include "upright/scenarios.hpp"

namespace upright::references {

namespace {

bool is_stepper(const LqrPlantModel& p) { return p.actuator == ActuatorType::stepper; }

// The linear model's state read off the plant (entries the model lacks stay out).
Eigen::VectorXd plant_state(const Plant& plant, const LinearModel& lm) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lm.states.size());
  auto set = [&](const char* name, double value) {
    if (const int i = lm.state_index(name); i >= 0) x[i] = value;
  };
  set("tilt_rad", plant.tilt_rad());
  set("tilt_rate_rad_s", plant.tilt_rate_rad_s());
  set("wheel_left_rad", plant.wheel_angle_rad(0));
  set("wheel_right_rad", plant.wheel_angle_rad(1));
  set("wheel_rate_left_rad_s", plant.wheel_rate_rad_s(0));
  set("wheel_rate_right_rad_s", plant.wheel_rate_rad_s(1));
  set("command_left_rad", plant.commanded_angle_rad(0));
  set("command_right_rad", plant.commanded_angle_rad(1));
  return x;
}

// Driving straight at 1 m/s on level floor: the wheel (and rotor command)
// angles ramp at 1/r; the tilt, the rotor's lag and the input take the
// values that hold that speed against friction: A x + B u = drift, solved
// for the free entries (minimum norm: the ramps' offsets are arbitrary).
void solve_drift(LqrPlantModel& p) {
  const LinearModel& lm = p.model;
  const int n = static_cast<int>(lm.states.size());
  const double omega = 1.0 / p.spec.wheels.radius_m();
  p.drift_rate = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd fixed = Eigen::VectorXd::Zero(n);
  std::vector<int> free;
  for (int i = 0; i < n; ++i) {
    const std::string& s = lm.states[i];
    if (s.rfind("wheel_rate", 0) == 0) fixed[i] = omega;
    else if (s == "tilt_rate_rad_s") fixed[i] = 0;
    else free.push_back(i);
    if (s.rfind("wheel_left", 0) == 0 || s.rfind("wheel_right", 0) == 0 || s.rfind("command", 0) == 0)
      p.drift_rate[i] = omega;
  }
  const int nf = static_cast<int>(free.size());
  Eigen::MatrixXd M(n, nf + 2);
  for (int j = 0; j < nf; ++j) M.col(j) = lm.A.col(free[j]);
  M.rightCols(2) = lm.B;
  const Eigen::VectorXd rhs = p.drift_rate - lm.A * fixed;
  const Eigen::VectorXd solution = M.completeOrthogonalDecomposition().solve(rhs);
  p.drift_offset = fixed;
  for (int j = 0; j < nf; ++j) p.drift_offset[free[j]] = solution[j];
  p.drift_input = solution.tail(2);
}

struct StateRows {
  int tilt, tilt_rate, wheel[2], rate[2], command[2];
  explicit StateRows(const LinearModel& lm)
      : tilt(lm.state_index("tilt_rad")), tilt_rate(lm.state_index("tilt_rate_rad_s")),
        wheel{lm.state_index("wheel_left_rad"), lm.state_index("wheel_right_rad")},
        rate{lm.state_index("wheel_rate_left_rad_s"), lm.state_index("wheel_rate_right_rad_s")},
        command{lm.state_index("command_left_rad"), lm.state_index("command_right_rad")} {}
};

// What the MIL runner records at a control instant, from the state vector
// (the plant's, or the linear model's) and the input held over the period.
struct MotorLaws {
  StepperLaw stepper;
  DcMotorLaw dc;
  explicit MotorLaws(const RobotSpec& spec) {
    if (spec.actuator.type == ActuatorType::stepper) stepper = StepperLaw::from_spec(spec.actuator);
    else dc = DcMotorLaw::from_spec(spec.actuator);
  }
};

verify::MilSample sample_of(const LqrPlantModel& p, const RobotSpec& plant_spec, const MotorLaws& laws,
                            const StateRows& rows, const Eigen::VectorXd& x, const Eigen::Vector2d& u, double time_s,
                            double command_m_s) {
  verify::MilSample s;
  s.time_s = time_s;
  s.tilt_rad = x[rows.tilt];
  s.tilt_rate_rad_s = x[rows.tilt_rate];
  s.speed_command_m_s = command_m_s;
  for (int w = 0; w < 2; ++w) {
    s.wheel_rad[w] = x[rows.wheel[w]];
    s.wheel_rate_rad_s[w] = x[rows.rate[w]];
  }
  s.ground_speed_m_s =
      plant_spec.wheels.radius_m() * (0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]) + s.tilt_rate_rad_s);
  for (int w = 0; w < 2; ++w) {
    const double speed = s.wheel_rate_rad_s[w];
    if (is_stepper(p)) {
      const StepperLaw& law = laws.stepper;
      const double command = x[rows.command[w]];
      s.commanded_microsteps[w] = command / p.microstep_angle_rad;
      s.actual_microsteps[w] = s.wheel_rad[w] / p.microstep_angle_rad;
      s.step_rate_hz[w] = u[w] / p.microstep_angle_rad;
      s.motor_torque_N_m[w] = law.torque_N_m(s.wheel_rad[w], command, speed, false);
      s.available_torque_N_m[w] = law.pull_out_torque_N_m(speed);
    } else {
      const DcMotorLaw& law = laws.dc;
      s.duty[w] = u[w];
      s.motor_torque_N_m[w] = law.torque_N_m(u[w], speed, false);
      s.available_torque_N_m[w] = std::fabs(law.torque_N_m(s.motor_torque_N_m[w] < 0 ? -1.0 : 1.0, speed, false));
    }
  }
  return s;
}

PlantInputs actuator_inputs(const LqrPlantModel& p, const Eigen::Vector2d& u) {
  PlantInputs in;
  for (int w = 0; w < 2; ++w) {
    if (is_stepper(p)) in.step_rate_hz[w] = u[w] / p.microstep_angle_rad;
    else in.duty[w] = u[w];
  }
  return in;
}

}  // namespace

LqrPlantModel make_lqr_plant_model(const RobotSpec& spec) {
  LqrPlantModel p;
  p.spec = spec;
  p.actuator = spec.actuator.type;
  p.period_s = spec.mcu.control_period_s();
  p.model = linearize(spec, LinearInput::actuator);
  const DiscreteModel d = discretize_zoh(p.model.A, p.model.B, p.period_s);
  p.Ad = d.A;
  p.Bd = d.B;
  p.push_response = push_response(spec, p.period_s, [&p](const Plant& plant) { return plant_state(plant, p.model); });
  solve_drift(p);
  if (is_stepper(p)) {
    const auto& st = spec.actuator.stepper;
    p.microstep_angle_rad = 2 * pi / (st.full_steps_per_rev * spec.actuator.stepper_driver.microsteps);
    p.accel_limit_rad_s2 = spec.controller.limits.max_wheel_accel_rad_s2;
    p.input_limit = spec.actuator.stepper_driver.max_step_rate_hz * p.microstep_angle_rad;
  } else {
    p.accel_limit_rad_s2 = spec.controller.limits.max_wheel_accel_rad_s2;
    p.input_limit = 1.0;
  }
  return p;
}

LqrDesign design_lqr(const LqrPlantModel& p, const LqrReferenceWeights& w) {
  const int n = p.states(), nz = n + 2;
  const double T = p.period_s;
  DiscreteModel aug;
  aug.period_s = T;
  aug.A = Eigen::MatrixXd::Zero(nz, nz);
  aug.B = Eigen::MatrixXd::Zero(nz, 2);
  aug.A.topLeftCorner(n, n) = p.Ad;
  aug.A.topRightCorner(n, 2) = p.Bd;
  if (is_stepper(p)) {
    aug.A.bottomRightCorner(2, 2).setIdentity();
    aug.B.bottomRows(2) = T * Eigen::Matrix2d::Identity();
  } else {
    aug.B.bottomRows(2).setIdentity();
  }

  Eigen::VectorXd inverse_deviation = Eigen::VectorXd::Zero(nz);
  for (int i = 0; i < n; ++i) {
    const std::string& s = p.model.states[i];
    if (s == "tilt_rad") inverse_deviation[i] = 1 / w.tilt_rad;
    else if (s == "tilt_rate_rad_s") inverse_deviation[i] = 1 / w.tilt_rate_rad_s;
    else if (s.rfind("wheel_rate", 0) == 0) inverse_deviation[i] = 1 / w.wheel_rate_rad_s;
    else if (s.rfind("wheel", 0) == 0) inverse_deviation[i] = 1 / w.wheel_rad;
  }
  if (w.applied_input > 0) inverse_deviation.tail(2).setConstant(1 / w.applied_input);
  Eigen::MatrixXd Q = inverse_deviation.cwiseAbs2().asDiagonal();
  // The magnetic spring is linear only near its equilibrium: keep the
  // rotor's lag behind its command small (a quarter tooth off, it slips).
  const StateRows rows(p.model);
  for (int wheel = 0; wheel < 2 && is_stepper(p); ++wheel) {
    Eigen::VectorXd lag = Eigen::VectorXd::Zero(nz);
    lag[rows.wheel[wheel]] = 1;
    lag[rows.command[wheel]] = -1;
    Q += lag * lag.transpose() / (w.deflection_rad * w.deflection_rad);
  }
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(2, 2) / (w.input * w.input);

  LqrDesign design;
  design.weights = w;
  design.K = dlqr(aug, Q, R);
  const Eigen::MatrixXd closed = aug.A - aug.B * design.K;
  design.spectral_radius = closed.eigenvalues().cwiseAbs().maxCoeff();
  return design;
}

LqrLoop::LqrLoop(const LqrPlantModel& plant, const LqrDesign& design, double speed_m_s)
    : plant_(plant), design_(design), speed_m_s_(speed_m_s) {}

Eigen::Vector2d LqrLoop::step(const Eigen::VectorXd& x, long k) {
  const int n = plant_.states();
  const double T = plant_.period_s;
  Eigen::VectorXd error(n + 2);
  const Eigen::Vector2d u_ref = speed_m_s_ * plant_.drift_input;
  error.head(n) = x - speed_m_s_ * (plant_.drift_offset + (k * T) * plant_.drift_rate);
  error.tail(2) = u_ - u_ref;
  const Eigen::Vector2d feedback = -design_.K * error;
  Eigen::Vector2d next;
  last_accel_ = 0;
  for (int w = 0; w < 2; ++w) {
    if (is_stepper(plant_)) {
      const double accel = std::clamp(feedback[w], -plant_.accel_limit_rad_s2, plant_.accel_limit_rad_s2);
      next[w] = std::clamp(u_[w] + T * accel, -plant_.input_limit, plant_.input_limit);
      last_accel_ = std::max(last_accel_, std::fabs(next[w] - u_[w]) / T);
    } else {
      next[w] = std::clamp(u_ref[w] + feedback[w], -plant_.input_limit, plant_.input_limit);
    }
  }
  u_ = next;
  return next;
}

namespace {

// What run_lqr steps: the nonlinear Simbody plant, or the linear model's
// discrete step with the push's way into it.
class LqrRunPlant {
 public:
  LqrRunPlant(const LqrPlantModel& p, const RobotSpec& spec, const Scenario& sc, LqrPlantKind kind)
      : p_(p), rows_(p.model), x_(Eigen::VectorXd::Zero(p.states())) {
    if (kind == LqrPlantKind::nonlinear) {
      plant_ = std::make_unique<Plant>(spec);
      PlantPoint start;
      start.tilt_rad = sc.initial_tilt_rad;
      plant_->reset(start);
      x_ = plant_state(*plant_, p.model);
    } else {
      x_[rows_.tilt] = sc.initial_tilt_rad;
    }
  }

  const Eigen::VectorXd& state() const { return x_; }

  // Holds `held` over step k with the push's impulse; true once the robot has fallen.
  bool advance(long k, const Eigen::Vector2d& held, double push_N_s) {
    if (plant_) {
      if (push_N_s != 0) plant_->push_next_interval(push_N_s);
      plant_->step_to((k + 1) * p_.period_s, actuator_inputs(p_, held));
      x_ = plant_state(*plant_, p_.model);
      return plant_->fallen();
    }
    x_ = p_.Ad * x_ + p_.Bd * held + push_N_s * p_.push_response;
    return std::fabs(x_[rows_.tilt]) >= PlantOptions{}.fallen_angle_rad || !x_.allFinite();
  }

 private:
  const LqrPlantModel& p_;
  const StateRows rows_;
  std::unique_ptr<Plant> plant_;
  Eigen::VectorXd x_;
};

// The largest wheel acceleration of a run: the stepper's commanded one from
// the loop, the DC motor's from successive wheel rates.
class PeakWheelAcceleration {
 public:
  explicit PeakWheelAcceleration(const LqrPlantModel& p) : p_(p), rows_(p.model) {}

  void observe(long k, const Eigen::VectorXd& x, const LqrLoop& loop) {
    if (p_.actuator == ActuatorType::stepper) {
      peak_ = std::max(peak_, loop.last_accel_rad_s2());
      return;
    }
    for (int w = 0; w < 2; ++w) {
      const double rate = x[rows_.rate[w]];
      if (k > 0) peak_ = std::max(peak_, std::fabs(rate - previous_rate_[w]) / p_.period_s);
      previous_rate_[w] = rate;
    }
  }

  double rad_s2() const { return peak_; }

 private:
  const LqrPlantModel& p_;
  const StateRows rows_;
  double previous_rate_[2] = {0, 0};
  double peak_ = 0;
};

}  // namespace

LqrRun run_lqr(const LqrPlantModel& p, const LqrDesign& design, const Scenario& sc, LqrPlantKind kind,
               const RobotSpec* plant_spec) {
  const RobotSpec& spec = plant_spec ? *plant_spec : p.spec;
  const double T = p.period_s;
  const StateRows rows(p.model);
  const MotorLaws laws(spec);
  LqrRun out;
  out.run.scenario = sc.name;
  out.run.period_s = T;
  const long steps = std::lround(sc.duration_s / T);
  const PushSchedule push(sc, T);

  LqrRunPlant plant(p, spec, sc, kind);
  LqrLoop loop(p, design, sc.speed_step_m_s);
  PeakWheelAcceleration peak_accel(p);
  out.run.samples.reserve(steps);
  for (long k = 0; k < steps; ++k) {
    const Eigen::Vector2d held = loop.applied();
    out.run.samples.push_back(sample_of(p, spec, laws, rows, plant.state(), held, k * T, sc.speed_step_m_s));
    loop.step(plant.state(), k);
    peak_accel.observe(k, plant.state(), loop);
    if (plant.advance(k, held, push.impulse_N_s(k))) {
      out.run.metrics.fell = true;
      out.run.metrics.fell_at_s = (k + 1) * T;
      break;
    }
  }
  out.peak_wheel_accel_rad_s2 = peak_accel.rad_s2();
  out.run.metrics = verify::finished_metrics(out.run, sc, spec);
  return out;
}

namespace {

double step_rate_limit(const RobotSpec& spec) {
  if (spec.actuator.type == ActuatorType::stepper) return spec.actuator.stepper_driver.max_step_rate_hz;
  const auto& m = spec.actuator.dc_motor;
  return spec.actuator.dc_driver.supply_V / m.torque_constant_N_m_per_A / m.gear_ratio *
         m.encoder_counts_per_wheel_rev() / (2 * pi);
}

}  // namespace

bool within_limits(const LqrRun& r, const RobotSpec& spec, double torque_margin) {
  const verify::MilMetrics& m = r.run.metrics;
  const double accel_limit = spec.controller.limits.max_wheel_accel_rad_s2;
  return !m.fell && m.settled && m.lost_full_steps == 0 && m.peak_torque_fraction < torque_margin &&
         m.peak_step_rate_hz <= step_rate_limit(spec) && r.peak_wheel_accel_rad_s2 <= accel_limit * (1 + 1e-9);
}

std::string limits_text(const LqrRun& r, const RobotSpec& spec) {
  const verify::MilMetrics& m = r.run.metrics;
  return fmt::format("settling {}{:.3f} s, peak rate {:.0f}/{:.0f}, torque {:.0f}% of available, accel {:.0f}/{:.0f} rad/s^2, "
                     "lost {}, {}",
                     m.settled ? "" : ">", m.settling_time_s, m.peak_step_rate_hz, step_rate_limit(spec),
                     100 * m.peak_torque_fraction, r.peak_wheel_accel_rad_s2,
                     spec.controller.limits.max_wheel_accel_rad_s2, m.lost_full_steps,
                     m.fell ? fmt::format("fell at {:.2f} s", m.fell_at_s) : "no fall");
}

}  // namespace upright::references
