// generated/<robot>/design.yaml: what `upright tune` chose and what it
// achieved on the linear model; `upright generate` reads the gains from it.
#pragma once

#include <string>
#include <vector>

#include "upright/controller_design.hpp"

namespace upright {

struct ScenarioMetrics {
  std::string scenario;
  std::string corner;              // "nominal" or e.g. "mass+20% com_height-20% inertia+20%"
  double settling_time_s = 0;      // tilt and speed inside the spec's bands from then on
  double overshoot_fraction = 0;
  double peak_tilt_rad = 0;
  double peak_step_rate_hz = 0;    // stepper; dc: peak wheel speed in counts/s
  double peak_wheel_accel_rad_s2 = 0;
  double peak_torque_fraction = 0; // of the pull-out torque at that speed (stepper) or of stall (dc)
};

struct TuneMetrics {
  std::vector<ScenarioMetrics> nominal;  // per scenario, nominal plant
  double worst_settling_time_s = 0;      // over scenarios and robustness corners
  std::string worst_corner;
  double max_spectral_radius = 0;        // over robustness corners
  double gain_margin_db = 0;             // nominal, loop broken at the actuator input
  double phase_margin_deg = 0;
  double delay_margin_s = 0;
  double crossover_hz = 0;
  double noise_rms_step_rate_hz = 0;     // stepper; dc: RMS duty in percent
  double objective = 0;
  int iterations = 0;
  double tuning_time_s = 0;
};

// The SET_PID percentages of a run-time gain's tuned value the firmware
// accepts (upright/live_tuning_band.hpp).
struct GainBand {
  std::string gain;            // a CascadeGains field: speed_kp, speed_ki, angle_kp, angle_ki, angle_kd
  int low_percent = 0;
  int high_percent = 0;
};
// The run-time gains, in the order the design file lists their bands.
inline const char* const kRuntimeGainNames[] = {"speed_kp", "speed_ki", "angle_kp", "angle_ki", "angle_kd"};

struct DesignFile {
  std::string tool_version;
  std::string robot;
  std::string spec_path;
  std::string spec_sha256;
  CascadeGains gains;
  // Empty in a design tuned before bands existed: the whole proved range.
  std::vector<GainBand> live_tuning_bands;
  TuneMetrics metrics;
};

std::string design_file_yaml(const DesignFile& design);
void write_design_file(const std::string& path, const DesignFile& design);
// Throws upright::SpecError naming file:line:column on a malformed file.
DesignFile read_design_file(const std::string& path);

}  // namespace upright
