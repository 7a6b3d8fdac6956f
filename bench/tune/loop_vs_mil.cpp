// The tuner's linear loop model against MIL for one design, one scenario and
// one robustness corner, signal by signal: where the two disagree, the linear
// model misses something the nonlinear plant has.
//
//   loop_vs_mil SPEC --design FILE [--corner N] [--tilt-deg X] [--push-N-s P]
//               [--speed-m-s V] [--seconds S] [--every K] [--clean] [--no-friction]
//
// --clean: sensor noise and biases off (the linear model has neither;
// --no-noise, --no-bias: one of them);
// --no-friction: Coulomb friction off in both (the plant's viscous friction,
// which the linear model has, goes too).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "upright/design_file.hpp"
#include "upright/loop_model.hpp"
#include "upright/mil.hpp"
#include "upright/spec_loader.hpp"

using namespace upright;

int main(int argc, char** argv) {
  CLI::App app{"linear loop model vs MIL"};
  std::string spec_path, design_path;
  int corner_index = 0, every = 25;
  double tilt_deg = 0, push = 0, speed = 0, seconds = 3;
  bool clean = false, no_friction = false, no_noise = false, no_bias = false;
  app.add_option("SPEC", spec_path)->required();
  app.add_option("--design", design_path)->required();
  app.add_option("--corner", corner_index);
  app.add_option("--tilt-deg", tilt_deg);
  app.add_option("--push-N-s", push);
  app.add_option("--speed-m-s", speed);
  app.add_option("--seconds", seconds);
  app.add_option("--every", every);
  app.add_flag("--clean", clean);
  app.add_flag("--no-friction", no_friction);
  app.add_flag("--no-noise", no_noise);
  app.add_flag("--no-bias", no_bias);
  CLI11_PARSE(app, argc, argv);

  RobotSpec spec = load_spec(spec_path);
  if (clean || no_noise) {
    spec.imu.gyro_noise_density_rad_s_per_sqrt_hz = 0;
    spec.imu.accel_noise_density_m_s2_per_sqrt_hz = 0;
  }
  if (clean || no_bias) {
    spec.imu.gyro_bias_rad_s = {0, 0, 0};
    spec.imu.accel_bias_m_s2 = {0, 0, 0};
  }
  const DesignFile file = read_design_file(design_path);
  const ControllerDesign design = make_controller_design(spec, file.gains);
  const Corner corner = robustness_corners(spec).at(corner_index);

  Scenario sc;
  sc.name = "probe";
  sc.initial_tilt_rad = radians_from_degrees(tilt_deg);
  sc.push_N_s = push;
  sc.push_at_s = push != 0 ? 0.1 : 0;
  sc.speed_step_m_s = speed;
  sc.duration_s = seconds;

  LoopPlant lp = make_loop_plant(corner.spec, corner.name);
  if (no_friction) lp.coulomb_friction_duty = 0;
  const ClosedLoop loop(lp, design);
  const Response lin = loop.simulate(sc);

  verify::MilOptions options;
  options.plant.friction = !no_friction;
  verify::ReferenceLoopController controller(design);
  const verify::MilRun mil = verify::run_mil(corner.spec, sc, controller, options, corner.name);

  fmt::print("corner {}  spectral radius {:.5f}  MIL's first tilt estimate {:.4f} deg\n", corner.name,
             loop.spectral_radius(), mil.samples.empty() ? 0.0 : degrees_from_radians(mil.samples.front().outputs.tilt_rad));
  fmt::print("{:>6} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}\n", "t s", "tilt lin", "tilt mil", "v lin",
             "v mil", "w lin", "w mil", "T lin", "T mil");
  double worst_tilt = 0, worst_speed = 0;
  const size_t n = std::min(lin.time_s.size(), mil.samples.size());
  for (size_t k = 0; k < n; ++k) {
    const verify::MilSample& s = mil.samples[k];
    const double w_mil = 0.5 * (s.wheel_rate_rad_s[0] + s.wheel_rate_rad_s[1]);
    const double t_mil = 0.5 * (s.motor_torque_N_m[0] + s.motor_torque_N_m[1]);
    worst_tilt = std::max(worst_tilt, std::fabs(lin.tilt_rad[k] - s.tilt_rad));
    worst_speed = std::max(worst_speed, std::fabs(lin.ground_speed_m_s[k] - s.ground_speed_m_s));
    if (k % every == 0)
      fmt::print("{:6.3f} {:9.4f} {:9.4f} {:8.4f} {:8.4f} {:8.3f} {:8.3f} {:8.4f} {:8.4f}\n", lin.time_s[k],
                 degrees_from_radians(lin.tilt_rad[k]), degrees_from_radians(s.tilt_rad), lin.ground_speed_m_s[k], s.ground_speed_m_s,
                 lin.wheel_command_rad_s[k], w_mil, lin.torque_N_m[k], t_mil);
  }
  fmt::print("max |tilt lin - mil| {:.4f} deg, max |speed lin - mil| {:.4f} m/s, MIL fell {}\n",
             degrees_from_radians(worst_tilt), worst_speed, mil.metrics.fell ? "yes" : "no");
  return 0;
}
