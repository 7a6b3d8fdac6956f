#include "upright/sil.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "upright/sil_build.hpp"

namespace upright::fixedpoint {

namespace {

double si(const FixedPointPlan& plan, const char* signal, int64_t raw) {
  return static_cast<double>(raw) * plan.signal(signal).format.lsb();
}

}  // namespace

ControllerOutputs to_si(const FixedPointPlan& plan, const RawOutputs& raw) {
  ControllerOutputs out;
  if (plan.dc_motor) {
    out.duty_left = si(plan, "duty_left", raw.duty_left);
    out.duty_right = si(plan, "duty_right", raw.duty_right);
  } else {
    out.step_rate_left_hz = si(plan, "step_rate_left", raw.step_rate_left);
    out.step_rate_right_hz = si(plan, "step_rate_right", raw.step_rate_right);
  }
  out.tilt_rad = si(plan, "tilt", raw.tilt);
  out.tilt_setpoint_rad = si(plan, "tilt_setpoint", raw.tilt_setpoint);
  out.motors_enabled = raw.motors_enabled;
  return out;
}

ControllerState to_si(const FixedPointPlan& plan, const RawState& raw) {
  ControllerState s;
  s.tilt_rad = si(plan, "tilt", raw.tilt);
  s.tilt_rate_rad_s = si(plan, "tilt_rate", raw.tilt_rate);
  s.speed_integral_rad = si(plan, "speed_integral", raw.speed_integral);
  s.angle_integral_rad_s = si(plan, "angle_integral", raw.angle_integral);
  s.wheel_speed_rad_s = si(plan, "wheel_speed", raw.wheel_speed);
  if (plan.dc_motor) {
    s.left.wheel_speed_rad_s = si(plan, "wheel_speed_left", raw.wheel_speed_left);
    s.right.wheel_speed_rad_s = si(plan, "wheel_speed_right", raw.wheel_speed_right);
    s.last_counts_left = raw.last_counts_left;
    s.last_counts_right = raw.last_counts_right;
    s.left.integral = si(plan, "motor_integral_left", raw.motor_integral_left);
    s.right.integral = si(plan, "motor_integral_right", raw.motor_integral_right);
    s.left.error_rad_s = si(plan, "motor_error_left", raw.motor_error_left);
    s.right.error_rad_s = si(plan, "motor_error_right", raw.motor_error_right);
  }
  s.speed_command_m_s = si(plan, "speed_command", raw.speed_command);
  s.turn_command_rad_s = si(plan, "turn_command", raw.turn_command);
  s.command_age_steps = raw.command_age_steps;
  s.armed = raw.armed;
  s.started = raw.started;
  return s;
}

SilController::SilController(FixedPointPlan plan, std::unique_ptr<GeneratedController> generated)
    : plan_(std::move(plan)), generated_(std::move(generated)) {}

void SilController::reset(double gyro_bias_lsb) {
  generated_->reset(static_cast<int32_t>(std::lround(gyro_bias_lsb * 256)));
}

ControllerOutputs SilController::step(const ControllerInputs& in) { return to_si(plan_, generated_->step(in)); }

// ---------------------------------------------------------------- vectors

std::vector<SilRun> make_sil_runs(const ControllerDesign& design, size_t total_steps, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto integer = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  auto i16 = [](double x) { return static_cast<int16_t>(std::clamp(std::lround(x), -32768L, 32767L)); };
  const InputDomain dom = input_domain(design);
  const bool dc = design.structure == ControllerStructure::cascade_with_motor_speed_pid;
  const double g_lsb = standard_gravity_m_s2 / design.accel_m_s2_per_lsb;
  const int64_t delta_max = dc ? dom.encoder_delta_limit : 0;
  const char* kinds[] = {"balancing", "balancing", "full_scale_random", "extremes"};
  std::vector<SilRun> runs;
  size_t done = 0;
  for (int r = 0; done < total_steps; ++r) {
    SilRun run;
    run.kind = kinds[r % 4];
    const size_t n = std::min<size_t>(4000, total_steps - done);
    run.gyro_bias_q8 = static_cast<int32_t>(integer(-200 * 256, 200 * 256));
    double tilt = uniform(-0.9, 0.9) * design.fall_cutoff_rad, rate = 0, norm = g_lsb;
    int32_t left = static_cast<int32_t>(integer(-1000000, 1000000)), right = left;
    ControllerInputs in;
    for (size_t k = 0; k < n; ++k) {
      if (run.kind == std::string("balancing")) {
        // A random walk of tilt across the cut-off and re-arm thresholds,
        // accelerometer norm within +-30 % of 1 g, noisy gyro.
        rate = std::clamp(rate + uniform(-0.2, 0.2), -4.0, 4.0);
        tilt = std::clamp(tilt + rate * design.period_s, -1.3 * design.fall_cutoff_rad, 1.3 * design.fall_cutoff_rad);
        norm = std::clamp(norm * (1 + uniform(-0.01, 0.01)), 0.7 * g_lsb, 1.3 * g_lsb);
        in.accel_x = i16(-norm * std::sin(tilt) + uniform(-200, 200));
        in.accel_z = i16(norm * std::cos(tilt) + uniform(-200, 200));
        in.gyro_y = i16(rate / design.gyro_rad_s_per_lsb + uniform(-3000, 3000));
      } else if (run.kind == std::string("full_scale_random")) {
        in.accel_x = static_cast<int16_t>(integer(-32768, 32767));
        in.accel_z = static_cast<int16_t>(integer(-32768, 32767));
        in.gyro_y = static_cast<int16_t>(integer(-32768, 32767));
      } else {
        const int16_t ext[] = {-32768, 32767, 0, 1, -1};
        in.accel_x = ext[integer(0, 4)];
        in.accel_z = ext[integer(0, 4)];
        in.gyro_y = ext[integer(0, 4)];
      }
      const bool extremes = run.kind == std::string("extremes");
      left += static_cast<int32_t>(extremes ? (integer(0, 1) ? delta_max : -delta_max) : integer(-delta_max, delta_max));
      right += static_cast<int32_t>(extremes ? (integer(0, 1) ? delta_max : -delta_max) : integer(-delta_max, delta_max));
      in.wheel_counts_left = left;
      in.wheel_counts_right = right;
      in.command_received = integer(0, 99) < (extremes ? 50 : 3);
      if (in.command_received) {
        in.speed_command_mm_s = extremes ? (integer(0, 1) ? 32767 : -32768) : static_cast<int16_t>(integer(-800, 800));
        in.turn_command_dps = extremes ? (integer(0, 1) ? 32767 : -32768) : static_cast<int16_t>(integer(-300, 300));
      }
      run.steps.push_back(in);
    }
    done += n;
    runs.push_back(std::move(run));
  }
  return runs;
}

// ---------------------------------------------------------------- open loop

bool SilOpenLoopReport::passed() const {
  if (enable_mismatches > 0) return false;
  for (const auto& o : outputs)
    if (o.ratio() > 1) return false;
  return true;
}

std::string SilOpenLoopReport::text() const {
  std::string t = fmt::format("SIL open loop: {} steps, {} ambiguous decisions, {} enable mismatches\n", steps,
                              ambiguous_decisions, enable_mismatches);
  t += fmt::format("  {:<18} {:>12} {:>12} {:>8}  {}\n", "signal", "max error", "bound", "ratio", "unit");
  for (const auto& o : outputs)
    t += fmt::format("  {:<18} {:>12.4g} {:>12.4g} {:>8.3f}  {}\n", o.signal, o.max_error, o.bound, o.ratio(), o.unit);
  t += passed() ? "  PASS\n" : "  FAIL\n";
  return t;
}

namespace {

struct Tracker {
  OutputComparison c;
  void add(double generated, double reference) {
    c.max_error = std::max(c.max_error, std::fabs(generated - reference));
    ++c.samples;
  }
};

// The signals compared, each with its proved bound.
std::vector<Tracker> compared_signals(const FixedPointPlan& plan) {
  std::vector<std::string> names{"tilt", "tilt_rate", "tilt_setpoint"};
  if (plan.dc_motor) {
    for (const char* n : {"wheel_speed_left", "wheel_speed_right", "duty_left", "duty_right"}) names.push_back(n);
  } else {
    for (const char* n : {"step_rate_left", "step_rate_right"}) names.push_back(n);
  }
  std::vector<Tracker> trackers;
  for (const auto& n : names) {
    const Signal& s = plan.signal(n);
    trackers.push_back({{n, s.si_unit, 0, s.error, 0}});
  }
  return trackers;
}

// The state a step of the synced reference starts from: the integrators
// from the generated code, the filters free-running.
ControllerState common_state(const FixedPointPlan& plan, const GeneratedController& generated,
                             const ReferenceController& free_running) {
  ControllerState common = to_si(plan, generated.state());
  const ControllerState& f = free_running.state();
  common.tilt_rad = f.tilt_rad;
  common.tilt_rate_rad_s = f.tilt_rate_rad_s;
  common.left.wheel_speed_rad_s = f.left.wheel_speed_rad_s;
  common.right.wheel_speed_rad_s = f.right.wheel_speed_rad_s;
  return common;
}

// Where the two may have decided arming differently, the free-running
// reference takes the generated decision and restarts its encoder filters
// from the generated values (an error of zero). Its armed flag must follow
// too: left behind, it would skip (or repeat) the filter reset of a later,
// clear-cut disarm, and the filters would part for good.
void follow_generated_decision(ReferenceController& free_running, const ControllerState& generated) {
  ControllerState f = free_running.state();
  f.armed = generated.armed;
  f.left.wheel_speed_rad_s = generated.left.wheel_speed_rad_s;
  f.right.wheel_speed_rad_s = generated.right.wheel_speed_rad_s;
  free_running.set_state(f);
}

}  // namespace

SilOpenLoopReport run_sil_open_loop(const FixedPointPlan& plan, const ControllerDesign& design,
                                    GeneratedController& generated, const std::vector<SilRun>& runs) {
  SilOpenLoopReport report;
  std::vector<Tracker> trackers = compared_signals(plan);
  auto track = [&](const std::string& n, double g, double r) {
    for (auto& t : trackers)
      if (t.c.signal == n) t.add(g, r);
  };
  const double tilt_bound = plan.signal("tilt").error;
  const double lsb = plan.signal("tilt").format.lsb();
  const double guard = tilt_bound + lsb;  // thresholds are rounded to the tilt format
  ReferenceController free_running(design), synced(design);
  for (const SilRun& run : runs) {
    generated.reset(run.gyro_bias_q8);
    free_running.reset(run.gyro_bias_q8 / 256.0);
    synced.reset(run.gyro_bias_q8 / 256.0);
    for (const ControllerInputs& in : run.steps) {
      synced.set_state(common_state(plan, generated, free_running));
      const ControllerOutputs ref = synced.step(in);
      free_running.step(in);
      const ControllerOutputs gen = to_si(plan, generated.step(in));
      const ControllerState gs = to_si(plan, generated.state());
      ++report.steps;
      track("tilt", gen.tilt_rad, ref.tilt_rad);
      track("tilt_rate", gs.tilt_rate_rad_s, synced.state().tilt_rate_rad_s);
      if (plan.dc_motor) {
        track("wheel_speed_left", gs.left.wheel_speed_rad_s, synced.state().left.wheel_speed_rad_s);
        track("wheel_speed_right", gs.right.wheel_speed_rad_s, synced.state().right.wheel_speed_rad_s);
      }
      const double a = std::fabs(ref.tilt_rad);
      if (std::fabs(a - design.fall_cutoff_rad) <= guard || std::fabs(a - design.rearm_tilt_rad) <= guard) {
        ++report.ambiguous_decisions;
        follow_generated_decision(free_running, gs);
        continue;
      }
      if (gen.motors_enabled != ref.motors_enabled || free_running.state().armed != gs.armed) {
        ++report.enable_mismatches;
        continue;
      }
      track("tilt_setpoint", gen.tilt_setpoint_rad, ref.tilt_setpoint_rad);
      if (plan.dc_motor) {
        track("duty_left", gen.duty_left, ref.duty_left);
        track("duty_right", gen.duty_right, ref.duty_right);
      } else {
        track("step_rate_left", gen.step_rate_left_hz, ref.step_rate_left_hz);
        track("step_rate_right", gen.step_rate_right_hz, ref.step_rate_right_hz);
      }
    }
  }
  for (const auto& t : trackers) report.outputs.push_back(t.c);
  return report;
}

}  // namespace upright::fixedpoint

namespace upright::fixedpoint {

SilOpenLoopReport verify_sil_open_loop(const RobotSpec& spec, const CascadeGains& gains,
                                       const std::string& generated_dir, size_t steps, uint64_t seed) {
  const ControllerDesign design = make_controller_design(spec, gains);
  const FixedPointPlan plan = analyse(spec, design);
  auto generated = GeneratedLibrary::load(generated_dir, spec.name).make();
  return run_sil_open_loop(plan, design, *generated, make_sil_runs(design, steps, seed));
}

}  // namespace upright::fixedpoint
