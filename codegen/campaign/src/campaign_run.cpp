#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <ctime>
#include <random>

#include "upright/campaign.hpp"
#include "upright/file_io.hpp"
#include "upright/physical_constants.hpp"
#include "upright/pil_board.hpp"
#include "upright/pil_outcome.hpp"
#include "upright/verify.hpp"

namespace upright::campaign {

namespace {

// MPU6050 datasheet (PS-MPU-6000A rev 3.4): gyro zero-rate output +-20 deg/s
// at 25 C; accelerometer zero-g output +-80 mg on x and y, +-100 mg on z.
constexpr double kGyroZeroRateTolerance_deg_s = 20;
constexpr double kAccelZeroGTolerance_mg[3] = {80, 80, 100};

// A generator of its own for each run, seeded by the campaign's seed and
// the run's id through a splitmix64 step (neighbouring ids give unrelated
// streams).
std::mt19937_64 run_generator(std::uint64_t seed, int id) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(id) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return std::mt19937_64(z ^ (z >> 31));
}

double process_cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// The failure text as a JSON string's contents.
std::string json_text(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '"' || c == '\\' ? '\'' : c == '\n' ? ' ' : c;
  return out;
}

}  // namespace

RunDraw draw_run(const RobotSpec& spec, std::uint64_t seed, int id, double spread, ImuBiasDraw biases) {
  std::mt19937_64 g = run_generator(seed, id);
  auto uniform = [&g](double half_width) { return std::uniform_real_distribution<double>(-half_width, half_width)(g); };
  const RobustnessSpec& r = spec.requirements.robustness;
  RunDraw d;
  d.id = id;
  d.mass_fraction = uniform(spread * r.mass_fraction);
  d.com_height_fraction = uniform(spread * r.com_height_fraction);
  d.inertia_fraction = uniform(spread * r.inertia_fraction);
  for (int axis = 0; axis < 3; ++axis) {
    const double gyro = uniform(radians_from_degrees(kGyroZeroRateTolerance_deg_s));
    const double accel = uniform(1e-3 * standard_gravity_m_s2 * kAccelZeroGTolerance_mg[axis]);
    d.gyro_bias_rad_s[axis] = biases == ImuBiasDraw::datasheet ? gyro : spec.imu.gyro_bias_rad_s[axis];
    d.accel_bias_m_s2[axis] = biases == ImuBiasDraw::datasheet ? accel : spec.imu.accel_bias_m_s2[axis];
  }
  d.sensor_seed = g();
  // The trial, one of the spec's two kinds: a recovery from a tilt, or a
  // push given to a balancing robot at a random time in its second second;
  // either way, between half and all of the largest the spec's scenarios ask
  // for (its overshoot is relative to the start, which a tiny one would make
  // meaningless).
  double tilt = 0, push = 0;
  for (const Scenario& s : spec.requirements.scenarios) {
    tilt = std::max(tilt, std::fabs(s.initial_tilt_rad));
    push = std::max(push, std::fabs(s.push_N_s));
  }
  const bool pushed = push > 0 && (tilt == 0 || std::uniform_int_distribution<int>(0, 1)(g) == 1);
  const double size = std::uniform_real_distribution<double>(0.5, 1.0)(g);
  const double sign = std::uniform_int_distribution<int>(0, 1)(g) == 1 ? 1.0 : -1.0;
  d.initial_tilt_rad = pushed ? 0 : sign * size * tilt;
  d.push_N_s = pushed ? sign * size * push : 0;
  d.push_at_s = pushed ? 1.0 + std::uniform_real_distribution<double>(0, 1)(g) : 0;
  return d;
}

RobotSpec drawn_plant(const RobotSpec& spec, const RunDraw& d) {
  RobotSpec p = spec;
  p.body.mass_kg *= 1 + d.mass_fraction;
  p.body.com_height_m *= 1 + d.com_height_fraction;
  p.body.pitch_inertia_kg_m2 *= 1 + d.inertia_fraction;
  p.body.roll_inertia_kg_m2 *= 1 + d.inertia_fraction;
  p.body.yaw_inertia_kg_m2 *= 1 + d.inertia_fraction;
  p.imu.gyro_bias_rad_s = d.gyro_bias_rad_s;
  p.imu.accel_bias_m_s2 = d.accel_bias_m_s2;
  return p;
}

Scenario drawn_scenario(const RobotSpec& spec, const RunDraw& d) {
  Scenario s;
  s.name = fmt::format("campaign run {}", d.id);
  s.initial_tilt_rad = d.initial_tilt_rad;
  s.push_N_s = d.push_N_s;
  s.push_at_s = d.push_at_s;
  s.duration_s = std::max(spec.requirements.settling_time_s + d.push_at_s + 1.0, 4.0);
  return s;
}

RunResult run_one(const RobotSpec& spec, const ControllerDesign& design, const RunDraw& draw, verify::MilRun* trace) {
  const double started = process_cpu_s();
  const RobotSpec plant = drawn_plant(spec, draw);
  const Scenario scenario = drawn_scenario(spec, draw);
  verify::ReferenceLoopController controller(design);
  verify::MilOptions options;
  options.sensor_seed = draw.sensor_seed;
  const verify::MilRun run = verify::run_mil(plant, scenario, controller, options, fmt::format("run {}", draw.id));
  RunResult r;
  r.draw = draw;
  r.settling_time_s = run.metrics.settling_time_s;
  r.peak_tilt_rad = run.metrics.peak_tilt_rad;
  r.status = RunStatus::passed;
  for (const verify::RequirementCheck& c : verify::check_requirements(run.metrics, spec))
    if (!c.passed) {
      r.status = RunStatus::failed;
      r.failure += (r.failure.empty() ? "" : "; ") + c.text;
    }
  r.cpu_s = process_cpu_s() - started;
  if (trace) *trace = run;
  return r;
}

RunResult run_one_on_pil(const RobotSpec& spec, const std::string& firmware_elf, const RunDraw& draw) {
  const double started = process_cpu_s();
  // Held at the tilt until the firmware arms (about 1.6 s), then on its own;
  // a push comes in the second second after that.
  constexpr double kArmedBy_s = 2.2;
  PilOptions o;
  o.initial_tilt_rad = draw.initial_tilt_rad;
  o.hand.hold = true;
  o.sensor_seed = draw.sensor_seed;
  o.push_N_s = draw.push_N_s;
  o.push_at_s = draw.push_N_s != 0 ? kArmedBy_s + draw.push_at_s : 0;
  o.seconds = kArmedBy_s + draw.push_at_s + spec.requirements.settling_time_s + 1.0;
  o.stop_when_fallen = true;
  for (double t = 0.05; t < o.seconds; t += 0.1) o.uart.push_back({t, msp_request(101)});  // STATUS, as EZ-GUI polls it
  const PilRun run = run_pil(drawn_plant(spec, draw), firmware_elf, o);
  const faults::PilOutcome outcome = faults::pil_outcome(run, spec);
  // Settled: |tilt| within the band from the settling time after the trial's
  // event on (the release for a tilt, the push for a push) to the run's end.
  const double event_s = draw.push_N_s != 0 ? o.push_at_s : outcome.free_from_s;
  const double settled_from_s = event_s + spec.requirements.settling_time_s;
  RunResult r;
  r.draw = draw;
  double late_tilt = 0, last_outside = event_s;
  for (const PilSample& s : run.trajectory) {
    if (outcome.free_from_s < 0 || s.avr_time_s < event_s) continue;
    const double tilt = std::fabs(s.tilt_rad);
    r.peak_tilt_rad = std::max(r.peak_tilt_rad, tilt);
    if (tilt > spec.requirements.settling_band_rad) last_outside = s.avr_time_s;
    if (s.avr_time_s >= settled_from_s) late_tilt = std::max(late_tilt, tilt);
  }
  r.settling_time_s = last_outside - event_s;
  const bool armed = outcome.armed_at_s > 0;
  const bool settled = late_tilt <= spec.requirements.settling_band_rad;
  r.status = armed && !run.fallen && settled ? RunStatus::passed : RunStatus::failed;
  if (!armed) r.failure = fmt::format("never armed (fault {})", outcome.last_status.fault);
  else if (run.fallen) r.failure = fmt::format("fell at {:.2f} s", run.fallen_at_s);
  else if (!settled)
    r.failure = fmt::format("settling: |tilt| up to {:.2f} deg from {:.1f} s after the {} (band {:.2f})",
                            degrees_from_radians(late_tilt), spec.requirements.settling_time_s,
                            draw.push_N_s != 0 ? "push" : "release", degrees_from_radians(spec.requirements.settling_band_rad));
  r.cpu_s = process_cpu_s() - started;
  return r;
}

const char* status_name(RunStatus s) {
  return s == RunStatus::passed ? "passed" : s == RunStatus::failed ? "failed" : "crashed";
}
const char* bias_draw_name(ImuBiasDraw b) { return b == ImuBiasDraw::datasheet ? "datasheet" : "spec"; }
const char* level_name(CampaignLevel l) { return l == CampaignLevel::pil ? "pil" : "mil"; }

std::filesystem::path result_path(const std::filesystem::path& out_dir, int id) {
  return out_dir / "runs" / fmt::format("{:06d}.json", id);
}

void write_result(const std::filesystem::path& out_dir, const RunResult& r) {
  std::filesystem::create_directories(out_dir / "runs");
  const RunDraw& d = r.draw;
  const std::string json = fmt::format(
      "{{\"id\": {}, \"status\": \"{}\", \"failure\": \"{}\", \"settling_time_s\": {}, \"peak_tilt_rad\": {}, "
      "\"cpu_s\": {}, \"mass_fraction\": {}, \"com_height_fraction\": {}, \"inertia_fraction\": {}, "
      "\"gyro_bias_rad_s\": [{}, {}, {}], \"accel_bias_m_s2\": [{}, {}, {}], \"sensor_seed\": {}, "
      "\"initial_tilt_rad\": {}, \"push_N_s\": {}, \"push_at_s\": {}}}\n",
      d.id, status_name(r.status), json_text(r.failure), r.settling_time_s, r.peak_tilt_rad, r.cpu_s, d.mass_fraction,
      d.com_height_fraction, d.inertia_fraction, d.gyro_bias_rad_s[0], d.gyro_bias_rad_s[1], d.gyro_bias_rad_s[2],
      d.accel_bias_m_s2[0], d.accel_bias_m_s2[1], d.accel_bias_m_s2[2], d.sensor_seed, d.initial_tilt_rad, d.push_N_s,
      d.push_at_s);
  write_file_atomically(result_path(out_dir, r.draw.id).string(), json);
}

std::optional<RunResult> read_result(const std::filesystem::path& out_dir, int id) {
  const std::filesystem::path path = result_path(out_dir, id);
  if (!std::filesystem::exists(path)) return std::nullopt;
  try {
    const YAML::Node n = YAML::LoadFile(path.string());
    RunResult r;
    RunDraw& d = r.draw;
    d.id = n["id"].as<int>();
    const std::string status = n["status"].as<std::string>();
    r.status = status == "passed" ? RunStatus::passed : status == "failed" ? RunStatus::failed : RunStatus::crashed;
    r.failure = n["failure"].as<std::string>();
    r.settling_time_s = n["settling_time_s"].as<double>();
    r.peak_tilt_rad = n["peak_tilt_rad"].as<double>();
    r.cpu_s = n["cpu_s"].as<double>();
    d.mass_fraction = n["mass_fraction"].as<double>();
    d.com_height_fraction = n["com_height_fraction"].as<double>();
    d.inertia_fraction = n["inertia_fraction"].as<double>();
    for (int a = 0; a < 3; ++a) {
      d.gyro_bias_rad_s[a] = n["gyro_bias_rad_s"][a].as<double>();
      d.accel_bias_m_s2[a] = n["accel_bias_m_s2"][a].as<double>();
    }
    d.sensor_seed = n["sensor_seed"].as<std::uint64_t>();
    d.initial_tilt_rad = n["initial_tilt_rad"].as<double>();
    d.push_N_s = n["push_N_s"].as<double>();
    d.push_at_s = n["push_at_s"].as<double>();
    return d.id == id ? std::optional<RunResult>(r) : std::nullopt;
  } catch (const YAML::Exception&) {
    return std::nullopt;  // not one of ours, or damaged: run it again
  }
}

Interval wilson_95(std::size_t passed, std::size_t runs) {
  if (runs == 0) return {0, 1};
  const double z = 1.959963984540054, n = static_cast<double>(runs), p = passed / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace upright::campaign
