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

TuningProblem::TuningProblem(const RobotSpec& spec) : spec_(spec) {
  for (const Corner& c : robustness_corners(spec)) plants_.push_back(make_loop_plant(c.spec, c.name));
}

// The generator's realisability as a result check: a bound / budget ratio
// over 1 misses a budget; capped, so that a design whose signal does not fit
// at all ranks as far infeasible rather than as not finite.
ConstraintValue fixed_point_check(const RobotSpec& spec, const ControllerDesign& design) {
  const fixedpoint::Realisability r = fixedpoint::realisability(spec, design);
  return {"fixed_point", std::min(r.worst_budget_ratio, 1e3) - 1, r.limiting};
}

DesignEvaluation TuningProblem::evaluate(const CascadeGains& gains) const {
  DesignEvaluation e;
  const auto& req = spec_.requirements;
  const bool stepper = spec_.actuator.type == ActuatorType::stepper;
  const ControllerDesign design = make_controller_design(spec_, gains);
  auto add = [&e](std::vector<ConstraintValue>& list, std::string name, double value, std::string detail) {
    if (!std::isfinite(value)) e.finite = false;
    list.push_back({std::move(name), value, std::move(detail)});
  };
  std::vector<double> nominal_exits;
  double peak_wheel = 0, peak_accel = 0, peak_setpoint = 0, torque_ratio = 0, overshoot = 0;
  std::string wheel_at, accel_at, setpoint_at, torque_at, overshoot_at;
  // Each corner's loop on its own core (no shared state); summed in corner order below.
  struct CornerRun {
    double spectral_radius = 0;
    std::vector<ResponseMetrics> results;
  };
  std::vector<CornerRun> runs(plants_.size());
  // A scenario released from a tilt runs twice, with the filter seeded
  // kSeedErrorSigmas of accelerometer noise above and below the reading:
  // the requirements hold for both, the objective takes their mean.
  parallel_for(plants_.size(), 1, [&](size_t i) {
    const ClosedLoop loop(plants_[i], design);
    const double seed_error = kSeedErrorSigmas * plants_[i].accel_tilt_noise_rad;
    std::vector<SimulationCase> cases;
    for (const Scenario& sc : req.scenarios) {
      if (sc.starts_balanced()) {
        cases.push_back({&sc, 0.0});
      } else {
        cases.push_back({&sc, seed_error});
        cases.push_back({&sc, -seed_error});
      }
    }
    runs[i] = {loop.spectral_radius(), loop.simulate_metrics(cases, spec_)};
  });
  for (size_t i = 0; i < plants_.size(); ++i) {
    const LoopPlant& plant = plants_[i];
    const bool nominal = i == 0;
    const double rho = runs[i].spectral_radius;
    e.metrics.max_spectral_radius = std::max(e.metrics.max_spectral_radius, rho);
    add(e.constraints, fmt::format("spectral_radius[{}]", plant.corner), (rho - req.max_spectral_radius) * 100,
        fmt::format("spectral radius {:.5f}, allowed {:.5f}", rho, req.max_spectral_radius));
    const std::vector<ResponseMetrics>& results = runs[i].results;
    size_t next_case = 0;
    for (const Scenario& sc : req.scenarios) {
      ResponseMetrics m = results[next_case++];
      if (!sc.starts_balanced()) m = worse_of(m, results[next_case++]);
      const double excess = m.late_excess;
      const std::string where = fmt::format("{} @ {}", sc.name, plant.corner);
      add(e.result_checks, fmt::format("settling[{}]", where), m.settling_time_s - req.settling_time_s,
          fmt::format("settles in {:.3f} s, required {:.3f} s", m.settling_time_s, req.settling_time_s));
      if (m.settling_time_s > e.metrics.worst_settling_time_s) {
        e.metrics.worst_settling_time_s = m.settling_time_s;
        e.metrics.worst_corner = where;
      }
      if (nominal) nominal_exits.push_back(m.soft_exit_s);
      e.objective += (nominal ? 1.0 : 0.5 / (plants_.size() - 1)) * m.itae / sc.duration_s;
      e.objective += 100.0 * std::max(0.0, excess - 0.5) * std::max(0.0, excess - 0.5);
      auto track = [&where](double value, double& peak, std::string& at) {
        if (value > peak) peak = value, at = where;
      };
      track(m.peak_wheel_rad_s, peak_wheel, wheel_at);
      track(m.peak_wheel_accel_rad_s2, peak_accel, accel_at);
      track(m.peak_tilt_setpoint_rad, peak_setpoint, setpoint_at);
      track(m.overshoot_fraction, overshoot, overshoot_at);
      track(m.peak_torque_fraction, torque_ratio, torque_at);
      if (nominal) {
        e.objective += 1e-3 * m.effort;
        ScenarioMetrics s;
        s.scenario = sc.name;
        s.corner = plant.corner;
        s.settling_time_s = m.settling_time_s;
        s.overshoot_fraction = m.overshoot_fraction;
        s.peak_tilt_rad = m.peak_tilt_rad;
        s.peak_step_rate_hz = m.peak_wheel_rad_s * design.counts_per_rad;
        s.peak_wheel_accel_rad_s2 = m.peak_wheel_accel_rad_s2;
        s.peak_torque_fraction = m.peak_torque_fraction;
        e.metrics.nominal.push_back(s);
      }
    }
  }
  if (settles_by_objective(spec_)) e.objective += kSettlingWeight * soft_exit_max_s(nominal_exits);
  // Headroom: the linear model has no saturation, the real loop does.
  add(e.constraints, "wheel_speed", peak_wheel / (kHeadroom * design.max_wheel_speed_rad_s) - 1,
      fmt::format("peak wheel speed {:.1f} rad/s at {}, limit 90% of {:.1f}", peak_wheel, wheel_at,
                  design.max_wheel_speed_rad_s));
  add(e.constraints, "wheel_accel", peak_accel / design.max_wheel_accel_rad_s2 - 1,
      fmt::format("peak wheel acceleration {:.0f} rad/s^2 at {}, limit {:.0f}", peak_accel, accel_at,
                  design.max_wheel_accel_rad_s2));
  add(e.constraints, "tilt_setpoint", peak_setpoint / design.tilt_setpoint_limit_rad - 1,
      fmt::format("peak tilt set-point {:.2f} deg at {}, limit {:.2f}", degrees_from_radians(peak_setpoint), setpoint_at,
                  degrees_from_radians(design.tilt_setpoint_limit_rad)));
  add(e.constraints, "overshoot", overshoot / (kHeadroom * std::max(1e-9, req.max_overshoot_fraction)) - 1,
      fmt::format("overshoot {:.0f}% at {}, allowed {:.0f}% ({:.0f}% of the spec's {:.0f}%)", 100 * overshoot,
                  overshoot_at, 100 * kHeadroom * req.max_overshoot_fraction, 100 * kHeadroom,
                  100 * req.max_overshoot_fraction));
  const double torque_limit = settles_by_objective(spec_) ? kDesignTorqueFraction : 1.0;
  add(e.constraints, "torque", torque_ratio / torque_limit - 1,
      fmt::format("peak torque {:.0f}% of what the motor gives at that speed, at {}; limit {:.0f}%", 100 * torque_ratio,
                  torque_at, 100 * torque_limit));
  const ClosedLoop nominal(plants_.front(), design);
  const LoopMargins mg = nominal.margins();
  e.metrics.gain_margin_db = mg.gain_margin_db;
  e.metrics.phase_margin_deg = mg.phase_margin_deg;
  e.metrics.delay_margin_s = mg.delay_margin_s;
  e.metrics.crossover_hz = mg.crossover_hz;
  add(e.constraints, "gain_margin", 1 - mg.gain_margin_db / std::max(1e-9, req.min_gain_margin_db),
      fmt::format("gain margin {:.2f} dB, required {:.2f}", mg.gain_margin_db, req.min_gain_margin_db));
  add(e.constraints, "phase_margin", 1 - mg.phase_margin_deg / std::max(1e-9, degrees_from_radians(req.min_phase_margin_rad)),
      fmt::format("phase margin {:.1f} deg, required {:.1f}", mg.phase_margin_deg, degrees_from_radians(req.min_phase_margin_rad)));
  add(e.constraints, "delay_margin", 1 - mg.delay_margin_s / std::max(1e-9, req.min_delay_margin_s),
      fmt::format("delay margin {:.2f} ms, required {:.2f}", 1e3 * mg.delay_margin_s, 1e3 * req.min_delay_margin_s));
  // Sensor noise through the loop, as a step-rate (or duty) RMS.
  const auto& imu = spec_.imu;
  const double bandwidth_hz = 0.5 * imu.sample_rate_hz;
  const double gyro_sigma = imu.gyro_noise_density_rad_s_per_sqrt_hz * std::sqrt(bandwidth_hz);
  const double accel_sigma = imu.accel_noise_density_m_s2_per_sqrt_hz * std::sqrt(bandwidth_hz) / standard_gravity_m_s2;
  const double rms = nominal.noise_rms_wheel_rad_s(gyro_sigma, accel_sigma);
  e.metrics.noise_rms_step_rate_hz = stepper ? rms * design.counts_per_rad : 100 * rms;
  const double rms_scale = stepper ? 0.01 * design.max_wheel_speed_rad_s : 0.01;
  e.objective += 0.1 * (rms / rms_scale) * (rms / rms_scale);
  if (!std::isfinite(e.objective)) e.finite = false;
  e.metrics.objective = e.objective;
  e.result_checks.push_back(fixed_point_check(spec_, design));
  return e;
}

}  // namespace upright
