// Range and error analysis of one control step, block for block as in
// reference_controller.cpp and templates/controller.cpp.mustache. Each
// operation here mirrors one line of the template: when a line there
// changes, the matching analysis changes here, and the SIL test checks
// that the two agree (measured error <= bound).
#include "upright/fixed_point_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace upright::fixedpoint {

double Format::lsb() const { return std::ldexp(unit, -frac); }

const Signal& FixedPointPlan::signal(const std::string& name) const {
  for (const auto& s : signals)
    if (s.name == name) return s;
  throw std::out_of_range("no signal " + name);
}

int FixedPointPlan::saturation_site(const std::string& name) const {
  for (size_t i = 0; i < saturation_sites.size(); ++i)
    if (saturation_sites[i] == name) return static_cast<int>(i);
  return -1;
}

InputDomain input_domain(const ControllerDesign& d) {
  InputDomain dom;
  dom.gyro_bias_q8_limit = 32767 * 256;
  if (d.structure == ControllerStructure::cascade_with_motor_speed_pid) {
    // Four times the no-load speed: an encoder that reads more per step is broken.
    dom.encoder_delta_limit =
        static_cast<int32_t>(std::ceil(4 * d.max_wheel_speed_rad_s * d.counts_per_rad * d.period_s)) + 1;
  }
  return dom;
}

namespace {

constexpr double two31 = 2147483648.0;
constexpr double two62 = 4611686018427387904.0;
// Slack for the reference's own double rounding (a few ulps of each value).
constexpr double reference_relative_slack = 1e-12;

double amax(double lo, double hi) { return std::max(std::fabs(lo), std::fabs(hi)); }

int floor_div8(int f) { return f >= 0 ? f / 8 * 8 : -((-f + 7) / 8 * 8); }

// A value flowing through the step: range of the fixed-point value (SI),
// error bound against the reference (SI), and its format.
struct Val {
  double lo = 0, hi = 0, err = 0;
  Format f;
  double mag() const { return amax(lo, hi); }
  double raw_mag() const { return mag() / f.lsb(); }
};

struct Gain {
  int64_t k = 0;
  int shift = 0;
  double quantised = 0;  // the real gain the integers represent
};

class Analyser {
 public:
  Analyser(const RobotSpec& spec, const ControllerDesign& d, bool aligned) : spec_(spec), d_(d), aligned_(aligned) {
    plan_.dc_motor = d.structure == ControllerStructure::cascade_with_motor_speed_pid;
    plan_.byte_aligned = aligned;
  }

  FixedPointPlan run();

 private:
  int choose_frac(double max_abs, const std::string& what) const {
    if (!(max_abs > 0) || !std::isfinite(max_abs)) throw FixedPointError(fmt::format("{}: range is not finite", what));
    int f = static_cast<int>(std::floor(std::log2((two31 - 4) / (max_abs * (1 + 1e-9)))));
    if (aligned_) f = floor_div8(f);
    return f;
  }

  Format format(const std::string& unit_name, double unit, double max_abs, const std::string& what) const {
    Format f;
    f.unit = unit;
    f.unit_name = unit_name;
    f.frac = choose_frac(max_abs / unit, what);
    return f;
  }

  void add_constant(const std::string& name, const std::string& ctype, int64_t value, const std::string& comment) {
    plan_.constants.push_back({name, ctype, value, comment});
  }

  // Integer gain and shift for out_raw = round(in_raw * k / 2^shift) with out = c * in (SI).
  Gain make_gain(const std::string& name, double c, const Format& in, const Format& out, double in_raw_mag,
                 const std::string& what) {
    Gain g;
    const double r = c * in.lsb() / out.lsb();
    if (r != 0) {
      int s = static_cast<int>(std::floor(std::log2((two31 - 1) / std::fabs(r))));
      if (s < 0) throw FixedPointError(fmt::format("{}: gain {} does not fit 32 bits", name, c));
      // The 64-bit product must not overflow either.
      if (in_raw_mag > 0) s = std::min(s, static_cast<int>(std::floor(std::log2(two62 / (std::fabs(r) * (in_raw_mag + 1))))));
      s = std::min(s, 62);
      if (aligned_) s = std::max(0, floor_div8(s));
      g.shift = s;
      g.k = static_cast<int64_t>(std::llround(std::ldexp(r, s)));
      if (static_cast<double>(std::llabs(g.k)) * in_raw_mag >= two62)
        throw FixedPointError(fmt::format("{}: product overflows 64 bits (gain {} x input {:.4g})", name, g.k, in_raw_mag));
    }
    g.quantised = static_cast<double>(g.k) * out.lsb() / (in.lsb() * std::ldexp(1.0, g.shift));
    add_constant("k" + name, "int32_t", g.k,
                 fmt::format("{:.9g} {}: {} (raw x {} / 2^{})", c, what, fmt::format("{}", in.unit_name) + " -> " + out.unit_name,
                             g.k, g.shift));
    add_constant("k" + name + "Shift", "uint8_t", g.shift, "");  // the comment is on the gain
    return g;
  }

  // out = c * x: the template's scale(x, kName, kNameShift).
  Val scale(const std::string& name, const Val& x, double c, const Format& out, const std::string& what) {
    const Gain g = make_gain(name, c, x.f, out, x.raw_mag(), what);
    const double rnd = g.shift > 0 ? 0.5 * out.lsb() : 0.0;
    Val v;
    v.f = out;
    v.lo = std::min(g.quantised * x.lo, g.quantised * x.hi) - rnd;
    v.hi = std::max(g.quantised * x.lo, g.quantised * x.hi) + rnd;
    v.err = std::fabs(g.quantised) * x.err + std::fabs(g.quantised - c) * (x.mag() + x.err) + rnd;
    return v;
  }

  // A limit as a raw integer of format f; returns the SI value represented.
  double limit_constant(const std::string& name, double limit, const Format& f, const std::string& what) {
    const int64_t raw = std::llround(limit / f.lsb());
    if (static_cast<double>(raw) >= two31) throw FixedPointError(fmt::format("{}: limit does not fit 32 bits", name));
    add_constant("k" + name, "int32_t", raw, fmt::format("{:.9g} {} ({} x 2^-{})", limit, what, f.unit_name, f.frac));
    return static_cast<double>(raw) * f.lsb();
  }

  int declare_site(const std::string& name) {
    plan_.saturation_sites.push_back(name);
    const int id = static_cast<int>(plan_.saturation_sites.size()) - 1;
    add_constant("kSite" + name, "uint8_t", id, "saturation site " + std::to_string(id));
    return id;
  }

  // clamp(x, +-limit) at a declared site.
  Val clamp(const std::string& name, const Val& x, double limit, const std::string& what) {
    const double lq = limit_constant(name, limit, x.f, what);
    declare_site(name);
    Val v = x;
    v.lo = std::clamp(x.lo, -lq, lq);
    v.hi = std::clamp(x.hi, -lq, lq);
    v.err = x.err + std::fabs(lq - limit);
    return v;
  }

  static Val add(const Val& a, const Val& b, double sign) {
    Val v;
    v.f = a.f;
    if (sign > 0) {
      v.lo = a.lo + b.lo;
      v.hi = a.hi + b.hi;
    } else {
      v.lo = a.lo - b.hi;
      v.hi = a.hi - b.lo;
    }
    v.err = a.err + b.err;
    return v;
  }

  // A value stored in an int32 field: its range must fit.
  void check_fits(const std::string& name, const Val& v) const {
    if (v.raw_mag() > two31 - 2)
      throw FixedPointError(fmt::format("{}: range +-{:.6g} does not fit int32 at 2^-{} {}", name, v.mag(), v.f.frac,
                                        v.f.unit_name));
  }

  Signal& record(const std::string& name, const std::string& block, const std::string& si_unit, const Val& v,
                 ErrorKind kind, bool saturates = false) {
    Signal s;
    s.name = name;
    s.block = block;
    s.si_unit = si_unit;
    s.lo = v.lo;
    s.hi = v.hi;
    s.format = v.f;
    s.error = v.err > 0 ? v.err + reference_relative_slack * (v.mag() + 1) : 0.0;
    s.kind = v.err > 0 ? kind : ErrorKind::exact;
    s.saturates = saturates;
    plan_.signals.push_back(s);
    return plan_.signals.back();
  }

  void design_atan(double budget_rad);
  void tilt_block();
  void command_block();
  void encoder_block();
  void control_blocks();

  const RobotSpec& spec_;
  const ControllerDesign& d_;
  bool aligned_;
  FixedPointPlan plan_;
  // Group formats.
  Format angle_, gyro_, wheel_, speed_, setpoint_, turn_, duty_, step_rate_;
  // Signals carried between blocks.
  Val tilt_, tilt_rate_, speed_command_, turn_command_, wheel_left_, wheel_right_;
  double tilt_error_steady_ = 0;
};

// ---------------------------------------------------------------- atan2

constexpr int atan_q = 24;  // the polynomial's internal format (byte-aligned shifts)

int64_t round_shift(int64_t x, int s) { return s == 0 ? x : (x + (int64_t{1} << (s - 1))) >> s; }

// atan(t) for t = t_q16 / 2^16 in [0, 1], result Q24 rad; as in the template.
int32_t atan_poly(const std::vector<int32_t>& c, uint32_t t_q16) {
  const int32_t t24 = static_cast<int32_t>(t_q16 << 8);
  const int32_t u = static_cast<int32_t>(round_shift(int64_t{t24} * t24, atan_q));
  int64_t acc = c.back();
  for (size_t k = c.size() - 1; k-- > 0;) acc = c[k] + round_shift(acc * u, atan_q);
  return static_cast<int32_t>(round_shift(acc * t24, atan_q));
}

// Least squares of t P(t^2) against atan(t) on Chebyshev nodes of [0, 1]:
// close to the minimax polynomial, and the bound below is measured, not assumed.
std::vector<double> fit_atan(int terms) {
  const int nodes = 400;
  std::vector<long double> ata(terms * terms, 0), atb(terms, 0);
  for (int i = 0; i < nodes; ++i) {
    const long double t = 0.5L + 0.5L * std::cos(static_cast<long double>(pi) * (i + 0.5L) / nodes);
    std::vector<long double> row(terms);
    long double p = t;
    for (int k = 0; k < terms; ++k, p *= t * t) row[k] = p;
    for (int a = 0; a < terms; ++a) {
      atb[a] += row[a] * std::atan(t);
      for (int b = 0; b < terms; ++b) ata[a * terms + b] += row[a] * row[b];
    }
  }
  // Gaussian elimination with partial pivoting.
  for (int col = 0; col < terms; ++col) {
    int piv = col;
    for (int r = col + 1; r < terms; ++r)
      if (std::fabs(ata[r * terms + col]) > std::fabs(ata[piv * terms + col])) piv = r;
    for (int k = 0; k < terms; ++k) std::swap(ata[col * terms + k], ata[piv * terms + k]);
    std::swap(atb[col], atb[piv]);
    for (int r = col + 1; r < terms; ++r) {
      const long double f = ata[r * terms + col] / ata[col * terms + col];
      for (int k = col; k < terms; ++k) ata[r * terms + k] -= f * ata[col * terms + k];
      atb[r] -= f * atb[col];
    }
  }
  std::vector<double> c(terms);
  for (int r = terms - 1; r >= 0; --r) {
    long double s = atb[r];
    for (int k = r + 1; k < terms; ++k) s -= ata[r * terms + k] * c[k];
    c[r] = static_cast<double>(s / ata[r * terms + r]);
  }
  return c;
}

// Every input the polynomial can see: exhaustive, so the bound is exact.
double atan_poly_error(const std::vector<int32_t>& c) {
  double worst = 0;
  for (uint32_t t = 0; t <= 65536; ++t) {
    const long double exact = std::atan(static_cast<long double>(t) / 65536.0L);
    const long double got = static_cast<long double>(atan_poly(c, t)) / 16777216.0L;
    worst = std::max(worst, static_cast<double>(std::fabs(got - exact)));
  }
  return worst;
}

void Analyser::design_atan(double budget_rad) {
  // The ratio t = min/max is rounded to Q16 (|dt| <= 2^-17, atan' <= 1); the
  // octant constants pi/2 and pi are rounded to Q24.
  const int64_t half_pi = std::llround(std::ldexp(pi / 2, atan_q));
  const int64_t full_pi = std::llround(std::ldexp(pi, atan_q));
  const double octant_err = std::fabs(std::ldexp(static_cast<double>(half_pi), -atan_q) - pi / 2) +
                            std::fabs(std::ldexp(static_cast<double>(full_pi), -atan_q) - pi);
  // The tilt error feeds the angle gain: take the most accurate polynomial,
  // or the shortest within 10 % of it (one multiply per term on the AVR).
  (void)budget_rad;
  std::vector<std::pair<std::vector<int32_t>, double>> fits;
  double best = 1e9;
  for (int terms = 3; terms <= 8; ++terms) {
    std::vector<int32_t> cq;
    for (double ck : fit_atan(terms)) cq.push_back(static_cast<int32_t>(std::llround(std::ldexp(ck, atan_q))));
    const double err = std::ldexp(1.0, -17) + atan_poly_error(cq) + octant_err;
    fits.emplace_back(cq, err);
    best = std::min(best, err);
  }
  for (const auto& [cq, err] : fits)
    if (err <= 1.1 * best) {
      plan_.atan_coefficients_q24 = cq;
      plan_.atan_error_rad = err;
      break;
    }
  for (size_t k = 0; k < plan_.atan_coefficients_q24.size(); ++k)
    add_constant(fmt::format("kAtanC{}", k), "int32_t", plan_.atan_coefficients_q24[k],
                 fmt::format("{:.9g}: coefficient of t^{} in atan(t), Q24", std::ldexp(plan_.atan_coefficients_q24[k], -atan_q),
                             2 * k + 1));
  add_constant("kHalfPi", "int32_t", half_pi, "1.57079633 rad, Q24");
  add_constant("kPi", "int32_t", full_pi, "3.14159265 rad, Q24");
}

// ---------------------------------------------------------------- blocks

void Analyser::tilt_block() {
  const double rate_max_lsb = 32768.0 + 32767.0;  // gyro minus bias, both within int16
  const double alpha = d_.filter_alpha();
  const double b = 1.0 - alpha;
  const double k_rate = alpha * d_.period_s;  // rad per (rad/s)
  // Invariant of the filter: |tilt| <= pi + tau * max rate (plus rounding).
  const double rate_max = rate_max_lsb * d_.gyro_rad_s_per_lsb;
  const double tilt_max = pi + k_rate * rate_max / b + 1e-3;
  angle_ = format("rad", 1.0, tilt_max, "tilt");
  gyro_.unit = d_.gyro_rad_s_per_lsb;
  gyro_.unit_name = "gyro LSB";
  gyro_.frac = 8;  // the bias is calibrated to 1/256 LSB; rate and filtered rate share it

  Val measured_q24;
  measured_q24.f = {32, atan_q, 1.0, "rad"};
  measured_q24.lo = -pi - 1e-6;
  measured_q24.hi = pi + 1e-6;
  measured_q24.err = plan_.atan_error_rad;
  Val measured = scale("AtanToTilt", measured_q24, 1.0, angle_, "rad per rad");
  record("accel_tilt", "tilt_estimate", "rad", measured, ErrorKind::one_step);

  Val rate;
  rate.f = gyro_;
  rate.hi = rate_max_lsb * 256 * gyro_.lsb();
  rate.lo = -rate.hi;
  record("gyro_rate", "tilt_estimate", "rad/s", rate, ErrorKind::exact);

  // tilt' = tilt + scale(measured - tilt, kFilterBlend) + scale(rate, kRateToTilt)
  Val diff;
  diff.f = angle_;
  diff.hi = measured.mag() + tilt_max;
  diff.lo = -diff.hi;
  const Gain gb = make_gain("FilterBlend", b, angle_, angle_, diff.raw_mag(), "(1 - alpha) per step");
  const Gain gk = make_gain("RateToTilt", k_rate, gyro_, angle_, rate.raw_mag(), "rad per rad/s (alpha dt)");
  const double rnd = 0.5 * angle_.lsb();
  // Invariant with the quantised gains.
  const double m_inv = measured.mag() + (gk.quantised * rate.mag() + 2 * rnd) / gb.quantised;
  if (m_inv > tilt_max) throw FixedPointError("tilt: filter invariant exceeds its format");
  const double per_step = gb.quantised * measured.err + std::fabs(gb.quantised - b) * (diff.mag() + 1e-3) +
                          std::fabs(gk.quantised - k_rate) * rate.mag() + 2 * rnd;
  tilt_error_steady_ = std::max(measured.err, per_step / gb.quantised);
  tilt_.f = angle_;
  tilt_.lo = -m_inv;
  tilt_.hi = m_inv;
  tilt_.err = tilt_error_steady_;
  check_fits("tilt", tilt_);
  Signal& t = record("tilt", "tilt_estimate", "rad", tilt_, ErrorKind::free_running);
  t.is_state = t.is_output = true;

  // Filtered rate for the D term: lowpass in gyro LSB, same format as the rate.
  const double beta = d_.rate_lowpass_beta();
  const Gain gr = make_gain("RateLowpass", beta, gyro_, gyro_, 2 * rate.raw_mag(), "beta per step");
  const double rate_err = (std::fabs(gr.quantised - beta) * 2 * rate.mag() + 0.5 * gyro_.lsb()) / gr.quantised;
  tilt_rate_ = rate;
  tilt_rate_.err = rate_err;
  Signal& r = record("tilt_rate", "tilt_estimate", "rad/s", tilt_rate_, ErrorKind::free_running);
  r.is_state = true;

  // The calibrated bias is limited to the int16 range of the gyro.
  declare_site("GyroBias");
  add_constant("kMaxGyroBias", "int32_t", input_domain(d_).gyro_bias_q8_limit, "gyro LSB x 2^-8 (the int16 range)");

  // Fall cut-off and re-arm thresholds, compared with |tilt|.
  limit_constant("FallCutoff", d_.fall_cutoff_rad, angle_, "rad: fall cut-off");
  limit_constant("RearmTilt", d_.rearm_tilt_rad, angle_, "rad: re-armed inside");
}

void Analyser::command_block() {
  const double max_mm_s = d_.max_speed_m_s / d_.speed_command_m_s_per_unit;
  const double max_dps = d_.max_turn_rate_rad_s / d_.turn_command_rad_s_per_unit;
  speed_ = format("mm/s", d_.speed_command_m_s_per_unit, d_.max_speed_m_s * 1.01, "speed_command");
  turn_ = format("deg/s", d_.turn_command_rad_s_per_unit, d_.max_turn_rate_rad_s * 1.01, "turn_command");
  (void)max_mm_s;
  (void)max_dps;
  Val in_speed;
  in_speed.f = {16, 0, d_.speed_command_m_s_per_unit, "mm/s"};
  in_speed.lo = -32768 * in_speed.f.lsb();
  in_speed.hi = 32767 * in_speed.f.lsb();
  Val in_turn = in_speed;
  in_turn.f = {16, 0, d_.turn_command_rad_s_per_unit, "deg/s"};
  in_turn.lo = -32768 * in_turn.f.lsb();
  in_turn.hi = 32767 * in_turn.f.lsb();
  speed_command_ = clamp("MaxSpeedCommand", scale("SpeedCommandScale", in_speed, 1.0, speed_, "per mm/s"),
                         d_.max_speed_m_s, "m/s");
  turn_command_ = clamp("MaxTurnCommand", scale("TurnCommandScale", in_turn, 1.0, turn_, "per deg/s"),
                        d_.max_turn_rate_rad_s, "rad/s");
  check_fits("speed_command", speed_command_);
  check_fits("turn_command", turn_command_);
  record("speed_command", "command", "m/s", speed_command_, ErrorKind::one_step, true).is_state = true;
  record("turn_command", "command", "rad/s", turn_command_, ErrorKind::one_step, true).is_state = true;
  add_constant("kLinkTimeoutSteps", "uint16_t", d_.link_timeout_steps,
               fmt::format("{:.6g} s at {:.6g} Hz", d_.link_timeout_steps * d_.period_s, 1.0 / d_.period_s));
}

void Analyser::encoder_block() {
  if (!plan_.dc_motor) return;
  const InputDomain dom = input_domain(d_);
  declare_site("EncoderDelta");
  add_constant("kMaxEncoderDelta", "int32_t", dom.encoder_delta_limit, "counts per control step (4 x no-load speed)");
  Val delta;
  delta.f = {32, 0, 1.0 / (d_.counts_per_rad * d_.period_s), "count/step"};
  delta.hi = dom.encoder_delta_limit * delta.f.lsb();
  delta.lo = -delta.hi;
  Val in = scale("EncoderToWheel", delta, 1.0, wheel_, "per count/step");
  const double beta = d_.wheel_speed_lowpass_beta();
  const Gain g = make_gain("WheelLowpass", beta, wheel_, wheel_, 2 * in.raw_mag() + 2, "beta per step");
  const double err = (g.quantised * in.err + std::fabs(g.quantised - beta) * 2 * (in.mag() + in.err) + 0.5 * wheel_.lsb()) /
                     g.quantised;
  wheel_left_ = in;
  wheel_left_.err = err;
  check_fits("wheel_speed_left", wheel_left_);
  wheel_right_ = wheel_left_;
  record("wheel_speed_left", "encoder_speed", "rad/s", wheel_left_, ErrorKind::free_running).is_state = true;
  record("wheel_speed_right", "encoder_speed", "rad/s", wheel_right_, ErrorKind::free_running).is_state = true;
}

void Analyser::control_blocks() {
  const double dt = d_.period_s;
  const auto& g = d_.gains;
  const double w_max = d_.max_wheel_speed_rad_s;
  // Speed PI: error in the speed format (int64), integrator in the set-point format.
  Val wheel_state;
  wheel_state.f = wheel_;
  wheel_state.hi = w_max;
  wheel_state.lo = -w_max;
  Val ground_wheel = plan_.dc_motor ? scale("WheelToGround", add(wheel_left_, wheel_right_, +1), 0.5 * d_.wheel_radius_m,
                                            speed_, "m/s per rad/s (half the sum)")
                                    : scale("WheelToGround", wheel_state, d_.wheel_radius_m, speed_, "m/s per rad/s");
  Val ground_tilt = scale("TiltRateToGround", tilt_rate_, d_.wheel_radius_m, speed_, "m/s per rad/s");
  Val speed_error = add(add(speed_command_, ground_wheel, -1), ground_tilt, -1);
  record("speed_error", "speed_loop", "m/s", speed_error, ErrorKind::one_step);
  const double sp_limit = d_.tilt_setpoint_limit_rad;
  setpoint_ = format("rad", 1.0, sp_limit * 1.01, "tilt_setpoint");
  Val integ;
  integ.f = setpoint_;
  integ.hi = sp_limit;
  integ.lo = -sp_limit;
  Val integ_new =
      clamp("TiltSetpointLimit", add(integ, scale("SpeedKi", speed_error, g.speed_ki * dt, setpoint_, "rad per m/s (ki dt)"), +1),
            sp_limit, "rad");
  record("speed_integral", "speed_loop", "rad", integ_new, ErrorKind::one_step, true).is_state = true;
  Val sp_sum = add(scale("SpeedKp", speed_error, g.speed_kp, setpoint_, "rad per m/s"), integ_new, +1);
  Val sp = sp_sum;
  {
    const double lq = std::llround(sp_limit / setpoint_.lsb()) * setpoint_.lsb();
    sp.lo = std::clamp(sp_sum.lo, -lq, lq);
    sp.hi = std::clamp(sp_sum.hi, -lq, lq);
    sp.err = sp_sum.err + std::fabs(lq - sp_limit);
    declare_site("TiltSetpoint");
  }
  Signal& sps = record("tilt_setpoint", "speed_loop", "rad", sp, ErrorKind::one_step, true);
  sps.is_output = true;

  // Angle PID in the wheel format (counts per control step).
  Val tilt_error = add(tilt_, scale("SetpointToTilt", sp, 1.0, angle_, "rad per rad"), -1);
  record("tilt_error", "angle_loop", "rad", tilt_error, ErrorKind::one_step);
  Val aint;
  aint.f = wheel_;
  aint.hi = w_max;
  aint.lo = -w_max;
  Val aint_new = clamp("MaxWheelSpeed",
                       add(aint, scale("AngleKi", tilt_error, g.angle_ki * dt, wheel_, "rad/s per rad (ki dt)"), +1),
                       w_max, "rad/s");
  record("angle_integral", "angle_loop", "rad/s", aint_new, ErrorKind::one_step, true).is_state = true;
  Val target_sum = add(add(scale("AngleKp", tilt_error, g.angle_kp, wheel_, "rad/s per rad"), aint_new, +1),
                       scale("AngleKd", tilt_rate_, g.angle_kd, wheel_, "rad/s per rad/s"), +1);
  Val target = target_sum;
  {
    const double lq = std::llround(w_max / wheel_.lsb()) * wheel_.lsb();
    target.lo = std::clamp(target_sum.lo, -lq, lq);
    target.hi = std::clamp(target_sum.hi, -lq, lq);
    target.err = target_sum.err + std::fabs(lq - w_max);
    declare_site("WheelTarget");
  }
  record("wheel_target", "angle_loop", "rad/s", target, ErrorKind::one_step, true);
  // Slew: median(prev - m, target, prev + m), 1-Lipschitz in each argument
  // (max norm); the previous set-point is a common state.
  const double step_max = d_.max_wheel_accel_rad_s2 * dt;
  const double step_q = limit_constant("MaxWheelStep", step_max, wheel_, "rad/s per step (max wheel acceleration x dt)");
  declare_site("WheelSlew");
  Val wheel = target;
  wheel.err = std::max(target.err, std::fabs(step_q - step_max));
  check_fits("wheel_speed", wheel);
  record("wheel_speed", "angle_loop", "rad/s", wheel, ErrorKind::one_step, true).is_state = true;

  // Steering split.
  Val turn = scale("TurnToWheel", turn_command_, d_.half_track_m / d_.wheel_radius_m, wheel_, "rad/s wheel per rad/s yaw");
  Val left = add(wheel, turn, -1);
  Val right = add(wheel, turn, +1);
  record("wheel_setpoint_left", "steering", "rad/s", left, ErrorKind::one_step);
  record("wheel_setpoint_right", "steering", "rad/s", right, ErrorKind::one_step);

  if (!plan_.dc_motor) {
    Val rate_l = scale("WheelToStepRate", left, d_.counts_per_rad, step_rate_, "Hz per rad/s (microsteps per radian)");
    Val rate_r = rate_l;
    rate_r.err = std::max(rate_r.err, 0.0);
    check_fits("step_rate_left", rate_l);
    record("step_rate_left", "outputs", "Hz", rate_l, ErrorKind::one_step).is_output = true;
    record("step_rate_right", "outputs", "Hz", rate_r, ErrorKind::one_step).is_output = true;
    plan_.budgets.push_back({"step_rate_left", rate_l.err, spec_.fixed_point.step_rate_error_budget_hz, "Hz"});
    plan_.budgets.push_back({"step_rate_right", rate_r.err, spec_.fixed_point.step_rate_error_budget_hz, "Hz"});
    return;
  }
  // Motor-speed PID per wheel; the error and last error in the wheel format.
  Val merr = add(left, wheel_left_, -1);
  check_fits("motor_error_left", merr);
  record("motor_error_left", "motor_pid", "rad/s", merr, ErrorKind::one_step).is_state = true;
  record("motor_error_right", "motor_pid", "rad/s", merr, ErrorKind::one_step).is_state = true;
  Val mint;
  mint.f = duty_;
  mint.hi = 1;
  mint.lo = -1;
  Val mint_new = clamp("FullDuty", add(mint, scale("MotorKi", merr, g.motor_ki * dt, duty_, "duty per rad/s (ki dt)"), +1),
                       1.0, "duty");
  record("motor_integral_left", "motor_pid", "1", mint_new, ErrorKind::one_step, true).is_state = true;
  record("motor_integral_right", "motor_pid", "1", mint_new, ErrorKind::one_step, true).is_state = true;
  Val last;
  last.f = wheel_;
  last.hi = merr.mag();
  last.lo = -last.hi;
  Val deriv = add(merr, last, -1);
  Val duty_sum = add(add(scale("MotorKp", merr, g.motor_kp, duty_, "duty per rad/s"), mint_new, +1),
                     scale("MotorKd", deriv, g.motor_kd / dt, duty_, "duty per rad/s change per step (kd / dt)"), +1);
  Val duty = duty_sum;
  duty.lo = std::max(duty.lo, -1.0);
  duty.hi = std::min(duty.hi, 1.0);
  declare_site("Duty");
  record("duty_left", "motor_pid", "1", duty, ErrorKind::one_step, true).is_output = true;
  record("duty_right", "motor_pid", "1", duty, ErrorKind::one_step, true).is_output = true;
  plan_.budgets.push_back({"duty_left", duty.err, spec_.fixed_point.duty_error_budget_fraction, "1"});
  plan_.budgets.push_back({"duty_right", duty.err, spec_.fixed_point.duty_error_budget_fraction, "1"});
}

FixedPointPlan Analyser::run() {
  design_atan(spec_.fixed_point.tilt_error_budget_rad);
  // Wheel group: set-points, integrator, measured and error speeds, in counts per step.
  const double w_max = d_.max_wheel_speed_rad_s;
  const double turn_max = d_.max_turn_rate_rad_s * d_.half_track_m / d_.wheel_radius_m;
  double wheel_range = w_max + turn_max;
  if (plan_.dc_motor) {
    const double delta_rad_s = input_domain(d_).encoder_delta_limit / (d_.counts_per_rad * d_.period_s);
    wheel_range = w_max + turn_max + delta_rad_s;
  }
  wheel_ = format("count/step", 1.0 / (d_.counts_per_rad * d_.period_s), wheel_range * 1.01, "wheel_speed");
  duty_ = format("full duty", 1.0, 1.01, "duty");
  step_rate_ = format("Hz", 1.0, (w_max + turn_max) * d_.counts_per_rad * 1.01, "step_rate");
  tilt_block();
  command_block();
  encoder_block();
  control_blocks();
  add_constant("kSaturationSites", "uint8_t", static_cast<int64_t>(plan_.saturation_sites.size()), "declared saturation sites");
  // Formats the firmware needs to read outputs.
  add_constant("kTiltFractionBits", "uint8_t", angle_.frac, "tilt: rad x 2^-frac");
  add_constant("kTiltSetpointFractionBits", "uint8_t", setpoint_.frac, "tilt set-point: rad x 2^-frac");
  if (plan_.dc_motor)
    add_constant("kDutyFractionBits", "uint8_t", duty_.frac, "duty: full duty x 2^-frac");
  else
    add_constant("kStepRateFractionBits", "uint8_t", step_rate_.frac, "step rate: Hz x 2^-frac");
  plan_.budgets.insert(plan_.budgets.begin(), {"tilt", tilt_error_steady_, spec_.fixed_point.tilt_error_budget_rad, "rad"});
  return plan_;
}

}  // namespace

FixedPointPlan analyse(const RobotSpec& spec, const ControllerDesign& design) {
  // Byte-aligned formats first (cheap shifts on the AVR); all fraction bits
  // the ranges allow when those miss a budget.
  std::string first_failure;
  for (bool aligned : {true, false}) {
    FixedPointPlan plan;
    std::string failure;
    try {
      plan = Analyser(spec, design, aligned).run();
    } catch (const FixedPointError& e) {
      if (first_failure.empty()) first_failure = e.what();
      continue;
    }
    for (const Budget& b : plan.budgets)
      if (b.budget > 0 && b.bound > b.budget && failure.empty())
        failure = fmt::format("{}: error bound {:.3g} {} exceeds the budget {:.3g} {}", b.signal, b.bound, b.si_unit,
                              b.budget, b.si_unit);
    if (failure.empty()) return plan;
    if (first_failure.empty()) first_failure = failure;
  }
  throw FixedPointError(first_failure + " (also with unaligned formats)");
}

int32_t fixed_accel_tilt(const FixedPointPlan& plan, int16_t accel_x, int16_t accel_z) {
  const int32_t y = -static_cast<int32_t>(accel_x), x = accel_z;
  const uint32_t ay = static_cast<uint32_t>(y < 0 ? -y : y), ax = static_cast<uint32_t>(x < 0 ? -x : x);
  if (ay == 0 && ax == 0) return 0;
  const bool swap = ay > ax;
  const uint32_t num = swap ? ax : ay, den = swap ? ay : ax;
  const uint32_t t = ((num << 16) + (den >> 1)) / den;
  int32_t angle = atan_poly(plan.atan_coefficients_q24, t);
  auto constant = [&](const std::string& name) {
    for (const auto& c : plan.constants)
      if (c.name == name) return c.value;
    throw std::out_of_range(name);
  };
  if (swap) angle = static_cast<int32_t>(constant("kHalfPi")) - angle;
  if (x < 0) angle = static_cast<int32_t>(constant("kPi")) - angle;
  if (accel_x >= 0) angle = -angle;
  return static_cast<int32_t>(round_shift(int64_t{angle} * constant("kAtanToTilt"), static_cast<int>(constant("kAtanToTiltShift"))));
}

}  // namespace upright::fixedpoint
