// Simulated seconds per wall-clock second of the plant in a 10 s closed-loop
// LQR run from 10 degrees: the stepper torque law against the ideal
// (kinematic) wheel, and the integrators side by side.
//
//   bench_plant [SPEC] [--repeat N]
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstring>
#include <string>

#include "upright/closed_loop.hpp"
#include "upright/spec_loader.hpp"

using namespace upright;

namespace {

struct Measurement {
  double real_time_factor = 0;      // simulated s per wall-clock s
  double cpu_time_factor = 0;       // simulated s per CPU s of this process (load-independent)
  RunSummary summary;
};

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Best of `repeat` runs: the least disturbed by whatever else the machine does.
Measurement measure(const RobotSpec& spec, WheelDrive drive, PlantIntegrator integrator, double max_step_s,
                    int repeat) {
  const LqrController lqr(spec, drive);
  PlantOptions options;
  options.drive = drive;
  options.integrator = integrator;
  options.max_step_s = max_step_s;
  RunSettings settings;
  settings.seconds = 10;
  settings.initial_tilt_rad = radians_from_degrees(10);
  Measurement best;
  for (int i = 0; i < repeat; ++i) {
    Plant plant(spec, options);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_seconds();
    const RunSummary summary = run_closed_loop(plant, &lqr, settings);
    const double cpu = cpu_seconds() - cpu_start;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double factor = summary.end_time_s / wall;
    if (factor > best.real_time_factor) best = Measurement{factor, summary.end_time_s / cpu, summary};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string spec_path = std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml";
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else spec_path = argv[i];
  }
  const RobotSpec spec = load_spec(spec_path);
  std::printf("plant speed, 10 s closed-loop LQR from 10 deg, %s, best of %d\n", spec.name.c_str(), repeat);
  std::printf("%-24s %-26s %9s %9s %7s %12s\n", "wheel", "integrator", "x wall", "x cpu", "fallen", "max lag");

  struct Case {
    const char* wheel;
    WheelDrive drive;
    const char* integrator_name;
    PlantIntegrator integrator;
    double step_s;
  };
  const Case cases[] = {
      {"stepper torque law", WheelDrive::actuator, "semi-explicit Euler 1 ms", PlantIntegrator::semi_explicit_euler_fixed, 1e-3},
      {"ideal (kinematic) wheel", WheelDrive::ideal, "semi-explicit Euler 1 ms", PlantIntegrator::semi_explicit_euler_fixed, 1e-3},
      {"stepper torque law", WheelDrive::actuator, "RK-Merson fixed 2 ms", PlantIntegrator::merson_fixed, 2e-3},
      {"stepper torque law", WheelDrive::actuator, "RK3 fixed 2 ms", PlantIntegrator::runge_kutta_3_fixed, 2e-3},
  };
  Measurement results[4];
  for (int i = 0; i < 4; ++i) {
    const Case& c = cases[i];
    const Measurement m = measure(spec, c.drive, c.integrator, c.step_s, repeat);
    results[i] = m;
    std::printf("%-24s %-26s %9.1f %9.1f %7s %5ld usteps\n", c.wheel, c.integrator_name, m.real_time_factor,
                m.cpu_time_factor, m.summary.fallen ? "yes" : "no", m.summary.max_step_error_microsteps);
  }
  std::printf("stepper law / ideal wheel speed (default integrator): %.2f wall, %.2f cpu\n",
              results[0].real_time_factor / results[1].real_time_factor,
              results[0].cpu_time_factor / results[1].cpu_time_factor);
  // One core's worth: CPU time does not count the time others' processes had the core.
  std::printf("goal, stepper law >= 20x real time on one core (cpu): %s\n",
              results[0].cpu_time_factor >= 20 ? "met" : "NOT met");
  return 0;
}
