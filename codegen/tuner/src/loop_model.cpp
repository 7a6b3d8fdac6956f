#include "upright/loop_model.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>

#include "upright/linearize.hpp"
#include "upright/mpu6050.hpp"
#include "upright/plant.hpp"

namespace upright {

namespace {

Eigen::RowVectorXd unit_row(int n, int i) {
  Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
  if (i >= 0) r[i] = 1;
  return r;
}

// Zero-order hold: exp([[A, B], [0, 0]] T) = [[Ad, Bd], [0, I]].
void discretise(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T, Eigen::MatrixXd& Ad,
                Eigen::MatrixXd& Bd) {
  const int n = A.rows(), m = B.cols();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * T;
  M.topRightCorner(n, m) = B * T;
  const Eigen::MatrixXd E = M.exp();
  Ad = E.topLeftCorner(n, n);
  Bd = E.topRightCorner(n, m);
}

// The forward sub-model's state of a plant: the wheels' mean.
Eigen::VectorXd forward_state(const Plant& plant, const LinearModel& lm) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lm.states.size());
  auto set = [&](const char* name, double v) {
    if (int i = lm.state_index(name); i >= 0) x[i] = v;
  };
  set("tilt_rad", plant.tilt_rad());
  set("tilt_rate_rad_s", plant.tilt_rate_rad_s());
  set("wheel_rad", 0.5 * (plant.wheel_angle_rad(0) + plant.wheel_angle_rad(1)));
  set("wheel_rate_rad_s", 0.5 * (plant.wheel_rate_rad_s(0) + plant.wheel_rate_rad_s(1)));
  return x;
}

// Controller state layout; the dc cascade appends its motor-speed loop.
enum Z { z_tilt, z_rate, z_speed_integral, z_angle_integral, z_wheel, z_wheel_speed,
         z_motor_integral, z_motor_error, z_duty, z_count };

int controller_states(ControllerStructure s) {
  return s == ControllerStructure::cascade_with_motor_speed_pid ? z_count : z_wheel_speed;
}

// One step of the cascade (upright/cascade.hpp) on the loop model's
// controller state z: zp before the step, z after it. The measurements are
// the accelerometer tilt, the gyro rate and the wheel travel over the last
// period; the stepper's speed loop sees the wheel speed it commanded last.
// Returns the tilt set-point.
template <cascade::Limits limits>
double cascade_step(const cascade::Coefficients<double>& k, bool dc, const double* zp, double m_tilt,
                    double m_rate, double m_travel, double speed_command_m_s, double* z) {
  cascade::State<double> s{zp[z_tilt], zp[z_rate], zp[z_speed_integral], zp[z_angle_integral], zp[z_wheel]};
  cascade::estimate(k, s, m_rate, m_tilt);
  cascade::MotorState<double> motor;
  double wheel_rate = zp[z_wheel];
  if (dc) {
    motor = {zp[z_wheel_speed], zp[z_motor_integral], zp[z_motor_error]};
    cascade::measure_wheel(k, motor, m_travel * k.rate_hz);
    wheel_rate = motor.wheel_speed_rad_s;
  }
  const double setpoint = cascade::balance<limits>(k, s, speed_command_m_s, wheel_rate);
  z[z_tilt] = s.tilt_rad;
  z[z_rate] = s.tilt_rate_rad_s;
  z[z_speed_integral] = s.speed_integral_rad;
  z[z_angle_integral] = s.angle_integral_rad_s;
  z[z_wheel] = s.wheel_speed_rad_s;
  if (dc) {
    z[z_duty] = cascade::motor_pid<limits>(k, motor, s.wheel_speed_rad_s);
    z[z_wheel_speed] = motor.wheel_speed_rad_s;
    z[z_motor_integral] = motor.integral;
    z[z_motor_error] = motor.error_rad_s;
  }
  return setpoint;
}

struct StepOut {
  Eigen::VectorXd z;
  double setpoint = 0;
};

// One step of the cascade without its limits, from which the controller's
// matrices are read on unit vectors: the blocks of cascade_step in their
// order, but with the integral increments rounded as gain x error x T
// (cascade_step: (gain T) x error). Written as cascade_step<Limits::ignored>,
// the entries move in their last bit, and the tuned designs with them
// (dc-encoder-robot's filter time constant 0.607 -> 0.351 s), so the two
// stay apart until a change of the cascade re-tunes the committed designs.
StepOut linear_step(const ControllerDesign& d, const Eigen::VectorXd& zp, double m_tilt, double m_rate,
                    double m_travel, double r) {
  const auto& g = d.gains;
  const double T = d.period_s, alpha = d.filter_alpha(), beta = d.rate_lowpass_beta();
  const bool dc = d.structure == ControllerStructure::cascade_with_motor_speed_pid;
  StepOut o;
  Eigen::VectorXd& z = o.z;
  z = zp;
  z[z_tilt] = alpha * (zp[z_tilt] + m_rate * T) + (1 - alpha) * m_tilt;
  z[z_rate] = zp[z_rate] + beta * (m_rate - zp[z_rate]);
  // The stepper's wheel speed is its last command; the dc motor's is its
  // encoder speed, low-passed.
  double wheel_rate = zp[z_wheel];
  if (dc) {
    const double bw = d.wheel_speed_lowpass_beta();
    z[z_wheel_speed] = zp[z_wheel_speed] + bw * (m_travel / T - zp[z_wheel_speed]);
    wheel_rate = z[z_wheel_speed];
  }
  const double speed_error = r - (wheel_rate + z[z_rate]) * d.wheel_radius_m;
  z[z_speed_integral] = zp[z_speed_integral] + g.speed_ki * speed_error * T;
  o.setpoint = g.speed_kp * speed_error + z[z_speed_integral];
  const double error = z[z_tilt] - o.setpoint;
  z[z_angle_integral] = zp[z_angle_integral] + g.angle_ki * error * T;
  z[z_wheel] = g.angle_kp * error + z[z_angle_integral] + g.angle_kd * z[z_rate];
  if (dc) {
    const double motor_error = z[z_wheel] - z[z_wheel_speed];
    z[z_motor_integral] = zp[z_motor_integral] + g.motor_ki * motor_error * T;
    z[z_duty] = g.motor_kp * motor_error + z[z_motor_integral] + g.motor_kd * (motor_error - zp[z_motor_error]) / T;
    z[z_motor_error] = motor_error;
  }
  return o;
}

double settle_abs(double x) {
  const double eps = 0.1;
  return std::sqrt(x * x + eps * eps) - eps;
}


// The robot's position on the floor does not change its dynamics: A and C
// are invariant along the wheel angle (with the stepper's command moved
// alike). That direction is a pure integrator no feedback loop here touches,
// so it is removed: the stepper keeps the lag of its rotor behind the command
// (command - wheel), the dc motor the wheel travel over each period (what the
// encoder counts), and the spectral radius is that of the loop itself.
struct ReducedModel {
  Eigen::MatrixXd A, B, C, D;
  int tilt = 0, tilt_rate = 1, wheel_rate = 2, lag = -1;  // lag: stepper command - wheel
};

ReducedModel reduce_position(const LinearModel& lm, bool stepper) {
  const int n = lm.A.rows();
  const int wheel = lm.state_index("wheel_rad"), command = lm.state_index("command_rad");
  std::vector<int> kept;
  for (int i = 0; i < n; ++i)
    if (i != wheel && i != command) kept.push_back(i);
  const int nr = static_cast<int>(kept.size()) + (stepper ? 1 : 0);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(nr, n), E = Eigen::MatrixXd::Zero(n, nr);
  for (int j = 0; j < static_cast<int>(kept.size()); ++j) P(j, kept[j]) = 1, E(kept[j], j) = 1;
  ReducedModel r;
  if (stepper) {
    r.lag = nr - 1;
    P(r.lag, command) = 1;
    P(r.lag, wheel) = -1;
    E(command, r.lag) = 1;  // the wheel at zero, the command at the lag
  }
  r.A = P * lm.A * E;
  r.B = P * lm.B;
  r.C = lm.C * E;
  r.D = lm.D;
  auto index_of = [&](const char* name) {
    const int full = lm.state_index(name);
    return static_cast<int>(std::find(kept.begin(), kept.end(), full) - kept.begin());
  };
  r.tilt = index_of("tilt_rad");
  r.tilt_rate = index_of("tilt_rate_rad_s");
  r.wheel_rate = index_of("wheel_rate_rad_s");
  return r;
}

}  // namespace

namespace {

// The motor's torque on the wheel as a row on the loop plant's state, and
// what it gives at most. Stepper: the rotor's spring on its lag behind the
// field (lag: that row) less its damping; dc: the back-EMF's drag, the duty's
// term added per step, and the Coulomb friction as a share of full duty.
void add_motor_torque(LoopPlant& p, const RobotSpec& spec, const Eigen::RowVectorXd& lag) {
  if (spec.actuator.type == ActuatorType::stepper) {
    const auto& st = spec.actuator.stepper;
    const double holding = st.holding_torque_N_m *
                           std::min(1.0, spec.actuator.stepper_driver.current_limit_A / st.rated_current_A);
    p.torque = holding * st.rotor_teeth() * lag - st.damping_N_m_s_per_rad * p.wheel_rate;
    p.peak_torque_N_m = st.pull_out_curve.front().torque_N_m;
    return;
  }
  const auto& m = spec.actuator.dc_motor;
  const double k = m.gear_ratio * m.torque_constant_N_m_per_A;
  p.torque = -(k * k / m.winding_resistance_ohm) * p.wheel_rate;
  p.peak_torque_N_m = k * spec.actuator.dc_driver.supply_V / m.winding_resistance_ohm;
  p.coulomb_friction_duty = m.friction_torque_N_m / p.peak_torque_N_m;
}

// The controller's accelerometer tilt atan2(-a_x, a_z), linearised at the
// rest reading the accelerometer's zero-g bias gives: the bias is a tilt
// offset and, through a_z, a gain (the dc robot's +40 mg on z: 4 % less tilt
// per m/s^2, which MIL's speed step showed as 6 % more overshoot).
// accel_x: the row of the DLPF's accel_x on the loop plant's state.
void add_accelerometer_tilt(LoopPlant& p, const RobotSpec& spec, const Eigen::RowVectorXd& accel_x) {
  const auto& bias = spec.imu.accel_bias_m_s2;
  const double ax0 = bias[0], az0 = standard_gravity_m_s2 + bias[2];
  p.accel_tilt = accel_x * (-az0 / (ax0 * ax0 + az0 * az0));
  p.accel_tilt_bias_rad = std::atan2(-ax0, az0);
  p.accel_tilt_noise_rad =
      spec.imu.accel_noise_density_m_s2_per_sqrt_hz *
      std::sqrt(mpu6050::dlpf_design(mpu6050::Sensor::accel, spec.imu.dlpf_cfg).table_bandwidth_hz) / az0;
}

}  // namespace

LoopPlant make_loop_plant(const RobotSpec& spec, const std::string& corner_name) {
  const LinearModel lm = linearize(spec).forward_submodel();
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  const ReducedModel rm = reduce_position(lm, stepper);
  const int n = rm.A.rows();
  const int ax = lm.output_index("accel_x_m_s2"), gy = lm.output_index("gyro_y_rad_s");
  const double tau_a = std::max(2e-4, mpu6050::dlpf_design(mpu6050::Sensor::accel, spec.imu.dlpf_cfg).delay_s);
  const double tau_g = std::max(2e-4, mpu6050::dlpf_design(mpu6050::Sensor::gyro, spec.imu.dlpf_cfg).delay_s);
  // Augmented: [reduced plant; accel_x through its DLPF; gyro through its
  // DLPF; wheel travel since the last sample]. Each DLPF is a first-order lag
  // with the datasheet's delay.
  const int ia = n, ig = n + 1, it = n + 2, na = n + 3;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(na, na), B = Eigen::MatrixXd::Zero(na, 1);
  A.topLeftCorner(n, n) = rm.A;
  B.topRows(n) = rm.B;
  A.block(ia, 0, 1, n) = rm.C.row(ax) / tau_a;
  A(ia, ia) = -1 / tau_a;
  B(ia, 0) = rm.D(ax, 0) / tau_a;
  A.block(ig, 0, 1, n) = rm.C.row(gy) / tau_g;
  A(ig, ig) = -1 / tau_g;
  B(ig, 0) = rm.D(gy, 0) / tau_g;
  A(it, rm.wheel_rate) = 1;

  LoopPlant p;
  p.actuator = spec.actuator.type;
  p.period_s = spec.mcu.control_period_s();
  p.corner = corner_name;
  Eigen::MatrixXd Bd;
  discretise(A, B, p.period_s, p.Ad, Bd);
  p.Ad.col(it).setZero();  // the travel counter restarts at every sample
  p.Bd = Bd.col(0);
  p.tilt = unit_row(na, rm.tilt);
  p.tilt_rate = unit_row(na, rm.tilt_rate);
  p.wheel_travel = unit_row(na, it);
  p.wheel_rate = unit_row(na, rm.wheel_rate);
  p.gyro = unit_row(na, ig);
  p.wheel_radius_m = spec.wheels.radius_m();
  add_motor_torque(p, spec, stepper ? unit_row(na, rm.lag) : Eigen::RowVectorXd());
  add_accelerometer_tilt(p, spec, unit_row(na, ia));
  // A push changes only velocities over one period: map the full state to the reduced one.
  const Eigen::VectorXd full =
      push_response(spec, p.period_s, [&lm](const Plant& plant) { return forward_state(plant, lm); });
  p.push_response = Eigen::VectorXd::Zero(na);
  p.push_response[rm.tilt] = full[lm.state_index("tilt_rad")];
  p.push_response[rm.tilt_rate] = full[lm.state_index("tilt_rate_rad_s")];
  p.push_response[rm.wheel_rate] = full[lm.state_index("wheel_rate_rad_s")];
  if (stepper) p.push_response[rm.lag] = -full[lm.state_index("wheel_rad")];
  else p.push_response[it] = full[lm.state_index("wheel_rad")];
  return p;
}

ClosedLoop::ClosedLoop(const LoopPlant& plant, const ControllerDesign& design) : plant_(plant), design_(design) {
  nx_ = plant.Ad.rows();
  nz_ = controller_states(design.structure);
  dc_ = design.structure == ControllerStructure::cascade_with_motor_speed_pid;
  applied_index_ = dc_ ? z_duty : z_wheel;
  applied_ = unit_row(nz_, applied_index_);
  coefficients_ = cascade_coefficients(design);
  friction_per_duty_ = plant.wheel_rate.dot(plant.Bd);  // wheel speed gained per unit duty held a period
  read_controller_matrices();
  Eigen::MatrixXd Cm(3, nx_);
  Cm << plant.accel_tilt, plant.gyro, plant.wheel_travel;
  close_the_loop(Cm);
  read_output_rows(Cm);
  break_the_loop(Cm);
  // The scenario simulations step the plant on [x; applied output] and the
  // controller by cascade_step.
  plant_step_.resize(nx_, nx_ + 1);
  plant_step_ << plant.Ad, plant.Bd;
  if (nx_ + 1 <= kPlantPadded) {
    padded_plant_.setZero();
    padded_plant_.topLeftCorner(nx_, nx_ + 1) = plant_step_;
  }
}

// The controller's matrices, read off its linear step on unit vectors.
void ClosedLoop::read_controller_matrices() {
  Fz_ = Eigen::MatrixXd::Zero(nz_, nz_);
  Gz_ = Eigen::MatrixXd::Zero(nz_, 3);
  Hz_ = Eigen::VectorXd::Zero(nz_);
  setpoint_ = Eigen::RowVectorXd::Zero(nz_ + 4);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nz_);
  for (int j = 0; j < nz_; ++j) {
    const StepOut o = linear_step(design_, Eigen::VectorXd::Unit(nz_, j), 0, 0, 0, 0);
    Fz_.col(j) = o.z;
    setpoint_[j] = o.setpoint;
  }
  for (int j = 0; j < 4; ++j) {
    const double m[4] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0, j == 3 ? 1.0 : 0.0};
    const StepOut o = linear_step(design_, zero, m[0], m[1], m[2], m[3]);
    if (j < 3) Gz_.col(j) = o.z; else Hz_ = o.z;
    setpoint_[nz_ + j] = o.setpoint;
  }
}

// State [x_k; z_(k-1)]: the plant runs on the output computed a period ago.
// Cm: the controller's measurements (accelerometer tilt, gyro, wheel travel)
// as rows on the plant's state.
void ClosedLoop::close_the_loop(const Eigen::MatrixXd& Cm) {
  A_ = Eigen::MatrixXd::Zero(nx_ + nz_, nx_ + nz_);
  A_.topLeftCorner(nx_, nx_) = plant_.Ad;
  A_.topRightCorner(nx_, nz_) = plant_.Bd * applied_;
  A_.bottomLeftCorner(nz_, nx_) = Gz_ * Cm;
  A_.bottomRightCorner(nz_, nz_) = Fz_;
  B_ref_ = Eigen::VectorXd::Zero(nx_ + nz_);
  B_ref_.tail(nz_) = Hz_;
  B_noise_ = Eigen::MatrixXd::Zero(nx_ + nz_, 2);
  B_noise_.bottomRows(nz_) = Gz_.leftCols(2);
}

// Signals as rows on the closed-loop state: tilt, ground speed, wheel speed
// (commanded for the stepper, measured for the dc motor), tilt set-point
// (without its speed-command term), torque; and their nonzero entries.
void ClosedLoop::read_output_rows(const Eigen::MatrixXd& Cm) {
  const LoopPlant& plant = plant_;
  const int n = nx_ + nz_;
  outputs_ = Eigen::MatrixXd::Zero(5, n);
  outputs_.block(0, 0, 1, nx_) = plant.tilt;
  outputs_.block(1, 0, 1, nx_) = (plant.wheel_rate + plant.tilt_rate) * plant.wheel_radius_m;
  if (dc_) outputs_.block(2, 0, 1, nx_) = plant.wheel_rate;
  else outputs_.block(2, nx_, 1, nz_) = applied_;
  outputs_.block(3, 0, 1, nx_) = setpoint_.segment(nz_, 3) * Cm;
  outputs_.block(3, nx_, 1, nz_) = setpoint_.head(nz_);
  outputs_.block(4, 0, 1, nx_) = plant.torque;
  if (dc_) outputs_.block(4, nx_, 1, nz_) = plant.peak_torque_N_m * applied_;
  output_start_.assign(1, 0);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < n; ++j)
      if (outputs_(i, j) != 0) output_column_.push_back(j), output_.push_back(outputs_(i, j));
    output_start_.push_back(static_cast<int>(output_.size()));
  }
}

// Broken at the actuator input v: plant x+ = Ad x + Bd v; controller
// z = Fz z_prev + Gz Cm x; the computed output Su z reaches v a period later.
// Kept in Hessenberg form for loop_gain.
void ClosedLoop::break_the_loop(const Eigen::MatrixXd& Cm) {
  const int n = nx_ + nz_;
  open_A_ = Eigen::MatrixXd::Zero(n, n);
  open_A_.topLeftCorner(nx_, nx_) = plant_.Ad;
  open_A_.bottomLeftCorner(nz_, nx_) = Gz_ * Cm;
  open_A_.bottomRightCorner(nz_, nz_) = Fz_;
  open_B_ = Eigen::VectorXd::Zero(n);
  open_B_.head(nx_) = plant_.Bd;
  open_C_.resize(n);
  open_C_ << applied_ * Gz_ * Cm, applied_ * Fz_;
  const Eigen::HessenbergDecomposition<Eigen::MatrixXd> hessenberg(open_A_);
  open_H_ = hessenberg.matrixH();
  const Eigen::MatrixXd Q = hessenberg.matrixQ();
  open_QB_ = Q.transpose() * open_B_;
  open_CQ_ = open_C_ * Q;
}

std::vector<std::complex<double>> ClosedLoop::eigenvalues() const {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A_, false);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + A_.rows());
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return ev;
}

double ClosedLoop::spectral_radius() const {
  const auto ev = eigenvalues();
  return ev.empty() ? 0.0 : std::abs(ev.front());
}

Response ClosedLoop::simulate(const Scenario& scenario, double estimate_error_rad) const {
  return simulate(std::vector<SimulationCase>{{&scenario, estimate_error_rad}}).front();
}

std::vector<Response> ClosedLoop::simulate(const std::vector<SimulationCase>& cases) const {
  std::vector<Response> out(cases.size());
  const double T = plant_.period_s;
  for (size_t c = 0; c < cases.size(); ++c) {
    const int steps = static_cast<int>(std::lround(cases[c].scenario->duration_s / T));
    Response& r = out[c];
    for (auto* v : {&r.time_s, &r.tilt_rad, &r.ground_speed_m_s, &r.wheel_command_rad_s, &r.tilt_setpoint_rad,
                    &r.torque_N_m})
      v->reserve(steps);
  }
  run_cases(cases, [&out, T](int c, int k, const double* y) {
    Response& r = out[c];
    r.time_s.push_back(k * T);
    r.tilt_rad.push_back(y[0]);
    r.ground_speed_m_s.push_back(y[1]);
    r.wheel_command_rad_s.push_back(y[2]);
    r.tilt_setpoint_rad.push_back(y[3]);
    r.torque_N_m.push_back(y[4]);
  });
  return out;
}

std::vector<ResponseMetrics> ClosedLoop::simulate_metrics(const std::vector<SimulationCase>& cases,
                                                          const RobotSpec& spec) const {
  const double T = plant_.period_s;
  std::vector<ResponseAccumulator> accumulators;
  accumulators.reserve(cases.size());
  for (const SimulationCase& c : cases) accumulators.emplace_back(*c.scenario, spec, T);
  run_cases(cases, [&accumulators, T](int c, int k, const double* y) {
    accumulators[c].add(k * T, y[0], y[1], y[2], y[3], y[4]);
  });
  std::vector<ResponseMetrics> out;
  for (const ResponseAccumulator& a : accumulators) out.push_back(a.finish());
  return out;
}

// One case of run_cases: its length, push and command, and the encoder's
// count of the wheel's angle.
struct ClosedLoop::CaseRun {
  int steps = 0, push_step = -1;
  double speed_command = 0, bias = 0, setpoint_offset = 0;
  Eigen::VectorXd push;
  double wheel_angle = 0, last_counts = 0;  // encoder
};

// Released at rest at the initial tilt, the DLPF settled on it, the filter
// seeded from the accelerometer's reading of it (plus the error one noisy
// reading may have). From boot the filter reads the accelerometer's bias as
// tilt; a scenario that starts balanced starts trimmed, and by superposition
// the trim drops out (exactly so without the friction and the encoder's
// counts). x: the case's column of the closed-loop state; residual: the
// trim's, computed on first use.
ClosedLoop::CaseRun ClosedLoop::start_case(const SimulationCase& c, Eigen::Ref<Eigen::VectorXd> x,
                                           Eigen::VectorXd& residual) const {
  const double T = plant_.period_s;
  const int n = nx_ + nz_;
  const Scenario& sc = *c.scenario;
  CaseRun run;
  run.steps = static_cast<int>(std::lround(sc.duration_s / T));
  run.push_step = sc.push_N_s != 0 ? static_cast<int>(std::lround(sc.push_at_s / T)) : -1;
  x.head(nx_) += plant_.tilt.transpose() * sc.initial_tilt_rad;
  x[nx_ - 3] = -standard_gravity_m_s2 * sc.initial_tilt_rad;  // accel_x after its DLPF
  run.bias = sc.starts_balanced() ? 0.0 : plant_.accel_tilt_bias_rad;
  x[nx_ + z_tilt] = plant_.accel_tilt.dot(x.head(nx_)) + run.bias + c.estimate_error_rad;
  if (sc.starts_balanced() && plant_.accel_tilt_bias_rad != 0) {
    if (residual.size() == 0) residual = trim_residual();
    x.head(n) += residual;
  }
  run.speed_command = sc.speed_step_m_s;
  run.push = Eigen::VectorXd::Zero(n);
  run.push.head(nx_) = plant_.push_response * (sc.push_N_s / push_intervals(kPushDuration_s, T));
  run.setpoint_offset = setpoint_[nz_ + 3] * run.speed_command + setpoint_[nz_] * run.bias;
  return run;
}

// One period of one case: the plant by its own matrix on [x; applied output]
// (the plant's rows of A_, 7 or 8 columns instead of A_'s 15 or 16), its
// friction, then the controller by cascade_step on what it sampled before
// the step (the controller's rows of A_ with its limits).
void ClosedLoop::step_case(CaseRun& run, const double* x, double* x_next) const {
  // The plant runs on the output computed a period ago.
  const double applied = x[nx_ + applied_index_];
  if (nx_ + 1 <= kPlantPadded) {
    Eigen::Matrix<double, kPlantPadded, 1> input = Eigen::Matrix<double, kPlantPadded, 1>::Zero();
    for (int i = 0; i < nx_; ++i) input[i] = x[i];
    input[nx_] = applied;
    const Eigen::Matrix<double, kPlantPadded, 1> out = padded_plant_ * input;
    for (int i = 0; i < nx_; ++i) x_next[i] = out[i];
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 64, 1> input(nx_ + 1);  // on the stack
    input << Eigen::Map<const Eigen::VectorXd>(x, nx_), applied;
    Eigen::Map<Eigen::VectorXd>(x_next, nx_).noalias() = plant_step_ * input;
  }
  apply_friction(x_next);
  double travel = 0;
  for (int i = 0; i < nx_; ++i) travel += plant_.wheel_travel[i] * x[i];
  if (design_.structure == ControllerStructure::cascade_with_motor_speed_pid) {
    // The encoder counts whole counts of the wheel's angle, as the plant's
    // floor(angle * counts/rad); the controller differences counts.
    const double counts_per_rad = design_.counts_per_rad;
    run.wheel_angle += travel;
    const double counts = std::floor(run.wheel_angle * counts_per_rad);
    travel = (counts - run.last_counts) / counts_per_rad;
    run.last_counts = counts;
  }
  const double accel_tilt = plant_.accel_tilt.dot(Eigen::Map<const Eigen::VectorXd>(x, nx_)) + run.bias;
  const double gyro = plant_.gyro.dot(Eigen::Map<const Eigen::VectorXd>(x, nx_));
  cascade_step<cascade::Limits::applied>(coefficients_, dc_, x + nx_, accel_tilt, gyro, travel, run.speed_command,
                                         x_next + nx_);
}

// The cases run side by side, one column each, step by step (step_case).
// sink(case, step, signals) gets the signals (tilt, ground speed, wheel, tilt
// set-point, torque) of each step.
template <class Sink>
void ClosedLoop::run_cases(const std::vector<SimulationCase>& cases, Sink&& sink) const {
  const int n = nx_ + nz_, m = static_cast<int>(cases.size());
  const int push_steps = push_intervals(kPushDuration_s, plant_.period_s);
  std::vector<CaseRun> runs;
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, m), next = Eigen::MatrixXd::Zero(n, m);
  Eigen::VectorXd residual;
  int longest = 0;
  for (int c = 0; c < m; ++c) {
    runs.push_back(start_case(cases[c], X.col(c), residual));
    longest = std::max(longest, runs.back().steps);
  }
  for (int k = 0; k < longest; ++k) {
    for (int c = 0; c < m; ++c) {
      CaseRun& run = runs[c];
      if (k >= run.steps) continue;
      if (run.push_step >= 0 && k >= run.push_step && k < run.push_step + push_steps) X.col(c).head(n) += run.push;
      double y[5];
      signals(X.col(c).data(), y);
      y[3] += run.setpoint_offset;
      sink(c, k, y);
      step_case(run, X.col(c).data(), next.col(c).data());
    }
    X.swap(next);
  }
}

// The balanced scenarios' state is a deviation from the trimmed equilibrium
// X* of the loop with the bias, (I - A) X* = d. Booted with the filter
// reading the bias as tilt (X0), the linear loop is A^N (X0 - X*) away from
// X* after the N steps of the trim: that is where the scenario starts.
Eigen::VectorXd ClosedLoop::trim_residual() const {
  const int n = nx_ + nz_;
  const double bias = plant_.accel_tilt_bias_rad;
  const Eigen::VectorXd d = B_noise_.col(0) * bias;
  Eigen::VectorXd boot = Eigen::VectorXd::Zero(n);
  boot[nx_ + z_tilt] = bias;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd trimmed = (I - A_).fullPivLu().solve(d);
  // A^N by squaring.
  long steps = std::lround(kTrimDuration_s / plant_.period_s);
  Eigen::MatrixXd power = I, square = A_;
  for (; steps > 0; steps >>= 1) {
    if (steps & 1) power = power * square;
    square = square * square;
  }
  return power * (boot - trimmed);
}

// The five signals of the closed-loop state X (the set-point without its
// constant terms).
void ClosedLoop::signals(const double* X, double* y) const {
  for (int i = 0; i < 5; ++i) {
    double sum = 0;
    for (int k = output_start_[i]; k < output_start_[i + 1]; ++k) sum += output_[k] * X[output_column_[k]];
    y[i] = sum;
  }
}

// Coulomb friction on the motor shaft over one period, as time-stepping
// contact solvers treat it: it opposes the wheel's motion with its full
// torque unless that would reverse the motion within the period; then the
// wheel sticks (it ends the period at rest relative to the body) and the
// friction is whatever holds it there. next: the plant state after the step.
void ClosedLoop::apply_friction(double* next) const {
  const double F = plant_.coulomb_friction_duty;
  if (F <= 0 || !(friction_per_duty_ > 0)) return;
  double free = 0;
  for (int i = 0; i < nx_; ++i) free += plant_.wheel_rate[i] * next[i];
  double f = 0;
  if (free > F * friction_per_duty_) f = -F;
  else if (free < -F * friction_per_duty_) f = F;
  else f = -free / friction_per_duty_;
  for (int i = 0; i < nx_; ++i) next[i] += plant_.Bd[i] * f;
}

// (zI - A)^-1 B on the Hessenberg form H = Q' A Q: Gaussian elimination with
// pivoting between neighbouring rows costs n^2 per frequency instead of n^3.
std::complex<double> ClosedLoop::loop_gain(double frequency_hz) const {
  const int n = nx_ + nz_;
  const std::complex<double> z = std::polar(1.0, 2 * pi * frequency_hz * plant_.period_s);
  Eigen::MatrixXcd M = -open_H_.cast<std::complex<double>>();
  M.diagonal().array() += z;
  Eigen::VectorXcd s = open_QB_.cast<std::complex<double>>();
  // Upper Hessenberg: one sub-diagonal entry per column to eliminate.
  for (int k = 0; k + 1 < n; ++k) {
    if (std::norm(M(k + 1, k)) > std::norm(M(k, k))) {
      M.row(k).segment(k, n - k).swap(M.row(k + 1).segment(k, n - k));
      std::swap(s[k], s[k + 1]);
    }
    if (M(k + 1, k) == 0.0) continue;
    const std::complex<double> f = M(k + 1, k) / M(k, k);
    M.row(k + 1).segment(k, n - k) -= f * M.row(k).segment(k, n - k);
    s[k + 1] -= f * s[k];
  }
  for (int k = n - 1; k >= 0; --k) {
    std::complex<double> sum = s[k];
    for (int j = k + 1; j < n; ++j) sum -= M(k, j) * s[j];
    s[k] = sum / M(k, k);
  }
  std::complex<double> g = 0;
  for (int i = 0; i < n; ++i) g += open_CQ_[i] * s[i];
  // The loop closes with v = output delayed one period, as positive feedback.
  return -g / z;
}

LoopMargins ClosedLoop::margins() const {
  LoopMargins m;
  const double nyquist = 0.5 / plant_.period_s;
  const int points = 300;
  const double f0 = 0.01;
  std::vector<double> f(points);
  std::vector<std::complex<double>> L(points);
  for (int i = 0; i < points; ++i) {
    f[i] = f0 * std::pow(0.999 * nyquist / f0, double(i) / (points - 1));
    L[i] = loop_gain(f[i]);
  }
  double gm = 1e9, pm = 1e9, dm = 1e9;
  for (int i = 1; i < points; ++i) {
    const double a0 = std::abs(L[i - 1]), a1 = std::abs(L[i]);
    if ((a0 - 1) * (a1 - 1) <= 0 && a0 != a1) {
      const double t = (1 - a0) / (a1 - a0);
      const std::complex<double> Lc = L[i - 1] + t * (L[i] - L[i - 1]);
      const double fc = f[i - 1] + t * (f[i] - f[i - 1]);
      const double phase_margin = std::abs(std::arg(-Lc));  // distance from -1 in phase, rad
      pm = std::min(pm, degrees_from_radians(phase_margin));
      const double delay = phase_margin / (2 * pi * fc);
      if (delay < dm) {
        dm = delay;
        m.crossover_hz = fc;
      }
      m.crossover_found = true;
    }
    // Phase crossover: L crosses the negative real axis.
    if (L[i - 1].imag() * L[i].imag() <= 0 && L[i - 1].imag() != L[i].imag()) {
      const double t = L[i - 1].imag() / (L[i - 1].imag() - L[i].imag());
      const double re = L[i - 1].real() + t * (L[i].real() - L[i - 1].real());
      if (re < 0) gm = std::min(gm, std::abs(20 * std::log10(-re)));
    }
  }
  m.gain_margin_db = gm;
  m.phase_margin_deg = pm;
  m.delay_margin_s = dm;
  return m;
}

double ClosedLoop::noise_rms_wheel_rad_s(double gyro_sigma_rad_s, double accel_tilt_sigma_rad) const {
  // Stationary covariance P = sum A^k Q A^k' by doubling.
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  S(0, 0) = accel_tilt_sigma_rad * accel_tilt_sigma_rad;
  S(1, 1) = gyro_sigma_rad_s * gyro_sigma_rad_s;
  Eigen::MatrixXd P = B_noise_ * S * B_noise_.transpose();
  Eigen::MatrixXd Ak = A_;
  for (int i = 0; i < 24; ++i) {
    P += Ak * P * Ak.transpose();
    Ak = Ak * Ak;
  }
  Eigen::RowVectorXd out = Eigen::RowVectorXd::Zero(nx_ + nz_);
  out.tail(nz_) = design_.structure == ControllerStructure::cascade_with_motor_speed_pid
                      ? unit_row(nz_, z_duty)
                      : applied_;
  const double var = out * P * out.transpose();
  return std::sqrt(std::max(0.0, var));
}

ResponseAccumulator::ResponseAccumulator(const Scenario& scenario, const RobotSpec& spec, double period_s)
    : sc_(scenario), req_(spec.requirements), T_(period_s) {
  if (spec.actuator.type == ActuatorType::stepper) {
    stepper_ = StepperLaw::from_spec(spec.actuator);
  } else {
    stall_torque_N_m_ = DcMotorLaw::from_spec(spec.actuator).torque_per_duty_N_m();
  }
}

void ResponseAccumulator::add(double time_s, double tilt, double ground_speed, double wheel, double setpoint,
                              double torque) {
  ResponseMetrics& m = m_;
  const double speed_error = ground_speed - sc_.speed_step_m_s;
  const double tilt_bands = std::fabs(tilt) / req_.settling_band_rad;
  const double speed_bands = std::fabs(speed_error) / req_.settling_band_speed_m_s;
  if (tilt_bands > 1 || speed_bands > 1) last_outside_ = count_;
  if (time_s >= req_.settling_time_s) m.late_excess = std::max({m.late_excess, tilt_bands, speed_bands});
  m.itae += time_s * (settle_abs(tilt / req_.settling_band_rad) + settle_abs(speed_error / req_.settling_band_speed_m_s)) *
            T_;
  const double tilt_out = std::max(0.0, tilt_bands - 1), speed_out = std::max(0.0, speed_bands - 1);
  if (count_ == 0) exit_weight_ = std::exp(time_s / kSoftExit_s), exit_growth_ = std::exp(T_ / kSoftExit_s);
  exit_sum_ += T_ * exit_weight_ * (tilt_out * tilt_out + speed_out * speed_out);
  exit_weight_ *= exit_growth_;
  m.peak_tilt_rad = std::max(m.peak_tilt_rad, std::fabs(tilt));
  m.peak_wheel_rad_s = std::max(m.peak_wheel_rad_s, std::fabs(wheel));
  if (count_ > 0) {
    const double change = wheel - last_wheel_;
    m.peak_wheel_accel_rad_s2 = std::max(m.peak_wheel_accel_rad_s2, std::fabs(change) / T_);
    m.effort += change * change;
  }
  last_wheel_ = wheel;
  m.peak_tilt_setpoint_rad = std::max(m.peak_tilt_setpoint_rad, std::fabs(setpoint));
  m.peak_torque_N_m = std::max(m.peak_torque_N_m, std::fabs(torque));
  const double available = stepper_ ? stepper_->pull_out_torque_N_m(wheel) : stall_torque_N_m_;
  m.peak_torque_fraction = std::max(m.peak_torque_fraction, std::fabs(torque) / available);
  if (sc_.initial_tilt_rad != 0) opposite_ = std::max(opposite_, -tilt * (sc_.initial_tilt_rad > 0 ? 1 : -1));
  if (sc_.speed_step_m_s != 0) speed_over_ = std::max(speed_over_, speed_error * (sc_.speed_step_m_s > 0 ? 1 : -1));
  ++count_;
}

ResponseMetrics ResponseAccumulator::finish() const {
  ResponseMetrics m = m_;
  m.settling_time_s = last_outside_ < 0 ? 0.0 : (last_outside_ + 1) * T_;
  // Never outside: as if a hair outside at the start.
  m.soft_exit_s = kSoftExit_s * std::log(std::max(exit_sum_, 1e-12));
  if (sc_.initial_tilt_rad != 0) m.overshoot_fraction = opposite_ / std::fabs(sc_.initial_tilt_rad);
  else if (sc_.speed_step_m_s != 0) m.overshoot_fraction = speed_over_ / std::fabs(sc_.speed_step_m_s);
  return m;
}

double soft_exit_max_s(const std::vector<double>& exits_s) {
  if (exits_s.empty()) return 0;
  const double top = *std::max_element(exits_s.begin(), exits_s.end());
  double sum = 0;
  for (const double t : exits_s) sum += std::exp((t - top) / kSoftExit_s);
  return top + kSoftExit_s * std::log(sum);
}

ResponseMetrics evaluate_response(const Response& r, const Scenario& sc, const RobotSpec& spec) {
  const size_t n = r.time_s.size();
  const double T = n > 1 ? r.time_s[1] - r.time_s[0] : spec.mcu.control_period_s();
  ResponseAccumulator a(sc, spec, T);
  for (size_t k = 0; k < n; ++k)
    a.add(r.time_s[k], r.tilt_rad[k], r.ground_speed_m_s[k], r.wheel_command_rad_s[k], r.tilt_setpoint_rad[k],
          r.torque_N_m[k]);
  return a.finish();
}

}  // namespace upright
