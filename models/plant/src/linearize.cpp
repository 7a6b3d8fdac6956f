#include "upright/linearize.hpp"

#include <algorithm>
#include <stdexcept>

#include "plant_model.hpp"

namespace upright {

namespace {

const std::vector<std::string> kWheelStates = {"tilt_rad", "wheel_left_rad", "wheel_right_rad",
                                               "tilt_rate_rad_s", "wheel_rate_left_rad_s",
                                               "wheel_rate_right_rad_s"};
const std::vector<std::string> kOutputs = {"tilt_rad", "tilt_rate_rad_s", "wheel_left_rad", "wheel_right_rad",
                                           "wheel_rate_left_rad_s", "wheel_rate_right_rad_s",
                                           "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2",
                                           "gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s"};

// One evaluation of the nonlinear model at (x, u): the state derivative and
// the outputs.
struct Evaluation {
  Eigen::VectorXd xdot;
  Eigen::VectorXd y;
};

class NonlinearModel {
 public:
  NonlinearModel(Plant::Model& model, bool stepper_states) : model_(model), stepper_states_(stepper_states) {}

  int state_count() const { return stepper_states_ ? 8 : 6; }

  Evaluation evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const {
    PlantPoint point;
    point.tilt_rad = x[0];
    point.wheel_rad = {x[1], x[2]};
    point.tilt_rate_rad_s = x[3];
    point.wheel_rate_rad_s = {x[4], x[5]};
    std::array<WheelCommand, 2> commands{};
    for (int wheel = 0; wheel < 2; ++wheel) {
      WheelCommand& c = commands[wheel];
      switch (model_.kind) {
        case MotorKind::stepper:
          c.command_angle_rad = x[6 + wheel];
          c.command_rate_rad_s = u[wheel];
          break;
        case MotorKind::dc_motor: c.duty = u[wheel]; break;
        case MotorKind::torque: c.torque_N_m = u[wheel]; break;
        case MotorKind::ideal: c.accel_rad_s2 = u[wheel]; break;
      }
    }
    const SimTK::State state = model_.make_state(point, commands);
    model_.system.realize(state, SimTK::Stage::Acceleration);

    Evaluation e;
    e.xdot.resize(state_count());
    e.xdot << x[3], x[4], x[5], model_.tilt_accel_rad_s2(state), model_.wheel_accel_rad_s2(state, 0),
        model_.wheel_accel_rad_s2(state, 1), Eigen::VectorXd::Zero(state_count() - 6);
    if (stepper_states_) e.xdot.tail(2) = u;

    const ImuKinematics imu = model_.imu_kinematics(state);
    e.y.resize(kOutputs.size());
    e.y << x[0], x[3], x[1], x[2], x[4], x[5], imu.specific_force_m_s2[0], imu.specific_force_m_s2[1],
        imu.specific_force_m_s2[2], imu.angular_rate_rad_s[0], imu.angular_rate_rad_s[1],
        imu.angular_rate_rad_s[2];
    return e;
  }

 private:
  Plant::Model& model_;
  bool stepper_states_;
};

// The names of the model's inputs and the one line saying what they are.
void name_inputs(LinearModel& lm, const Plant::Model& model) {
  switch (model.kind) {
    case MotorKind::stepper:
      lm.inputs = {"command_rate_left_rad_s", "command_rate_right_rad_s"};
      lm.input_note = "commanded rotor speed of each stepper = STEP rate times the microstep angle (" +
                      std::to_string(model.stepper.microstep_angle_rad) + " rad)";
      break;
    case MotorKind::dc_motor:
      lm.inputs = {"duty_left", "duty_right"};
      lm.input_note = "PWM duty of each DC motor (-1..1), times the supply voltage";
      break;
    case MotorKind::torque:
      lm.inputs = {"torque_left_N_m", "torque_right_N_m"};
      lm.input_note = "torque on each wheel from the body";
      break;
    case MotorKind::ideal:
      lm.inputs = {"wheel_accel_left_rad_s2", "wheel_accel_right_rad_s2"};
      lm.input_note = "acceleration of each wheel relative to the body (kinematic wheel)";
      break;
  }
}

// A, B, C and D by central differences about the rest point.
void differentiate_at_rest(const NonlinearModel& nonlinear, LinearModel& lm) {
  const int n = nonlinear.state_count(), m = 2, p = static_cast<int>(kOutputs.size());
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n), u0 = Eigen::VectorXd::Zero(m);
  lm.A.resize(n, n);
  lm.B.resize(n, m);
  lm.C.resize(p, n);
  lm.D.resize(p, m);
  // The model is smooth at the rest point; a 1e-6 step leaves truncation
  // (~1e-12) and round-off (~1e-10) far below any entry we use.
  const double h = 1e-6;
  // Central differences along entry j of the state or of the input.
  enum class Along { state, input };
  auto difference = [&](int j, Along along, Eigen::MatrixXd& of_xdot, Eigen::MatrixXd& of_y) {
    const bool of_input = along == Along::input;
    Eigen::VectorXd plus = of_input ? u0 : x0, minus = plus;
    plus[j] += h;
    minus[j] -= h;
    const Evaluation ep = of_input ? nonlinear.evaluate(x0, plus) : nonlinear.evaluate(plus, u0);
    const Evaluation em = of_input ? nonlinear.evaluate(x0, minus) : nonlinear.evaluate(minus, u0);
    of_xdot.col(j) = (ep.xdot - em.xdot) / (2 * h);
    of_y.col(j) = (ep.y - em.y) / (2 * h);
  };
  for (int j = 0; j < n; ++j) difference(j, Along::state, lm.A, lm.C);
  for (int j = 0; j < m; ++j) difference(j, Along::input, lm.B, lm.D);
}

}  // namespace

LinearModel linearize(const RobotSpec& spec, LinearInput input, PlantOptions options) {
  options.mount = Mount::floor;
  options.drive = input == LinearInput::actuator       ? WheelDrive::actuator
                  : input == LinearInput::wheel_torque ? WheelDrive::torque
                                                       : WheelDrive::ideal;
  Plant plant(spec, options);
  Plant::Model& model = plant.model();
  model.dc_motor.coulomb_friction_N_m = 0;  // a dead band at rest, not a slope
  const bool stepper_states = model.kind == MotorKind::stepper;

  LinearModel lm;
  lm.states = kWheelStates;
  if (stepper_states) {
    lm.states.push_back("command_left_rad");
    lm.states.push_back("command_right_rad");
  }
  lm.outputs = kOutputs;
  name_inputs(lm, model);
  differentiate_at_rest(NonlinearModel(model, stepper_states), lm);
  return lm;
}

std::vector<std::complex<double>> LinearModel::eigenvalues() const {
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  std::vector<std::complex<double>> values(solver.eigenvalues().data(),
                                           solver.eigenvalues().data() + solver.eigenvalues().size());
  std::sort(values.begin(), values.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return values;
}

static int index_of(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

int LinearModel::state_index(const std::string& name) const { return index_of(states, name); }
int LinearModel::output_index(const std::string& name) const { return index_of(outputs, name); }

LinearModel LinearModel::forward_submodel() const {
  // x_full = E x_fwd puts each mean on both wheels; x_fwd = P x_full averages.
  struct Pair {
    std::string mean, left, right;
  };
  const std::vector<Pair> state_map = {{"tilt_rad", "tilt_rad", ""},
                                       {"wheel_rad", "wheel_left_rad", "wheel_right_rad"},
                                       {"tilt_rate_rad_s", "tilt_rate_rad_s", ""},
                                       {"wheel_rate_rad_s", "wheel_rate_left_rad_s", "wheel_rate_right_rad_s"},
                                       {"command_rad", "command_left_rad", "command_right_rad"}};
  const std::vector<Pair> output_map = {{"tilt_rad", "tilt_rad", ""},
                                        {"tilt_rate_rad_s", "tilt_rate_rad_s", ""},
                                        {"wheel_rad", "wheel_left_rad", "wheel_right_rad"},
                                        {"wheel_rate_rad_s", "wheel_rate_left_rad_s", "wheel_rate_right_rad_s"},
                                        {"accel_x_m_s2", "accel_x_m_s2", ""},
                                        {"accel_z_m_s2", "accel_z_m_s2", ""},
                                        {"gyro_y_rad_s", "gyro_y_rad_s", ""}};
  LinearModel f;
  std::vector<Pair> kept_states;
  for (const Pair& pair : state_map)
    if (state_index(pair.left) >= 0) kept_states.push_back(pair);
  const int n = static_cast<int>(states.size()), nf = static_cast<int>(kept_states.size());
  const int pf = static_cast<int>(output_map.size());
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n, nf), P = Eigen::MatrixXd::Zero(nf, n);
  for (int i = 0; i < nf; ++i) {
    f.states.push_back(kept_states[i].mean);
    const int left = state_index(kept_states[i].left);
    if (kept_states[i].right.empty()) {
      E(left, i) = 1;
      P(i, left) = 1;
    } else {
      const int right = state_index(kept_states[i].right);
      E(left, i) = E(right, i) = 1;
      P(i, left) = P(i, right) = 0.5;
    }
  }
  Eigen::MatrixXd Py = Eigen::MatrixXd::Zero(pf, outputs.size());
  for (int i = 0; i < pf; ++i) {
    f.outputs.push_back(output_map[i].mean);
    const int left = output_index(output_map[i].left);
    if (output_map[i].right.empty()) {
      Py(i, left) = 1;
    } else {
      Py(i, left) = Py(i, output_index(output_map[i].right)) = 0.5;
    }
  }
  const Eigen::Vector2d both(1, 1);
  f.A = P * A * E;
  f.B = P * B * both;
  f.C = Py * C * E;
  f.D = Py * D * both;
  std::string input = inputs.empty() ? std::string() : inputs[0];
  const auto at = input.find("_left");
  if (at != std::string::npos) input.erase(at, 5);
  f.inputs = {input};
  f.input_note = input_note + " (the same on both wheels)";
  return f;
}

Eigen::VectorXd push_response(const RobotSpec& spec, double period_s,
                              const std::function<Eigen::VectorXd(const Plant&)>& state_of) {
  const double impulse_N_s = 1e-3;  // small, so that the response is linear in it
  Plant plant(spec);
  plant.reset(PlantPoint{});
  plant.push_next_interval(impulse_N_s);
  plant.step_to(period_s, PlantInputs{});
  return state_of(plant) / impulse_N_s;
}

}  // namespace upright
