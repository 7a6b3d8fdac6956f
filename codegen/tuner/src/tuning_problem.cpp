// The tuner's objective and constraints for one set of gains.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "upright/actuator_laws.hpp"
#include "upright/controller_design.hpp"
#include "upright/fixed_point_plan.hpp"
#include "upright/tuner.hpp"

#include "upright/parallel_for.hpp"

namespace upright {

namespace {

// The linear model has no saturation and no sensor noise; the nonlinear
// plant overshoots a few percent more (MIL: 41 % where this model said 38 %,
// 40.8 % where it said 38 %).
// The tuner keeps this fraction of the wheel-speed and overshoot limits; of
// the torque it keeps kDesignTorqueFraction (upright/controller_design.hpp).
constexpr double kHeadroom = 0.95;

// The complementary filter starts from one accelerometer reading; its noise
// (MIL, DC robot: 0.28 deg = 1.8 sigma at 10 deg) moves the start of a
// recovery from a tilt, and a large recovery runs into the acceleration limit,
// so its overshoot follows the start (+5 points for those 0.28 deg). The
// requirements must hold for a start this many sigmas off either way.
constexpr double kSeedErrorSigmas = 3.0;

// Requirements of two runs of one scenario: the worse of each; the
// objective's ITAE: their mean.
ResponseMetrics worse_of(const ResponseMetrics& a, const ResponseMetrics& b) {
  ResponseMetrics w;
  w.settling_time_s = std::max(a.settling_time_s, b.settling_time_s);
  w.overshoot_fraction = std::max(a.overshoot_fraction, b.overshoot_fraction);
  w.peak_tilt_rad = std::max(a.peak_tilt_rad, b.peak_tilt_rad);
  w.peak_wheel_rad_s = std::max(a.peak_wheel_rad_s, b.peak_wheel_rad_s);
  w.peak_wheel_accel_rad_s2 = std::max(a.peak_wheel_accel_rad_s2, b.peak_wheel_accel_rad_s2);
  w.peak_tilt_setpoint_rad = std::max(a.peak_tilt_setpoint_rad, b.peak_tilt_setpoint_rad);
  w.peak_torque_N_m = std::max(a.peak_torque_N_m, b.peak_torque_N_m);
  w.peak_torque_fraction = std::max(a.peak_torque_fraction, b.peak_torque_fraction);
  w.late_excess = std::max(a.late_excess, b.late_excess);
  w.itae = 0.5 * (a.itae + b.itae);
  w.soft_exit_s = soft_exit_max_s({a.soft_exit_s, b.soft_exit_s});
  w.effort = 0.5 * (a.effort + b.effort);
  return w;
}

// Weight of the nominal soft settling time (ResponseMetrics::soft_exit_s,
// soft maximum over the scenarios) in the objective, per second. The bench's
// measure is the worst nominal settling time, which the ITAE optimum does
// not minimise: its push recovered in 2.3 s where 1.3 s was feasible. The
// ITAE stays in the objective (it orders designs of equal settling and
// shapes the corners' responses); a second of settling weighs as much as
// about the ITAE of the current designs.
constexpr double kSettlingWeight = 10.0;

}  // namespace

bool settles_by_objective(const RobotSpec& spec) { return spec.actuator.type == ActuatorType::stepper; }

TuningProblem::TuningProblem(const RobotSpec& spec, const TuneTargets& targets) : spec_(spec), targets_(targets) {
  for (const Corner& c : robustness_corners(spec)) plants_.push_back(make_loop_plant(c.spec, c.name));
}

// The generator's realisability as a result check: a bound / budget ratio
// over 1 misses a budget; capped, so that a design whose signal does not fit
// at all ranks as far infeasible rather than as not finite.
ConstraintValue fixed_point_check(const RobotSpec& spec, const ControllerDesign& design) {
  const fixedpoint::Realisability r = fixedpoint::realisability(spec, design);
  return {"fixed_point", std::min(r.worst_budget_ratio, 1e3) - 1, r.limiting};
}

namespace {

void add_value(DesignEvaluation& e, std::vector<ConstraintValue>& list, std::string name, double value,
               std::string detail) {
  if (!std::isfinite(value)) e.finite = false;
  list.push_back({std::move(name), value, std::move(detail)});
}

// A corner's loop: its spectral radius and each case's metrics.
struct CornerRun {
  double spectral_radius = 0;
  std::vector<ResponseMetrics> results;
};

// The largest value of a metric over the runs, and where.
struct Peak {
  double value = 0;
  std::string at;
  void track(double v, const std::string& where) {
    if (v > value) value = v, at = where;
  }
};

struct Peaks {
  Peak wheel, accel, setpoint, overshoot, torque;
};

// Every corner's loop on its own core (no shared state). A scenario released
// from a tilt runs twice, with the filter seeded kSeedErrorSigmas of
// accelerometer noise above and below the reading: the requirements hold for
// both, the objective takes their mean.
std::vector<CornerRun> run_corners(const std::vector<LoopPlant>& plants, const ControllerDesign& design,
                                   const RobotSpec& spec) {
  std::vector<CornerRun> runs(plants.size());
  parallel_for(plants.size(), 1, [&](size_t i) {
    const ClosedLoop loop(plants[i], design);
    const double seed_error = kSeedErrorSigmas * plants[i].accel_tilt_noise_rad;
    std::vector<SimulationCase> cases;
    for (const Scenario& sc : spec.requirements.scenarios) {
      if (sc.starts_balanced()) {
        cases.push_back({&sc, 0.0});
      } else {
        cases.push_back({&sc, seed_error});
        cases.push_back({&sc, -seed_error});
      }
    }
    runs[i] = {loop.spectral_radius(), loop.simulate_metrics(cases, spec)};
  });
  return runs;
}

// One corner's spectral radius and scenarios: its constraints, its share of
// the objective, the peaks; at the nominal corner the reported metrics and
// the soft exit times.
void add_corner(DesignEvaluation& e, const RobotSpec& spec, const TuneTargets& targets, const ControllerDesign& design,
                const LoopPlant& plant, const CornerRun& run, double corner_weight, bool nominal, Peaks& peaks,
                std::vector<double>& nominal_exits) {
  const auto& req = spec.requirements;
  const double settling_target_s = targets.settling_fraction * req.settling_time_s;
  const double rho = run.spectral_radius;
  e.metrics.max_spectral_radius = std::max(e.metrics.max_spectral_radius, rho);
  add_value(e, e.constraints, fmt::format("spectral_radius[{}]", plant.corner), (rho - req.max_spectral_radius) * 100,
            fmt::format("spectral radius {:.5f}, allowed {:.5f}", rho, req.max_spectral_radius));
  size_t next_case = 0;
  for (const Scenario& sc : req.scenarios) {
    ResponseMetrics m = run.results[next_case++];
    if (!sc.starts_balanced()) m = worse_of(m, run.results[next_case++]);
    const double excess = m.late_excess;
    const std::string where = fmt::format("{} @ {}", sc.name, plant.corner);
    add_value(e, e.result_checks, fmt::format("settling[{}]", where), m.settling_time_s - settling_target_s,
              fmt::format("settles in {:.3f} s, required {:.3f} s", m.settling_time_s, settling_target_s));
    if (m.settling_time_s > e.metrics.worst_settling_time_s) {
      e.metrics.worst_settling_time_s = m.settling_time_s;
      e.metrics.worst_corner = where;
    }
    if (nominal) nominal_exits.push_back(m.soft_exit_s);
    e.objective += corner_weight * m.itae / sc.duration_s;
    e.objective += 100.0 * std::max(0.0, excess - 0.5) * std::max(0.0, excess - 0.5);
    peaks.wheel.track(m.peak_wheel_rad_s, where);
    peaks.accel.track(m.peak_wheel_accel_rad_s2, where);
    peaks.setpoint.track(m.peak_tilt_setpoint_rad, where);
    peaks.overshoot.track(m.overshoot_fraction, where);
    peaks.torque.track(m.peak_torque_fraction, where);
    if (!nominal) continue;
    e.objective += 1e-3 * m.effort;
    e.metrics.nominal.push_back({sc.name, plant.corner, m.settling_time_s, m.overshoot_fraction, m.peak_tilt_rad,
                                 m.peak_wheel_rad_s * design.counts_per_rad, m.peak_wheel_accel_rad_s2,
                                 m.peak_torque_fraction});
  }
}

// The peaks against the actuator's and the set-point's limits, with headroom:
// the linear model has no saturation, the real loop does.
void add_limits(DesignEvaluation& e, const RobotSpec& spec, const TuneTargets& targets, const ControllerDesign& design,
                const Peaks& p) {
  const auto& req = spec.requirements;
  const double wheel_speed_limit = targets.wheel_speed_fraction * kHeadroom * design.max_wheel_speed_rad_s;
  const double overshoot_limit = targets.overshoot_fraction * kHeadroom * std::max(1e-9, req.max_overshoot_fraction);
  add_value(e, e.constraints, "wheel_speed", p.wheel.value / wheel_speed_limit - 1,
            fmt::format("peak wheel speed {:.1f} rad/s at {}, limit 90% of {:.1f}", p.wheel.value, p.wheel.at,
                        design.max_wheel_speed_rad_s));
  add_value(e, e.constraints, "wheel_accel", p.accel.value / design.max_wheel_accel_rad_s2 - 1,
            fmt::format("peak wheel acceleration {:.0f} rad/s^2 at {}, limit {:.0f}", p.accel.value, p.accel.at,
                        design.max_wheel_accel_rad_s2));
  add_value(e, e.constraints, "tilt_setpoint", p.setpoint.value / design.tilt_setpoint_limit_rad - 1,
            fmt::format("peak tilt set-point {:.2f} deg at {}, limit {:.2f}", degrees_from_radians(p.setpoint.value),
                        p.setpoint.at, degrees_from_radians(design.tilt_setpoint_limit_rad)));
  add_value(e, e.constraints, "overshoot", p.overshoot.value / overshoot_limit - 1,
            fmt::format("overshoot {:.0f}% at {}, allowed {:.0f}% ({:.0f}% of the spec's {:.0f}%)",
                        100 * p.overshoot.value, p.overshoot.at, 100 * overshoot_limit,
                        100 * targets.overshoot_fraction * kHeadroom, 100 * req.max_overshoot_fraction));
  const double torque_limit = targets.torque_fraction * (settles_by_objective(spec) ? kDesignTorqueFraction : 1.0);
  add_value(e, e.constraints, "torque", p.torque.value / torque_limit - 1,
            fmt::format("peak torque {:.0f}% of what the motor gives at that speed, at {}; limit {:.0f}%",
                        100 * p.torque.value, p.torque.at, 100 * torque_limit));
}

// The nominal loop's margins against the required ones.
void add_margins(DesignEvaluation& e, const RobotSpec& spec, const ClosedLoop& nominal) {
  const auto& req = spec.requirements;
  const LoopMargins mg = nominal.margins();
  e.metrics.gain_margin_db = mg.gain_margin_db;
  e.metrics.phase_margin_deg = mg.phase_margin_deg;
  e.metrics.delay_margin_s = mg.delay_margin_s;
  e.metrics.crossover_hz = mg.crossover_hz;
  add_value(e, e.constraints, "gain_margin", 1 - mg.gain_margin_db / std::max(1e-9, req.min_gain_margin_db),
            fmt::format("gain margin {:.2f} dB, required {:.2f}", mg.gain_margin_db, req.min_gain_margin_db));
  const double min_phase_deg = degrees_from_radians(req.min_phase_margin_rad);
  add_value(e, e.constraints, "phase_margin", 1 - mg.phase_margin_deg / std::max(1e-9, min_phase_deg),
            fmt::format("phase margin {:.1f} deg, required {:.1f}", mg.phase_margin_deg, min_phase_deg));
  add_value(e, e.constraints, "delay_margin", 1 - mg.delay_margin_s / std::max(1e-9, req.min_delay_margin_s),
            fmt::format("delay margin {:.2f} ms, required {:.2f}", 1e3 * mg.delay_margin_s, 1e3 * req.min_delay_margin_s));
}

// Sensor noise through the nominal loop, as a step-rate (or duty) RMS, and
// its share of the objective.
void add_noise(DesignEvaluation& e, const RobotSpec& spec, const ControllerDesign& design, const ClosedLoop& nominal) {
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  const auto& imu = spec.imu;
  const double bandwidth_hz = 0.5 * imu.sample_rate_hz;
  const double gyro_sigma = imu.gyro_noise_density_rad_s_per_sqrt_hz * std::sqrt(bandwidth_hz);
  const double accel_sigma = imu.accel_noise_density_m_s2_per_sqrt_hz * std::sqrt(bandwidth_hz) / standard_gravity_m_s2;
  const double rms = nominal.noise_rms_wheel_rad_s(gyro_sigma, accel_sigma);
  e.metrics.noise_rms_step_rate_hz = stepper ? rms * design.counts_per_rad : 100 * rms;
  const double rms_scale = stepper ? 0.01 * design.max_wheel_speed_rad_s : 0.01;
  e.objective += 0.1 * (rms / rms_scale) * (rms / rms_scale);
}

}  // namespace

DesignEvaluation TuningProblem::evaluate(const CascadeGains& gains) const {
  DesignEvaluation e;
  const ControllerDesign design = make_controller_design(spec_, gains);
  const std::vector<CornerRun> runs = run_corners(plants_, design, spec_);
  Peaks peaks;
  std::vector<double> nominal_exits;
  for (size_t i = 0; i < plants_.size(); ++i) {
    const bool nominal = i == 0;
    const double weight = nominal ? 1.0 : 0.5 / (plants_.size() - 1);
    add_corner(e, spec_, targets_, design, plants_[i], runs[i], weight, nominal, peaks, nominal_exits);
  }
  if (settles_by_objective(spec_)) e.objective += kSettlingWeight * soft_exit_max_s(nominal_exits);
  add_limits(e, spec_, targets_, design, peaks);
  const ClosedLoop nominal(plants_.front(), design);
  add_margins(e, spec_, nominal);
  add_noise(e, spec_, design, nominal);
  if (!std::isfinite(e.objective)) e.finite = false;
  e.metrics.objective = e.objective;
  e.result_checks.push_back(fixed_point_check(spec_, design));
  return e;
}

}  // namespace upright
