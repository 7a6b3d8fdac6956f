// The tuner's model of the whole loop, linear and discrete at the control
// rate: the Simbody plant linearised about upright (with the stepper's
// magnetic spring or the DC motor's back-EMF), the MPU6050's DLPF lag on each
// sensed channel, a zero-order hold at the control period, one period of
// computation delay, and the cascade of ControllerDesign. Its eigenvalues,
// margins and noise are those of the cascade without its saturations. Its
// scenario simulations add what the nonlinear plant showed to matter (MIL,
// bench/tune/loop_vs_mil): the controller's clamps and acceleration limit in
// the controller's own order (the DC motor PID sees the slew-limited
// set-point), the DC gearbox's Coulomb friction (stick-slip), the encoder's
// whole counts, the accelerometer bias's gain and offset, and what is left of
// the start-up transient after the trim; the plant's dynamics stay linear.
// Everything the tuner optimises and reports is computed here.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "upright/actuator_laws.hpp"
#include "upright/controller_design.hpp"
#include "upright/scenarios.hpp"
#include "upright/spec.hpp"

namespace upright {

// The plant side, independent of the gains: built once per robustness corner.
struct LoopPlant {
  ActuatorType actuator = ActuatorType::stepper;
  double period_s = 0;
  Eigen::MatrixXd Ad;          // x+ = Ad x + Bd u   (u: commanded rotor speed rad/s, or duty)
  Eigen::VectorXd Bd;
  // Rows of the state that give each signal.
  Eigen::RowVectorXd tilt, tilt_rate, wheel_rate;
  Eigen::RowVectorXd wheel_travel;  // wheel angle gained over the last period (encoder counts)
  Eigen::RowVectorXd accel_tilt;    // -accel_x/g after the DLPF: the accelerometer's tilt, linearised
  Eigen::RowVectorXd gyro;          // pitch rate after the DLPF
  Eigen::RowVectorXd torque;        // motor torque on the wheel (stepper spring; dc current)
  Eigen::VectorXd push_response;    // state one period after a 1 N s push from rest
  double wheel_radius_m = 0;
  double peak_torque_N_m = 0;       // stepper: pull-out at rest; dc: stall torque
  // The accelerometer's zero-g bias seen as tilt at upright: a constant
  // error the speed loop's integrator must work off (gyro bias is calibrated
  // out at start, accelerometer bias is not).
  double accel_tilt_bias_rad = 0;
  // dc: the gearbox's Coulomb friction as the duty that gives its torque.
  // The linearisation leaves it out (a dead band, not a slope); the scenario
  // simulations apply it, because on this robot it is what sets the loop's
  // behaviour near rest (stick-slip: MIL's +-2 deg limit cycles).
  double coulomb_friction_duty = 0;
  // RMS of one accelerometer tilt reading's noise (the MPU6050 model's
  // convention: density times the square root of the DLPF's bandwidth).
  double accel_tilt_noise_rad = 0;
  std::string corner = "nominal";
};

LoopPlant make_loop_plant(const RobotSpec& spec, const std::string& corner_name = "nominal");

struct Response {
  std::vector<double> time_s, tilt_rad, ground_speed_m_s, wheel_command_rad_s, tilt_setpoint_rad, torque_N_m;
};

// One simulation: a scenario, and the error of the tilt estimate the
// complementary filter starts from.
struct SimulationCase {
  const Scenario* scenario = nullptr;
  double estimate_error_rad = 0;
};

struct LoopMargins {
  double gain_margin_db = 0;   // smallest gain change (up or down) that destabilises
  double phase_margin_deg = 0;
  double delay_margin_s = 0;
  double crossover_hz = 0;     // of the smallest delay margin
  bool crossover_found = false;
};

// How soft soft_exit_s is: an excursion this much later counts e times more.
inline constexpr double kSoftExit_s = 0.05;

// Soft maximum of soft exit times (of several runs): kSoftExit_s log sum exp(t / kSoftExit_s).
double soft_exit_max_s(const std::vector<double>& exits_s);

// Scenario performance read off a response.
struct ResponseMetrics {
  double settling_time_s = 0;   // duration + period when it never settles
  double overshoot_fraction = 0;
  double peak_tilt_rad = 0;
  double peak_wheel_rad_s = 0;
  double peak_wheel_accel_rad_s2 = 0;
  double peak_tilt_setpoint_rad = 0;
  double peak_torque_N_m = 0;
  // The largest |torque| over what the motor gives at that instant's wheel
  // speed (stepper: its pull-out curve; dc: the stall torque), as MIL checks
  // it sample by sample: the peak torque and the peak speed of a recovery do
  // not coincide, and comparing the two peaks asked 1.8x what MIL needed.
  double peak_torque_fraction = 0;
  double itae = 0;              // integral of t (|tilt|/band + |speed error|/band) dt
  double late_excess = 0;       // from the required settling time on: the largest |tilt| or |speed error|, in bands
  // A smooth stand-in for the settling time (the last exit from the band):
  // kSoftExit_s log of the sum over samples of dt exp(t / kSoftExit_s) times
  // the squared excess beyond the band, a soft maximum of the instants the
  // response is outside it. Gradients of the last exit itself are zero
  // between jumps of a period; this one moves with every sample outside.
  double soft_exit_s = 0;
  double effort = 0;            // sum of the squared changes of the wheel signal from step to step, (rad/s)^2
};

// The metrics of a response, accumulated sample by sample.
class ResponseAccumulator {
 public:
  ResponseAccumulator(const Scenario& scenario, const RobotSpec& spec, double period_s);
  void add(double time_s, double tilt_rad, double ground_speed_m_s, double wheel_rad_s, double tilt_setpoint_rad,
           double torque_N_m);
  ResponseMetrics finish() const;

 private:
  const Scenario& sc_;          // both outlive the accumulator
  const RequirementsSpec& req_;
  double T_;
  std::optional<StepperLaw> stepper_;  // the pull-out curve; none: a dc motor
  double stall_torque_N_m_ = 0;        // dc
  ResponseMetrics m_;
  long count_ = 0, last_outside_ = -1;
  double last_wheel_ = 0, opposite_ = 0, speed_over_ = 0;
  double exit_sum_ = 0;         // sum of dt exp(t / kSoftExit_s) excess^2
  double exit_weight_ = 0;      // exp(t / kSoftExit_s) at the next sample, by one product a period
  double exit_growth_ = 1;
};

class ClosedLoop {
 public:
  // The loop refers to `plant`, which must outlive it.
  ClosedLoop(const LoopPlant& plant, const ControllerDesign& design);
  ClosedLoop(LoopPlant&& plant, const ControllerDesign& design) = delete;

  double spectral_radius() const;
  std::vector<std::complex<double>> eigenvalues() const;
  // estimate_error_rad: added to the tilt estimate the filter starts from
  // (the accelerometer reading it is seeded from is noisy).
  Response simulate(const Scenario& scenario, double estimate_error_rad = 0) const;
  std::vector<Response> simulate(const std::vector<SimulationCase>& cases) const;
  // The metrics of each case (evaluate_response of its response), without
  // keeping the responses.
  std::vector<ResponseMetrics> simulate_metrics(const std::vector<SimulationCase>& cases, const RobotSpec& spec) const;
  LoopMargins margins() const;
  // Frequency response of the loop broken at the actuator input (negative-
  // feedback convention: the closed loop is 1 / (1 + L)).
  std::complex<double> loop_gain(double frequency_hz) const;
  // RMS of the commanded wheel speed (rad/s) that white sensor noise causes.
  double noise_rms_wheel_rad_s(double gyro_sigma_rad_s, double accel_tilt_sigma_rad) const;
  int state_count() const { return static_cast<int>(A_.rows()); }

 private:
  void read_controller_matrices();
  void close_the_loop(const Eigen::MatrixXd& Cm);
  void read_output_rows(const Eigen::MatrixXd& Cm);
  void break_the_loop(const Eigen::MatrixXd& Cm);
  struct CaseRun;
  template <class Sink>
  void run_cases(const std::vector<SimulationCase>& cases, Sink&& sink) const;
  CaseRun start_case(const SimulationCase& c, Eigen::Ref<Eigen::VectorXd> x, Eigen::VectorXd& residual) const;
  void step_case(CaseRun& run, const double* x, double* x_next) const;
  void signals(const double* X, double* y) const;
  Eigen::VectorXd trim_residual() const;
  void apply_friction(double* next) const;

  const LoopPlant& plant_;
  ControllerDesign design_;
  int nx_ = 0, nz_ = 0;
  Eigen::MatrixXd A_;           // closed loop, state [plant; controller]
  Eigen::VectorXd B_ref_;       // speed command
  Eigen::MatrixXd B_noise_;     // accel tilt noise, gyro noise
  Eigen::MatrixXd Fz_, Gz_;     // controller: z+ = Fz z + Gz m + Hz r, m = (accel tilt, gyro, wheel travel)
  Eigen::VectorXd Hz_;
  Eigen::RowVectorXd applied_;  // controller state entry the plant receives (one period late)
  Eigen::RowVectorXd setpoint_; // tilt set-point as a row on [z_prev; m; r]
  Eigen::MatrixXd outputs_;     // signal rows on the closed-loop state
  // The plant's step x+ = [Ad Bd] [x; applied], zero-padded to a fixed size
  // when it fits (a general product of these sizes costs more in packing
  // than in arithmetic).
  static constexpr int kPlantPadded = 8;
  Eigen::MatrixXd plant_step_;
  Eigen::Matrix<double, kPlantPadded, kPlantPadded> padded_plant_;
  int applied_index_ = 0;       // the entry of applied_
  // The cascade's coefficients per step (upright/cascade.hpp).
  cascade::Coefficients<double> coefficients_;
  bool dc_ = false;
  std::vector<int> output_start_, output_column_;  // its nonzero entries, row by row
  std::vector<double> output_;
  Eigen::MatrixXd open_A_;      // the loop broken at the actuator input
  Eigen::VectorXd open_B_;
  Eigen::RowVectorXd open_C_;
  Eigen::MatrixXd open_H_;      // open_A_ = Q open_H_ Q', upper Hessenberg
  Eigen::VectorXd open_QB_;     // Q' open_B_
  Eigen::RowVectorXd open_CQ_;  // open_C_ Q
  double friction_per_duty_ = 0;
};

ResponseMetrics evaluate_response(const Response& r, const Scenario& scenario, const RobotSpec& spec);

}  // namespace upright
