#include "upright/simulation.hpp"

#include <fmt/format.h>

#include <chrono>
#include <functional>
#include <memory>
#include <sstream>
#include <vector>

#include "upright/lqr.hpp"
#include "upright/mpu6050.hpp"
#include "upright/physical_constants.hpp"

namespace upright {

namespace {

// One CSV column: its header (name with unit) and how to read it off the plant.
struct Column {
  std::string header;
  std::function<double(const Plant&)> value;
};

const char* const kSides[2] = {"left", "right"};

// One column per wheel, named prefix + side + suffix.
void add_wheel_columns(std::vector<Column>& columns, const std::string& prefix, const std::string& suffix,
                       const std::function<double(const Plant&, int)>& value) {
  for (int w = 0; w < 2; ++w)
    columns.push_back({prefix + kSides[w] + suffix, [value, w](const Plant& p) { return value(p, w); }});
}

std::vector<Column> plant_columns() {
  std::vector<Column> columns = {
      {"time_s", [](const Plant& p) { return p.time_s(); }},
      {"tilt_rad", [](const Plant& p) { return p.tilt_rad(); }},
      {"tilt_rate_rad_s", [](const Plant& p) { return p.tilt_rate_rad_s(); }},
  };
  add_wheel_columns(columns, "wheel_", "_rad", [](const Plant& p, int w) { return p.wheel_angle_rad(w); });
  add_wheel_columns(columns, "wheel_rate_", "_rad_s", [](const Plant& p, int w) { return p.wheel_rate_rad_s(w); });
  add_wheel_columns(columns, "commanded_", "_microsteps",
                    [](const Plant& p, int w) { return static_cast<double>(p.commanded_microsteps(w)); });
  add_wheel_columns(columns, "actual_", "_microsteps", [](const Plant& p, int w) { return p.actual_microsteps(w); });
  add_wheel_columns(columns, "motor_torque_", "_N_m", [](const Plant& p, int w) { return p.motor_torque_N_m(w); });
  columns.push_back({"position_x_m", [](const Plant& p) { return p.floor_position_m()[0]; }});
  columns.push_back({"yaw_rad", [](const Plant& p) { return p.yaw_rad(); }});
  // The IMU's true kinematics at its mounting point (sensor frame); the
  // MPU6050 register columns follow them.
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i)
    columns.push_back({fmt::format("imu_specific_force_{}_m_s2", axis[i]),
                       [i](const Plant& p) { return p.imu_kinematics().specific_force_m_s2[i]; }});
  for (int i = 0; i < 3; ++i)
    columns.push_back({fmt::format("imu_angular_rate_{}_rad_s", axis[i]),
                       [i](const Plant& p) { return p.imu_kinematics().angular_rate_rad_s[i]; }});
  return columns;
}

// The plant's columns and the MPU6050 as the firmware would read it: the
// model fed the plant's kinematics, its registers at every control instant.
class InstantRecorder {
 public:
  explicit InstantRecorder(const RobotSpec& spec)
      : columns_(plant_columns()), mpu_(Mpu6050::configured_from_spec(spec.imu, 1)) {
    const char* registers[7] = {"accel_x", "accel_y", "accel_z", "temp", "gyro_x", "gyro_y", "gyro_z"};
    for (size_t i = 0; i < columns_.size(); ++i) csv_ << (i ? "," : "") << columns_[i].header;
    for (const char* r : registers) csv_ << ",mpu6050_" << r << "_lsb";
    csv_ << '\n';
  }

  void record(const Plant& p) {
    for (size_t i = 0; i < columns_.size(); ++i) {
      const double v = columns_[i].value(p);
      csv_ << (i ? "," : "") << fmt::format("{:.9g}", v == 0 ? 0.0 : v);  // no "-0"
    }
    mpu_.advance_to(p.time_s(), p.imu_kinematics());
    const Mpu6050Sample sample = mpu_.latest_sample();
    for (int i = 0; i < 3; ++i) csv_ << ',' << sample.accel_counts[i];
    csv_ << ',' << sample.temp_counts;
    for (int i = 0; i < 3; ++i) csv_ << ',' << sample.gyro_counts[i];
    csv_ << '\n';
  }

  std::string text() const { return csv_.str(); }

 private:
  std::vector<Column> columns_;
  Mpu6050 mpu_;
  std::ostringstream csv_;
};

}  // namespace

SimulationOutcome simulate(const RobotSpec& spec, const SimulationRequest& request) {
  std::unique_ptr<LqrController> lqr;
  if (request.controller == SimulatedController::lqr) lqr = std::make_unique<LqrController>(spec, request.drive);
  PlantOptions plant_options;
  plant_options.drive = request.drive;
  Plant plant(spec, plant_options);

  InstantRecorder recorder(spec);
  std::function<void(const Plant&)> on_instant;
  if (request.table == InstantTable::record) on_instant = [&recorder](const Plant& p) { recorder.record(p); };

  SimulationOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  outcome.summary = run_closed_loop(plant, lqr.get(), request.settings, on_instant);
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (lqr) outcome.lqr_spectral_radius = lqr->closed_loop_spectral_radius();
  if (request.table == InstantTable::record) outcome.csv = recorder.text();
  return outcome;
}

std::string simulation_summary_text(const RobotSpec& spec, const SimulationRequest& request,
                                    const SimulationOutcome& outcome) {
  const RunSummary& summary = outcome.summary;
  const bool ideal_wheel = request.drive == WheelDrive::ideal;
  const char* controller = request.controller == SimulatedController::lqr ? "lqr" : "none";
  std::string text = fmt::format("{}: {} s at {} Hz, controller {}, {} wheel\n", spec.name, summary.end_time_s,
                                 spec.mcu.control_rate_hz, controller, ideal_wheel ? "ideal" : "actuator");
  if (outcome.lqr_spectral_radius)
    text += fmt::format("LQR closed-loop spectral radius {:.6f}\n", *outcome.lqr_spectral_radius);
  text += fmt::format("max |tilt| {:.3f} deg, final |tilt| {:.4f} deg", summary.max_abs_tilt_rad / radians_per_degree,
                      summary.final_abs_tilt_rad / radians_per_degree);
  if (spec.actuator.type == ActuatorType::stepper && !ideal_wheel)
    text += fmt::format(", max rotor lag {} microsteps", summary.max_step_error_microsteps);
  text += fmt::format("\n{:.1f} x real time\n", summary.end_time_s / outcome.wall_time_s);
  return text;
}

}  // namespace upright
