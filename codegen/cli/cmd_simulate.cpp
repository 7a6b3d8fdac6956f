// upright simulate SPEC [--controller none|lqr] [--initial-tilt-deg X]
//                  [--push-N-s J] [--push-at-s T] [--seconds T] [--ideal-wheel] [--csv FILE]
// The nonlinear plant, stopped at every control instant of the spec's rate.
// `lqr` is state feedback on the linear model with ideal sensing, acting
// through the actuator model. Exit 1 when the robot falls, 2 on bad input
// (nothing written).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "upright/mpu6050.hpp"
#include "upright/closed_loop.hpp"
#include "upright/spec_loader.hpp"

namespace upright::cli {

namespace {

constexpr double kDeg = radians_per_degree;

// One CSV column: its header (name with unit) and how to read it off the plant.
struct Column {
  std::string header;
  std::function<double(const Plant&)> value;
};

std::vector<Column> plant_columns() {
  std::vector<Column> columns = {
      {"time_s", [](const Plant& p) { return p.time_s(); }},
      {"tilt_rad", [](const Plant& p) { return p.tilt_rad(); }},
      {"tilt_rate_rad_s", [](const Plant& p) { return p.tilt_rate_rad_s(); }},
  };
  const char* side[2] = {"left", "right"};
  for (int w = 0; w < 2; ++w)
    columns.push_back({fmt::format("wheel_{}_rad", side[w]), [w](const Plant& p) { return p.wheel_angle_rad(w); }});
  for (int w = 0; w < 2; ++w)
    columns.push_back(
        {fmt::format("wheel_rate_{}_rad_s", side[w]), [w](const Plant& p) { return p.wheel_rate_rad_s(w); }});
  for (int w = 0; w < 2; ++w)
    columns.push_back({fmt::format("commanded_{}_microsteps", side[w]),
                       [w](const Plant& p) { return static_cast<double>(p.commanded_microsteps(w)); }});
  for (int w = 0; w < 2; ++w)
    columns.push_back(
        {fmt::format("actual_{}_microsteps", side[w]), [w](const Plant& p) { return p.actual_microsteps(w); }});
  for (int w = 0; w < 2; ++w)
    columns.push_back(
        {fmt::format("motor_torque_{}_N_m", side[w]), [w](const Plant& p) { return p.motor_torque_N_m(w); }});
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

struct Options {
  std::string spec_path;
  std::string controller = "lqr";
  double initial_tilt_deg = 0;
  double push_N_s = 0;
  double push_at_s = 1.0;
  double seconds = 5;
  bool ideal_wheel = false;
  std::string csv_path;
};

void check_options(const Options& o) {
  auto bad = [](const std::string& what) { throw Exit{2, "upright simulate: error: " + what}; };
  if (!(o.seconds > 0 && o.seconds <= 3600)) bad(fmt::format("--seconds must be in (0, 3600], got {}", o.seconds));
  if (!(std::abs(o.initial_tilt_deg) < 80)) bad(fmt::format("--initial-tilt-deg must be within +-80, got {}", o.initial_tilt_deg));
  if (!std::isfinite(o.push_N_s) || std::abs(o.push_N_s) > 10) bad(fmt::format("--push-N-s must be within +-10, got {}", o.push_N_s));
  if (!(o.push_at_s >= 0 && o.push_at_s < o.seconds)) bad(fmt::format("--push-at-s must be in [0, seconds), got {}", o.push_at_s));
}

void write_csv_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out) throw Exit{2, "upright simulate: error: cannot write " + path};
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw Exit{2, "upright simulate: error: cannot write " + path};
  }
}

void run(const Options& o) {
  check_options(o);
  const RobotSpec spec = load_spec(o.spec_path);
  if (!o.csv_path.empty()) {
    // Fail before simulating when the file cannot be created.
    std::ofstream probe(o.csv_path + ".tmp");
    if (!probe) throw Exit{2, "upright simulate: error: cannot write " + o.csv_path};
    probe.close();
    std::remove((o.csv_path + ".tmp").c_str());
  }

  const WheelDrive drive = o.ideal_wheel ? WheelDrive::ideal : WheelDrive::actuator;
  std::unique_ptr<LqrController> lqr;
  if (o.controller == "lqr") lqr = std::make_unique<LqrController>(spec, drive);
  PlantOptions plant_options;
  plant_options.drive = drive;
  Plant plant(spec, plant_options);

  RunSettings settings;
  settings.seconds = o.seconds;
  settings.initial_tilt_rad = o.initial_tilt_deg * kDeg;
  settings.push_N_s = o.push_N_s;
  settings.push_at_s = o.push_at_s;

  const std::vector<Column> columns = plant_columns();
  // The MPU6050 as the firmware would read it: the model fed the plant's
  // kinematics, its registers at every control instant.
  Mpu6050 mpu = Mpu6050::configured_from_spec(spec.imu, 1);
  const char* registers[7] = {"accel_x", "accel_y", "accel_z", "temp", "gyro_x", "gyro_y", "gyro_z"};
  std::ostringstream csv;
  for (size_t i = 0; i < columns.size(); ++i) csv << (i ? "," : "") << columns[i].header;
  for (const char* r : registers) csv << ",mpu6050_" << r << "_lsb";
  csv << '\n';
  auto record = [&](const Plant& p) {
    for (size_t i = 0; i < columns.size(); ++i) {
      const double v = columns[i].value(p);
      csv << (i ? "," : "") << fmt::format("{:.9g}", v == 0 ? 0.0 : v);  // no "-0"
    }
    mpu.advance_to(p.time_s(), p.imu_kinematics());
    const Mpu6050Sample sample = mpu.latest_sample();
    for (int i = 0; i < 3; ++i) csv << ',' << sample.accel_counts[i];
    csv << ',' << sample.temp_counts;
    for (int i = 0; i < 3; ++i) csv << ',' << sample.gyro_counts[i];
    csv << '\n';
  };
  const auto start = std::chrono::steady_clock::now();
  const std::function<void(const Plant&)> on_instant = o.csv_path.empty() ? std::function<void(const Plant&)>() : record;
  const RunSummary summary = run_closed_loop(plant, lqr.get(), settings, on_instant);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!o.csv_path.empty()) write_csv_atomically(o.csv_path, csv.str());

  std::cout << fmt::format("{}: {} s at {} Hz, controller {}, {} wheel\n", spec.name, summary.end_time_s,
                           spec.mcu.control_rate_hz, o.controller, o.ideal_wheel ? "ideal" : "actuator");
  if (lqr) std::cout << fmt::format("LQR closed-loop spectral radius {:.6f}\n", lqr->closed_loop_spectral_radius());
  std::cout << fmt::format("max |tilt| {:.3f} deg, final |tilt| {:.4f} deg", summary.max_abs_tilt_rad / kDeg,
                           summary.final_abs_tilt_rad / kDeg);
  if (spec.actuator.type == ActuatorType::stepper && !o.ideal_wheel)
    std::cout << fmt::format(", max rotor lag {} microsteps", summary.max_step_error_microsteps);
  std::cout << fmt::format("\n{:.1f} x real time\n", summary.end_time_s / wall);
  if (!o.csv_path.empty()) std::cout << "wrote " << o.csv_path << '\n';
  if (summary.fallen)
    throw Exit{1, fmt::format("upright simulate: the robot fell at t = {:.3f} s", summary.end_time_s)};
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("simulate", "Simulate the nonlinear plant (optionally under LQR) and write a CSV");
  auto o = std::make_shared<Options>();
  cmd->add_option("SPEC", o->spec_path, "robot spec (models/<robot>.yaml)")->required();
  cmd->add_option("--controller", o->controller, "none or lqr (default lqr)")->check(CLI::IsMember({"none", "lqr"}));
  cmd->add_option("--initial-tilt-deg", o->initial_tilt_deg, "initial tilt, degrees (positive: leaning forward)");
  cmd->add_option("--push-N-s", o->push_N_s, "horizontal push on the body's CoM, N s (forward positive)");
  cmd->add_option("--push-at-s", o->push_at_s, "when the push comes (default 1 s)");
  cmd->add_option("--seconds", o->seconds, "simulated time (default 5 s)");
  cmd->add_flag("--ideal-wheel", o->ideal_wheel, "kinematic wheels instead of the spec's motors");
  cmd->add_option("--csv", o->csv_path, "write one row per control instant to this file");
  cmd->callback([o] { run(*o); });
}

}  // namespace upright::cli
