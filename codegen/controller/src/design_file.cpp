#include "upright/design_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "upright/file_io.hpp"
#include "upright/spec_loader.hpp"
#include "upright/yaml_reader.hpp"

namespace upright {

namespace {

// Shortest text that reads back to the same double.
std::string number(double v) { return fmt::format("{}", v); }

void emit(YAML::Emitter& out, const char* key, double v) { out << YAML::Key << key << YAML::Value << number(v); }

void emit_gains(YAML::Emitter& out, const CascadeGains& g) {
  out << YAML::Key << "gains" << YAML::Value << YAML::BeginMap;
  emit(out, "filter_time_constant_s", g.filter_time_constant_s);
  emit(out, "rate_lowpass_hz", g.rate_lowpass_hz);
  emit(out, "speed_kp", g.speed_kp);
  emit(out, "speed_ki", g.speed_ki);
  emit(out, "angle_kp", g.angle_kp);
  emit(out, "angle_ki", g.angle_ki);
  emit(out, "angle_kd", g.angle_kd);
  emit(out, "wheel_speed_lowpass_hz", g.wheel_speed_lowpass_hz);
  emit(out, "motor_kp", g.motor_kp);
  emit(out, "motor_ki", g.motor_ki);
  emit(out, "motor_kd", g.motor_kd);
  out << YAML::EndMap;
}

void emit_metrics(YAML::Emitter& out, const TuneMetrics& m) {
  out << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "nominal" << YAML::Value << YAML::BeginSeq;
  for (const ScenarioMetrics& s : m.nominal) {
    out << YAML::BeginMap;
    out << YAML::Key << "scenario" << YAML::Value << s.scenario;
    out << YAML::Key << "corner" << YAML::Value << s.corner;
    emit(out, "settling_time_s", s.settling_time_s);
    emit(out, "overshoot_fraction", s.overshoot_fraction);
    emit(out, "peak_tilt_rad", s.peak_tilt_rad);
    emit(out, "peak_step_rate_hz", s.peak_step_rate_hz);
    emit(out, "peak_wheel_accel_rad_s2", s.peak_wheel_accel_rad_s2);
    emit(out, "peak_torque_fraction", s.peak_torque_fraction);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  emit(out, "worst_settling_time_s", m.worst_settling_time_s);
  out << YAML::Key << "worst_corner" << YAML::Value << m.worst_corner;
  emit(out, "max_spectral_radius", m.max_spectral_radius);
  emit(out, "gain_margin_db", m.gain_margin_db);
  emit(out, "phase_margin_deg", m.phase_margin_deg);
  emit(out, "delay_margin_s", m.delay_margin_s);
  emit(out, "crossover_hz", m.crossover_hz);
  emit(out, "noise_rms_step_rate_hz", m.noise_rms_step_rate_hz);
  emit(out, "objective", m.objective);
  out << YAML::Key << "iterations" << YAML::Value << m.iterations;
  // No tuning time: the file (and the hashes of the code generated from it)
  // must be the same for the same spec; `upright tune` prints the time.
  out << YAML::EndMap;
}

CascadeGains read_gains(yaml::Mapping m) {
  const yaml::Unit si{1.0};
  CascadeGains g;
  g.filter_time_constant_s = m.number("filter_time_constant_s", si, yaml::Bounds::positive());
  g.rate_lowpass_hz = m.number("rate_lowpass_hz", si, yaml::Bounds::positive());
  g.speed_kp = m.number("speed_kp", si);
  g.speed_ki = m.number("speed_ki", si);
  g.angle_kp = m.number("angle_kp", si);
  g.angle_ki = m.number("angle_ki", si);
  g.angle_kd = m.number("angle_kd", si);
  g.wheel_speed_lowpass_hz = m.number("wheel_speed_lowpass_hz", si, yaml::Bounds::positive());
  g.motor_kp = m.number("motor_kp", si);
  g.motor_ki = m.number("motor_ki", si);
  g.motor_kd = m.number("motor_kd", si);
  return g;
}

TuneMetrics read_metrics(yaml::Mapping m) {
  const yaml::Unit si{1.0};
  TuneMetrics t;
  for (yaml::Mapping& s : m.list_of_mappings("nominal")) {
    ScenarioMetrics x;
    x.scenario = s.text("scenario");
    x.corner = s.text("corner");
    x.settling_time_s = s.number("settling_time_s", si);
    x.overshoot_fraction = s.number("overshoot_fraction", si);
    x.peak_tilt_rad = s.number("peak_tilt_rad", si);
    x.peak_step_rate_hz = s.number("peak_step_rate_hz", si);
    x.peak_wheel_accel_rad_s2 = s.number("peak_wheel_accel_rad_s2", si);
    x.peak_torque_fraction = s.number("peak_torque_fraction", si);
    t.nominal.push_back(x);
  }
  t.worst_settling_time_s = m.number("worst_settling_time_s", si);
  t.worst_corner = m.text("worst_corner");
  t.max_spectral_radius = m.number("max_spectral_radius", si);
  t.gain_margin_db = m.number("gain_margin_db", si);
  t.phase_margin_deg = m.number("phase_margin_deg", si);
  t.delay_margin_s = m.number("delay_margin_s", si);
  t.crossover_hz = m.number("crossover_hz", si);
  t.noise_rms_step_rate_hz = m.number("noise_rms_step_rate_hz", si);
  t.objective = m.number("objective", si);
  t.iterations = m.integer("iterations");
  return t;
}

}  // namespace

std::string design_file_yaml(const DesignFile& d) {
  YAML::Emitter out;
  out << YAML::Comment("Tuned by `upright tune`; read by `upright generate`. Do not edit: retune instead.");
  out << YAML::BeginMap;
  out << YAML::Key << "tool_version" << YAML::Value << d.tool_version;
  out << YAML::Key << "robot" << YAML::Value << d.robot;
  out << YAML::Key << "spec_path" << YAML::Value << d.spec_path;
  out << YAML::Key << "spec_sha256" << YAML::Value << d.spec_sha256;
  emit_gains(out, d.gains);
  emit_metrics(out, d.metrics);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void write_design_file(const std::string& path, const DesignFile& design) {
  write_file_atomically(path, design_file_yaml(design));
}

DesignFile read_design_file(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::runtime_error&) {
    throw SpecError({SpecDiagnostic{path, 0, 0, "", "cannot open the design file (run `upright tune` first)"}});
  }
  yaml::Diagnostics diags(path);
  const YAML::Node root = yaml::load(text, diags);
  DesignFile d;
  {
    yaml::Mapping top(diags, root, "", YAML::Mark());
    d.tool_version = top.text("tool_version");
    d.robot = top.text("robot");
    d.spec_path = top.text("spec_path");
    d.spec_sha256 = top.text("spec_sha256");
    d.gains = read_gains(top.mapping("gains"));
    d.metrics = read_metrics(top.mapping("metrics"));
  }
  if (!diags.empty()) throw SpecError(diags.sorted());
  return d;
}

}  // namespace upright
