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

// A number of the file: its key, where it lives in `Record`, and the
// bounds it is read with. The tables below give the keys' order in the file.
template <class Record>
struct NumberField {
  const char* key;
  double Record::*member;
  yaml::Bounds bounds;
};

const NumberField<CascadeGains> kGainFields[] = {
    {"filter_time_constant_s", &CascadeGains::filter_time_constant_s, yaml::Bounds::positive()},
    {"rate_lowpass_hz", &CascadeGains::rate_lowpass_hz, yaml::Bounds::positive()},
    {"speed_kp", &CascadeGains::speed_kp, {}},
    {"speed_ki", &CascadeGains::speed_ki, {}},
    {"angle_kp", &CascadeGains::angle_kp, {}},
    {"angle_ki", &CascadeGains::angle_ki, {}},
    {"angle_kd", &CascadeGains::angle_kd, {}},
    {"wheel_speed_lowpass_hz", &CascadeGains::wheel_speed_lowpass_hz, yaml::Bounds::positive()},
    {"motor_kp", &CascadeGains::motor_kp, {}},
    {"motor_ki", &CascadeGains::motor_ki, {}},
    {"motor_kd", &CascadeGains::motor_kd, {}},
};

// After the scenario's and the corner's names.
const NumberField<ScenarioMetrics> kScenarioMetricFields[] = {
    {"settling_time_s", &ScenarioMetrics::settling_time_s, {}},
    {"overshoot_fraction", &ScenarioMetrics::overshoot_fraction, {}},
    {"peak_tilt_rad", &ScenarioMetrics::peak_tilt_rad, {}},
    {"peak_step_rate_hz", &ScenarioMetrics::peak_step_rate_hz, {}},
    {"peak_wheel_accel_rad_s2", &ScenarioMetrics::peak_wheel_accel_rad_s2, {}},
    {"peak_torque_fraction", &ScenarioMetrics::peak_torque_fraction, {}},
};

template <class Record, std::size_t count>
void emit_fields(YAML::Emitter& out, const NumberField<Record> (&fields)[count], const Record& record) {
  for (const NumberField<Record>& f : fields) emit(out, f.key, record.*f.member);
}

template <class Record, std::size_t count>
void read_fields(yaml::Mapping& m, const NumberField<Record> (&fields)[count], Record& record) {
  const yaml::Unit si{1.0};
  for (const NumberField<Record>& f : fields) record.*f.member = m.number(f.key, si, f.bounds);
}

void emit_gains(YAML::Emitter& out, const CascadeGains& g) {
  out << YAML::Key << "gains" << YAML::Value << YAML::BeginMap;
  emit_fields(out, kGainFields, g);
  out << YAML::EndMap;
}

void emit_bands(YAML::Emitter& out, const std::vector<GainBand>& bands) {
  if (bands.empty()) return;
  out << YAML::Key << "live_tuning_band_percent" << YAML::Value << YAML::BeginMap;
  for (const GainBand& b : bands)
    out << YAML::Key << b.gain << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "low" << YAML::Value
        << b.low_percent << YAML::Key << "high" << YAML::Value << b.high_percent << YAML::EndMap;
  out << YAML::EndMap;
}

void emit_metrics(YAML::Emitter& out, const TuneMetrics& m) {
  out << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "nominal" << YAML::Value << YAML::BeginSeq;
  for (const ScenarioMetrics& s : m.nominal) {
    out << YAML::BeginMap;
    out << YAML::Key << "scenario" << YAML::Value << s.scenario;
    out << YAML::Key << "corner" << YAML::Value << s.corner;
    emit_fields(out, kScenarioMetricFields, s);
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
  CascadeGains g;
  read_fields(m, kGainFields, g);
  return g;
}

std::vector<GainBand> read_bands(yaml::Mapping m) {
  std::vector<GainBand> bands;
  for (const char* name : kRuntimeGainNames) {
    yaml::Mapping b = m.mapping(name);
    GainBand band{name, b.integer("low", yaml::Bounds::between(0, 255)), b.integer("high", yaml::Bounds::between(0, 255))};
    if (band.low_percent > 100 || band.high_percent < 100) m.error(name, "the band must hold 100 (the tuned value)");
    bands.push_back(band);
  }
  return bands;
}

TuneMetrics read_metrics(yaml::Mapping m) {
  const yaml::Unit si{1.0};
  TuneMetrics t;
  for (yaml::Mapping& s : m.list_of_mappings("nominal")) {
    ScenarioMetrics x;
    x.scenario = s.text("scenario");
    x.corner = s.text("corner");
    read_fields(s, kScenarioMetricFields, x);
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
  emit_bands(out, d.live_tuning_bands);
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
    if (top.has("live_tuning_band_percent")) d.live_tuning_bands = read_bands(top.mapping("live_tuning_band_percent"));
    d.metrics = read_metrics(top.mapping("metrics"));
  }
  if (!diags.empty()) throw SpecError(diags.sorted());
  return d;
}

}  // namespace upright
