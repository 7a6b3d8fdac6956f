// Range and error analysis of one control step, block for block as in
// reference_controller.cpp and templates/static/cascade_blocks.inc with its
// motor stages, in the arithmetic of templates/static/fixed_arith.hpp. Each
// operation here mirrors one line there: when a line there changes, the matching
// analysis changes here, and the SIL test checks that the two agree
// (measured error <= bound).
#include "upright/fixed_point_plan.hpp"

#include "fixed_atan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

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

ControllerDesign with_gain_percents(const ControllerDesign& design, const GainPercents& p, int max_percent) {
  ControllerDesign d = design;
  auto scaled = [&](double g, int percent) { return g * std::clamp(percent, 0, max_percent) / 100.0; };
  d.gains.speed_kp = scaled(design.gains.speed_kp, p.speed_kp);
  d.gains.speed_ki = scaled(design.gains.speed_ki, p.speed_ki);
  d.gains.angle_kp = scaled(design.gains.angle_kp, p.angle_kp);
  d.gains.angle_ki = scaled(design.gains.angle_ki, p.angle_ki);
  d.gains.angle_kd = scaled(design.gains.angle_kd, p.angle_kd);
  return d;
}

namespace {

constexpr double two31 = 2147483648.0;
// Slack for the reference's own double rounding (a few ulps of each value).
constexpr double reference_relative_slack = 1e-12;
// The tilt is accumulated with this many bits below its format.
constexpr int tilt_extension_bits = 8;
// The tilt rate's fraction bits (gyro LSB): the most that keep the low-pass's
// difference (twice the +-65535 LSB range) inside int32.
constexpr int rate_frac = 14;

double amax(double lo, double hi) { return std::max(std::fabs(lo), std::fabs(hi)); }

int floor_div8(int f) { return f >= 0 ? f / 8 * 8 : -((-f + 7) / 8 * 8); }

// The largest shift <= s that the AVR does cheaply. A right shift is
// rounded down to whole bytes (register moves; avr-gcc -Os loops once per
// bit on other counts): the gain keeps at least 24 significant bits. A left
// shift is taken as it is, whole bytes plus up to seven doublings: rounding
// it to the next byte instead would multiply the product's floor by up to
// 2^7 (a speed Kp of 0.4 rad/(m/s) then missed the 1 Hz step-rate budget).
int cheap_shift(int s) {
  if (s >= 0) return s / 8 * 8;
  return s;
}

// A value flowing through the step: range of the fixed-point value (SI),
// error bound against the reference (SI), and its format.
struct BoundedValue {
  double lo = 0, hi = 0, err = 0;
  Format f;
  double mag() const { return amax(lo, hi); }
  double raw_mag() const { return mag() / f.lsb(); }
};

// The two products of fixed_arith.hpp: mul_hi (x int32 x k int32 / 2^32, at
// most 3 below exact) and mul16_hi (x int16 x k int32 / 2^16, the exact floor).
enum class ProductWidth { hi32, hi16 };

// Where a clamp's limit constant is declared: at the clamp (k<name>), or by
// the block the limit belongs to (the clamp rounds the limit to its format).
enum class LimitConstant { declared_here, declared_elsewhere };

// Whether a recorded signal comes out of a declared saturation site (a
// clamp, a slew, an input limit).
enum class Saturation { never, at_a_site };

// Whether a product has a k<name>Form and who picks it. The half and narrow
// forms floor their input: a bias of up to 2^16 raw that a one-step bound
// covers where it passes once, but that an integrator sums step after step
// (the analysis syncs the integrators every step and does not see it; on a
// dc robot it balanced at a speed 0.016 m/s off the reference's), so a
// product in an integrator's increment, or in a term of its input, stays wide.
enum class Form {
  fixed,            // no form constant: the product is always what `kind` says
  chosen,           // the narrowing search (narrowed_plan) picks wide, half or narrow
  wide_integrated,  // always wide: it feeds an integrator
};

BoundedValue symmetric(const Format& f, double mag) {
  BoundedValue v;
  v.f = f;
  v.hi = mag;
  v.lo = -mag;
  return v;
}

class Analyser {
 public:
  Analyser(const RobotSpec& spec, const ControllerDesign& d, int max_gain_percent,
           const std::map<std::string, ProductForm>& forms = {})
      : spec_(spec), d_(d), max_gain_percent(max_gain_percent), forms_(forms) {
    plan_.dc_motor = d.structure == ControllerStructure::cascade_with_motor_speed_pid;
    plan_.byte_aligned = true;
    plan_.max_gain_percent = max_gain_percent;
  }

  FixedPointPlan run();

 private:
  Format format(const std::string& unit_name, double unit, double max_abs, const std::string& what) const {
    const double m = max_abs / unit;
    if (!(m > 0) || !std::isfinite(m)) throw FixedPointError(fmt::format("{}: range is not finite", what));
    Format f;
    f.unit = unit;
    f.unit_name = unit_name;
    f.frac = floor_div8(static_cast<int>(std::floor(std::log2((two31 - 4) / (m * (1 + 1e-9))))));
    return f;
  }

  void add_constant(const std::string& name, const std::string& ctype, int64_t value, const std::string& comment) {
    plan_.constants.push_back({name, ctype, value, comment});
  }

  // out = c x through mul_hi / mul16_hi and shift(., s): k = c_raw 2^(base + s).
  // A run-time gain is settable up to max_gain_percent of c; the range and
  // the error hold over that whole range (k rounded once more when scaled).
  // A product with a form (Form::chosen or Form::wide_integrated) is the
  // template's product(x, k, k<name>Form) of an int32 x, in the form forms_
  // gives it (wide by default): the half and narrow forms take floor(x /
  // 2^16), an input lowered by less than 2^16 raw.
  BoundedValue product(const std::string& name, ProductWidth kind, const BoundedValue& x_in, double c, const Format& out, const std::string& what,
              const std::string& runtime_field = "", Form choice = Form::fixed) {
    const bool runtime = !runtime_field.empty();
    const double gmax = runtime ? max_gain_percent / 100.0 : 1.0;
    ProductForm form = ProductForm::wide;
    const bool has_form = choice != Form::fixed;
    if (has_form && kind != ProductWidth::hi32) throw std::logic_error(name + ": only an int32 input's product has a form");
    if (choice == Form::chosen) {
      plan_.narrowable_products.push_back(name);
      const auto it = forms_.find(name);
      if (it != forms_.end()) form = it->second;
    }
    BoundedValue x = x_in;
    if (form != ProductForm::wide) {
      const double dropped = 65536 * x.f.lsb();
      x.lo -= dropped;
      x.err += dropped;
    }
    // x k / 2^base: mul_hi 32, mul16_hi 16 (the half form's floor(x / 2^16)
    // times k / 2^16 is x k / 2^32), mul_ss 16 with a 16-bit k.
    const int base = kind == ProductWidth::hi16 || form == ProductForm::narrow ? 16 : 32;
    const double k_limit = form == ProductForm::narrow ? 32768.0 : two31;
    if (kind == ProductWidth::hi16 && x.raw_mag() > 32768.5)
      throw FixedPointError(fmt::format("{}: input does not fit int16 ({:.6g} raw)", name, x.raw_mag()));
    if (kind == ProductWidth::hi32 && x_in.raw_mag() > two31 - 2)
      throw FixedPointError(fmt::format("{}: input does not fit int32", name));
    const double r = c * x.f.lsb() / out.lsb();
    int s = 24;
    if (r != 0) s = std::clamp(cheap_shift(static_cast<int>(std::floor(std::log2((k_limit - 4) / (std::fabs(r) * gmax)))) - base), -24, 24);
    const int64_t k = std::llround(std::ldexp(r, base + s));
    if (std::fabs(static_cast<double>(k)) * gmax >= k_limit - 2)
      throw FixedPointError(fmt::format("{}: gain {} does not fit {} bits", name, c, form == ProductForm::narrow ? 16 : 32));
    // A 16-bit gain keeps at least 10 significant bits (run-time scaling in
    // 1 % steps stays meaningful), or the narrow form is not offered.
    if (form == ProductForm::narrow && r != 0 && std::fabs(static_cast<double>(k)) < 1024)
      throw FixedPointError(fmt::format("{}: a 16-bit gain keeps fewer than 10 bits", name));
    const double k_si = out.lsb() / (x.f.lsb() * std::ldexp(1.0, base + s));  // real gain per unit of k
    const double quantised = static_cast<double>(k) * k_si;
    // A run-time gain is rounded twice: the default, then its scaling.
    const double gain_err = runtime ? 2.0 * k_si : std::fabs(quantised - c);
    // Below the exact product of the (floored) input: mul_hi by at most 3,
    // mul16_hi by its floor (under 1), mul_ss not at all.
    const double e_mul = form == ProductForm::narrow ? 0.0 : kind == ProductWidth::hi32 && form == ProductForm::wide ? 3.0 : 1.0;
    const double rnd_raw = s > 0 ? e_mul * std::ldexp(1.0, -s) + 1.0 : e_mul * std::ldexp(1.0, -s);
    const double c_max = std::fabs(c) * gmax + gain_err;
    BoundedValue v;
    v.f = out;
    v.hi = c_max * x.mag() + rnd_raw * out.lsb();
    v.lo = -v.hi;
    if (!runtime && c_max * x.mag() == 0) v.lo = v.hi = 0;
    v.err = c_max * x.err + gain_err * (x.mag() + x.err) + rnd_raw * out.lsb();
    if (v.raw_mag() > two31 - 2)
      throw FixedPointError(fmt::format("{}: product {:.6g} does not fit int32 at 2^-{} {}", name, v.mag(), out.frac,
                                        out.unit_name));
    const char* how = kind == ProductWidth::hi16                 ? "mul16_hi(x, k)"
                      : form == ProductForm::wide ? "mul_hi(x, k)"
                      : form == ProductForm::half ? "mul16_hi(hi16(x), k)"
                                                  : "mul_ss(hi16(x), k)";
    const std::string comment =
        fmt::format("{:.9g} {}: {} -> {} ({} shifted by {})", c, what, x.f.unit_name, out.unit_name, how, s);
    add_constant("k" + name, "int32_t", k, runtime ? "default: " + comment : comment);
    add_constant("k" + name + "Shift", "int8_t", s, "");
    if (has_form)
      add_constant("k" + name + "Form", "uint8_t", static_cast<int>(form),
                   form == ProductForm::wide   ? "kWideProduct: x k / 2^32"
                   : form == ProductForm::half ? "kHalfProduct: floor(x / 2^16) k / 2^16"
                                               : "kNarrowProduct: floor(x / 2^16) k, 16-bit k");
    if (runtime) {
      RuntimeGain g;
      g.name = name;
      g.field = runtime_field;
      g.default_value = c;
      g.unit = what;
      g.default_k = k;
      g.shift = s;
      g.si_per_k = k_si;
      g.form = form == ProductForm::wide ? "wide" : form == ProductForm::half ? "half" : "narrow";
      plan_.runtime_gains.push_back(g);
    }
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

  // clamp(x, +-limit) at a declared site (1-Lipschitz: the error passes).
  BoundedValue clamp(const std::string& name, const BoundedValue& x, double limit, const std::string& what,
                     LimitConstant constant = LimitConstant::declared_here) {
    const double lq = constant == LimitConstant::declared_here ? limit_constant(name, limit, x.f, what)
                                                                : std::llround(limit / x.f.lsb()) * x.f.lsb();
    declare_site(name);
    BoundedValue v = x;
    v.lo = std::clamp(x.lo, -lq, lq);
    v.hi = std::clamp(x.hi, -lq, lq);
    v.err = x.err + std::fabs(lq - limit);
    return v;
  }

  static BoundedValue add(const BoundedValue& a, const BoundedValue& b, double sign) {
    BoundedValue v;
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

  // A value held in an int32: its range must fit.
  void check_fits(const std::string& name, const BoundedValue& v) const {
    if (v.raw_mag() > two31 - 2)
      throw FixedPointError(fmt::format("{}: range +-{:.6g} does not fit int32 at 2^-{} {}", name, v.mag(), v.f.frac,
                                        v.f.unit_name));
  }

  // A sum formed in an int32 before its clamp: each term fitting is not
  // enough, the sum must fit too.
  BoundedValue sum(const std::string& name, const BoundedValue& a, const BoundedValue& b, double sign) const {
    const BoundedValue v = add(a, b, sign);
    check_fits(name, v);
    return v;
  }

  Signal& record(const std::string& name, const std::string& block, const std::string& si_unit, const BoundedValue& v,
                 ErrorKind kind, Saturation saturation = Saturation::never) {
    check_fits(name, v);
    Signal s;
    s.name = name;
    s.block = block;
    s.si_unit = si_unit;
    s.lo = v.lo;
    s.hi = v.hi;
    s.format = v.f;
    s.error = v.err > 0 ? v.err + reference_relative_slack * (v.mag() + 1) : 0.0;
    s.kind = v.err > 0 ? kind : ErrorKind::exact;
    s.saturates = saturation == Saturation::at_a_site;
    plan_.signals.push_back(s);
    return plan_.signals.back();
  }

  void atan_block();
  void tilt_block();
  void rate_block();
  void command_block();
  void encoder_block();
  void control_blocks();
  BoundedValue speed_loop();
  BoundedValue angle_loop(const BoundedValue& tilt_setpoint);
  BoundedValue steering(const BoundedValue& wheel_speed);
  void step_rate_outputs(const BoundedValue& wheel_setpoint);
  void motor_pid(const BoundedValue& wheel_setpoint);
  BoundedValue lowpass(const std::string& name, const BoundedValue& in, double beta, const std::string& what);

  const RobotSpec& spec_;
  const ControllerDesign& d_;
  const int max_gain_percent;  // run-time gains: settable from 0 to this percent of the default
  const std::map<std::string, ProductForm> forms_;
  FixedPointPlan plan_;
  Format angle_, rate_, wheel_, setpoint_, duty_, step_rate_;
  BoundedValue measured_, tilt_, tilt_rate_, speed_command_, turn_command_, wheel_left_, wheel_right_;
  double tilt_error_steady_ = 0;
};

// ---------------------------------------------------------------- atan2

void Analyser::atan_block() {
  // The tilt format first: the filter's invariant |tilt| <= pi + tau max rate.
  const double rate_max = (32768.0 + 32767.0) * d_.gyro_rad_s_per_lsb;
  const double tau = d_.gains.filter_time_constant_s;
  angle_ = format("rad", 1.0, (pi + tau * rate_max + 0.01) * 1.01, "tilt");
  if (angle_.frac > 32 || angle_.frac < 8) throw FixedPointError(fmt::format("tilt: format 2^-{} out of reach", angle_.frac));
  // Two flash tables (reciprocal, t - atan(t)) with linear interpolation;
  // their bound is proved over every divisor and every segment.
  const atan_impl::AtanConstants k = atan_impl::make_constants(angle_.frac);
  const atan_impl::AtanBound a = atan_impl::prove_atan(k);
  plan_.atan_reciprocal_table = k.reciprocal;
  plan_.atan_excess_table = k.excess;
  // Octant reconstruction: the floor to the tilt format and the rounded pi/2, pi.
  const double recon = angle_.lsb() + std::fabs(k.half_pi * angle_.lsb() - pi / 2) + std::fabs(k.pi * angle_.lsb() - pi) +
                       std::fabs(std::ldexp(static_cast<double>(k.quarter_pi_q32), -32) - pi / 4);
  plan_.atan_error_rad = a.table_error + a.ratio_error + recon;
  add_constant("kOctantToTiltShift", "uint8_t", k.octant_shift, "Q32 -> tilt format");
  add_constant("kHalfPi", "int32_t", k.half_pi, fmt::format("1.57079633 rad, Q{}", angle_.frac));
  add_constant("kPi", "int32_t", k.pi, fmt::format("3.14159265 rad, Q{}", angle_.frac));
  measured_ = symmetric(angle_, pi + angle_.lsb());
  measured_.err = plan_.atan_error_rad;
  record("accel_tilt", "tilt_estimate", "rad", measured_, ErrorKind::one_step);
}

// ---------------------------------------------------------------- filters

void Analyser::tilt_block() {
  const double lsb_g = d_.gyro_rad_s_per_lsb;
  const double alpha = d_.filter_alpha();
  const double b = 1.0 - alpha;
  const double k_rate = alpha * d_.period_s;  // rad per (rad/s)
  const Format ext{32, angle_.frac + tilt_extension_bits, 1.0, "rad"};
  const double tilt_bound = pi + k_rate * 65535 * lsb_g / b + 0.01;
  // step = shift(mul_hi(measured - tilt, kFilterBlend), s) + mul16_hi(gyro, kRateToTilt) - bias_to_tilt
  const BoundedValue diff = symmetric(angle_, pi + tilt_bound + 2 * angle_.lsb());
  const BoundedValue blend = product("FilterBlend", ProductWidth::hi32, diff, b, ext, "(1 - alpha) per step");
  const BoundedValue gyro = symmetric({16, 0, lsb_g, "gyro LSB"}, 32768 * lsb_g);
  const BoundedValue gyro_share = product("RateToTilt", ProductWidth::hi16, gyro, k_rate, ext, "rad per rad/s (alpha dt)");
  // The gains the integers represent, and what they miss.
  auto constant = [&](const std::string& n) {
    for (const auto& c : plan_.constants)
      if (c.name == n) return static_cast<double>(c.value);
    throw std::out_of_range(n);
  };
  const double bq = constant("kFilterBlend") * ext.lsb() / (angle_.lsb() * std::ldexp(1.0, 32 + static_cast<int>(constant("kFilterBlendShift"))));
  const double kq = constant("kRateToTilt") * ext.lsb() / (lsb_g * std::ldexp(1.0, 16 + static_cast<int>(constant("kRateToTiltShift"))));
  const double blend_rnd = blend.err - std::fabs(bq - b) * diff.mag();  // the product's own rounding
  // Per step: both products' floors, the bias share's floor (3, constant),
  // and the low 8 bits of the tilt that the difference does not see.
  const int gs = static_cast<int>(constant("kRateToTiltShift"));
  const double bias_rnd = (gs > 0 ? 3.0 * std::ldexp(1.0, -gs) + 1 : 3.0 * std::ldexp(1.0, -gs)) * ext.lsb();
  const double rnd_step = blend_rnd + gyro_share.err - std::fabs(kq - k_rate) * gyro.mag() + bias_rnd + bq * angle_.lsb();
  const double bias_max = input_domain(d_).gyro_bias_q8_limit / 256.0 * lsb_g;
  const double rate_max = 32768 * lsb_g + bias_max;
  // Invariant with the quantised gains and the floors.
  const double m_inv = pi + angle_.lsb() + (kq * rate_max + rnd_step) / bq;
  if (m_inv > tilt_bound)
    throw FixedPointError(fmt::format("tilt: filter invariant {:.6g} exceeds its bound {:.6g}", m_inv, tilt_bound));
  const BoundedValue step = symmetric(ext, bq * (pi + m_inv + angle_.lsb()) + kq * rate_max + 4 * ext.lsb());
  check_fits("tilt_step", step);
  // Steady error: e' = (1 - bq) e + bq e_meas + |bq - b||diff| + |kq - k||rate| + rounding.
  const double per_step = bq * measured_.err + std::fabs(bq - b) * (pi + m_inv + measured_.err) +
                          std::fabs(kq - k_rate) * rate_max + rnd_step;
  tilt_error_steady_ = std::max(measured_.err, per_step / bq) + angle_.lsb();  // + the dropped low bits
  tilt_ = symmetric(angle_, m_inv);
  tilt_.err = tilt_error_steady_;
  Signal& t = record("tilt", "tilt_estimate", "rad", tilt_, ErrorKind::free_running);
  t.is_state = t.is_output = true;

  // The calibrated bias is limited to the int16 range of the gyro.
  declare_site("GyroBias");
  add_constant("kMaxGyroBias", "int32_t", input_domain(d_).gyro_bias_q8_limit, "gyro LSB x 2^-8 (the int16 range)");
  add_constant("kBiasToRateShift", "int8_t", 8 - rate_frac, "gyro LSB x 2^-8 -> the rate format");
  add_constant("kGyroToRateShift", "int8_t", 16 - rate_frac, "gyro LSB x 2^16 -> the rate format (halvings)");

  // Fall cut-off and re-arm thresholds, compared with |tilt|.
  limit_constant("FallCutoff", d_.fall_cutoff_rad, angle_, "rad: fall cut-off");
  limit_constant("RearmTilt", d_.rearm_tilt_rad, angle_, "rad: re-armed inside");
}

// y' = y + shift(mul_hi(x - y, k), s): a first-order low-pass whose floors
// and gain rounding stay bounded (contracting, gain 1 at DC).
BoundedValue Analyser::lowpass(const std::string& name, const BoundedValue& in, double beta, const std::string& what) {
  BoundedValue out = in;
  BoundedValue diff = symmetric(in.f, in.hi - in.lo + 16 * in.f.lsb());
  if (diff.raw_mag() > two31 - 2) diff = symmetric(in.f, (in.hi - in.lo) * (1 + 1e-12));  // the exact difference
  const BoundedValue p = product(name, ProductWidth::hi32, diff, beta, in.f, what);
  const double k = static_cast<double>(plan_.constants[plan_.constants.size() - 2].value);
  const int s = static_cast<int>(plan_.constants.back().value);
  const double bq = k / std::ldexp(1.0, 32 + s);
  if (!(bq > 0 && bq <= 1)) throw FixedPointError(name + ": low-pass coefficient out of (0, 1]");
  const double rnd = p.err - std::fabs(bq - beta) * diff.mag();
  out.err = in.err + (std::fabs(bq - beta) * diff.mag() + rnd) / bq;
  out.lo = in.lo - rnd / bq;  // the floors only ever lower it
  out.hi = in.hi;
  return out;
}

void Analyser::rate_block() {
  const double lsb_g = d_.gyro_rad_s_per_lsb;
  rate_ = {32, rate_frac, lsb_g, "gyro LSB"};
  const double bias_max = input_domain(d_).gyro_bias_q8_limit / 256.0 * lsb_g;
  // rate = gyro x 2^14 - bias_q8 x 2^6: exact, in exactly this range.
  BoundedValue rate;
  rate.f = rate_;
  rate.lo = -(32768.0 * lsb_g + bias_max);
  rate.hi = 32767.0 * lsb_g + bias_max;
  record("gyro_rate", "tilt_estimate", "rad/s", rate, ErrorKind::exact);
  tilt_rate_ = lowpass("RateLowpass", rate, d_.rate_lowpass_beta(), "beta per step");
  Signal& r = record("tilt_rate", "tilt_estimate", "rad/s", tilt_rate_, ErrorKind::free_running);
  r.is_state = true;
}

void Analyser::command_block() {
  // Commands are held in the wheel format: the speed as the wheel rate that
  // would carry it, the turn as the wheel-rate difference it needs.
  const double r = d_.wheel_radius_m;
  const Format speed_f{32, wheel_.frac, wheel_.unit * r, "count/step of wheel"};
  const Format turn_f{32, wheel_.frac, wheel_.unit * r / d_.half_track_m, "count/step of wheel difference"};
  // The link's int16 is first held to just past the limit (the second clamp
  // below decides), so that the product fits the wheel format.
  auto input_limit = [&](const std::string& name, double limit, double unit) {
    const int64_t l = std::min<int64_t>(32767, static_cast<int64_t>(std::ceil(limit / unit)) + 1);
    add_constant("k" + name, "int16_t", l, "link units: held here before scaling");
    return symmetric({16, 0, unit, ""}, static_cast<double>(l) * unit);
  };
  BoundedValue in_speed = input_limit("SpeedCommandInputLimit", d_.max_speed_m_s, d_.speed_command_m_s_per_unit);
  in_speed.f.unit_name = "mm/s";
  BoundedValue in_turn = input_limit("TurnCommandInputLimit", d_.max_turn_rate_rad_s, d_.turn_command_rad_s_per_unit);
  in_turn.f.unit_name = "deg/s";
  speed_command_ = clamp("MaxSpeedCommand", product("SpeedCommandScale", ProductWidth::hi16, in_speed, 1.0, speed_f, "per mm/s"),
                         d_.max_speed_m_s, "m/s");
  turn_command_ = clamp("MaxTurnCommand", product("TurnCommandScale", ProductWidth::hi16, in_turn, 1.0, turn_f, "per deg/s"),
                        d_.max_turn_rate_rad_s, "rad/s");
  record("speed_command", "command", "m/s", speed_command_, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  record("turn_command", "command", "rad/s", turn_command_, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  add_constant("kLinkTimeoutSteps", "uint16_t", d_.link_timeout_steps,
               fmt::format("{:.6g} s at {:.6g} Hz", d_.link_timeout_steps * d_.period_s, 1.0 / d_.period_s));
}

void Analyser::encoder_block() {
  if (!plan_.dc_motor) return;
  const InputDomain dom = input_domain(d_);
  if (dom.encoder_delta_limit > 32767) throw FixedPointError("encoder delta: more than 32767 counts per step");
  declare_site("EncoderDelta");
  add_constant("kMaxEncoderDelta", "int32_t", dom.encoder_delta_limit, "counts per control step (4 x no-load speed)");
  const BoundedValue delta = symmetric({16, 0, 1.0 / (d_.counts_per_rad * d_.period_s), "count/step"},
                              dom.encoder_delta_limit / (d_.counts_per_rad * d_.period_s));
  const BoundedValue in = product("EncoderToWheel", ProductWidth::hi16, delta, 1.0, wheel_, "per count/step");
  wheel_left_ = lowpass("WheelLowpass", in, d_.wheel_speed_lowpass_beta(), "beta per step");
  wheel_right_ = wheel_left_;
  record("wheel_speed_left", "encoder_speed", "rad/s", wheel_left_, ErrorKind::free_running).is_state = true;
  record("wheel_speed_right", "encoder_speed", "rad/s", wheel_right_, ErrorKind::free_running).is_state = true;
}

// Speed PI in wheel units: error = command/r - wheel rate - tilt rate (rad/s).
BoundedValue Analyser::speed_loop() {
  const double dt = d_.period_s;
  const auto& g = d_.gains;
  const double w_max = d_.max_wheel_speed_rad_s;
  const double r = d_.wheel_radius_m;
  BoundedValue wheel;
  if (plan_.dc_motor) {
    wheel = add(wheel_left_, wheel_right_, +1);
    wheel.lo *= 0.5;
    wheel.hi *= 0.5;
    wheel.err = 0.5 * wheel.err + wheel_.lsb();  // the two floors of >> 1
  } else {
    wheel = symmetric(wheel_, w_max);  // the set-point of the last step: a common state
  }
  const BoundedValue tilt_w = product("TiltRateToWheel", ProductWidth::hi32, tilt_rate_, 1.0, wheel_, "rad/s per rad/s", "", Form::wide_integrated);
  BoundedValue cmd = speed_command_;
  cmd.f = wheel_;
  cmd.lo /= r;
  cmd.hi /= r;
  cmd.err /= r;
  BoundedValue speed_error = add(add(cmd, wheel, -1), tilt_w, -1);
  BoundedValue speed_error_si = speed_error;
  speed_error_si.lo *= r;
  speed_error_si.hi *= r;
  speed_error_si.err *= r;
  speed_error_si.f.unit *= r;
  record("speed_error", "speed_loop", "m/s", speed_error_si, ErrorKind::one_step);
  const double sp_limit = d_.tilt_setpoint_limit_rad;
  // The set-point format holds the P term before its clamp, at the largest gain.
  const double kp_term = g.speed_kp * r * max_gain_percent / 100.0 * speed_error.mag();
  setpoint_ = format("rad", 1.0, (sp_limit + kp_term) * 1.01, "tilt_setpoint");
  const BoundedValue integ = symmetric(setpoint_, sp_limit);
  const BoundedValue integ_new = clamp(
      "TiltSetpointLimit",
      sum("speed_integral_sum", integ,
          product("SpeedKi", ProductWidth::hi32, speed_error, g.speed_ki * dt * r, setpoint_, "rad per wheel rad/s (ki dt r)", "speed_ki", Form::wide_integrated),
          +1),
      sp_limit, "rad");
  record("speed_integral", "speed_loop", "rad", integ_new, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  const BoundedValue sp_sum =
      sum("tilt_setpoint_sum", product("SpeedKp", ProductWidth::hi32, speed_error, g.speed_kp * r, setpoint_, "rad per wheel rad/s (kp r)", "speed_kp", Form::chosen), integ_new, +1);
  const BoundedValue sp = clamp("TiltSetpoint", sp_sum, sp_limit, "rad", LimitConstant::declared_elsewhere);
  record("tilt_setpoint", "speed_loop", "rad", sp, ErrorKind::one_step, Saturation::at_a_site).is_output = true;
  return sp;
}

// Angle PID in the wheel format, then the acceleration limit; it runs only
// while armed, |tilt| <= cut-off.
BoundedValue Analyser::angle_loop(const BoundedValue& sp) {
  const double dt = d_.period_s;
  const auto& g = d_.gains;
  const double w_max = d_.max_wheel_speed_rad_s;
  const int sp_shift = setpoint_.frac - angle_.frac;
  add_constant("kSetpointToTiltShift", "int8_t", sp_shift, "tilt set-point -> tilt format");
  BoundedValue sp_t = sp;
  sp_t.f = angle_;
  sp_t.err = sp.err + (sp_shift > 0 ? angle_.lsb() : 0.0);
  sp_t.lo -= angle_.lsb();
  sp_t.hi += angle_.lsb();
  BoundedValue armed_tilt = tilt_;
  armed_tilt.lo = -(std::llround(d_.fall_cutoff_rad / angle_.lsb()) * angle_.lsb());
  armed_tilt.hi = -armed_tilt.lo;
  const BoundedValue tilt_error = add(armed_tilt, sp_t, -1);
  record("tilt_error", "angle_loop", "rad", tilt_error, ErrorKind::one_step);
  const BoundedValue angle_integral = symmetric(wheel_, w_max);
  const BoundedValue angle_integral_next =
      clamp("MaxWheelSpeed",
            sum("angle_integral_sum", angle_integral,
                product("AngleKi", ProductWidth::hi32, tilt_error, g.angle_ki * dt, wheel_, "rad/s per rad (ki dt)", "angle_ki", Form::wide_integrated), +1),
            w_max, "rad/s");
  record("angle_integral", "angle_loop", "rad/s", angle_integral_next, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  const BoundedValue target_sum = sum(
      "wheel_target_sum",
      sum("wheel_target_pi_sum", product("AngleKp", ProductWidth::hi32, tilt_error, g.angle_kp, wheel_, "rad/s per rad", "angle_kp", Form::chosen),
          angle_integral_next, +1),
      product("AngleKd", ProductWidth::hi32, tilt_rate_, g.angle_kd, wheel_, "rad/s per rad/s", "angle_kd", Form::chosen), +1);
  const BoundedValue target = clamp("WheelTarget", target_sum, w_max, "rad/s", LimitConstant::declared_elsewhere);
  record("wheel_target", "angle_loop", "rad/s", target, ErrorKind::one_step, Saturation::at_a_site);
  // Slew: median(prev - m, target, prev + m), 1-Lipschitz in each argument
  // (max norm); the previous set-point is a common state.
  const double step_max = d_.max_wheel_accel_rad_s2 * dt;
  const double step_q = limit_constant("MaxWheelStep", step_max, wheel_, "rad/s per step (max wheel acceleration x dt)");
  declare_site("WheelSlew");
  BoundedValue wheel_speed = target;
  wheel_speed.err = std::max(target.err, std::fabs(step_q - step_max));
  record("wheel_speed", "angle_loop", "rad/s", wheel_speed, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  return wheel_speed;
}

// Steering: the turn is held as the wheel-rate difference. Returns the left
// set-point, whose bounds hold for the right one too.
BoundedValue Analyser::steering(const BoundedValue& wheel_speed) {
  const double r = d_.wheel_radius_m;
  BoundedValue turn = turn_command_;
  turn.f = wheel_;
  const double turn_gain = d_.half_track_m / r;
  turn.lo *= turn_gain;
  turn.hi *= turn_gain;
  turn.err *= turn_gain;
  const BoundedValue left = add(wheel_speed, turn, -1);
  const BoundedValue right = add(wheel_speed, turn, +1);
  record("wheel_setpoint_left", "steering", "rad/s", left, ErrorKind::one_step);
  record("wheel_setpoint_right", "steering", "rad/s", right, ErrorKind::one_step);
  return left;
}

// Stepper: the wheel set-points as step rates (the right one bounded as the
// left, the turn taken either way).
void Analyser::step_rate_outputs(const BoundedValue& left) {
  const double dt = d_.period_s;
  // counts per step x control rate = Hz, exactly.
  const double rate_hz = 1.0 / dt;
  if (std::fabs(rate_hz - std::round(rate_hz)) > 1e-9 || rate_hz > 32767)
    throw FixedPointError("step_rate: the control rate must be a whole number of Hz");
  add_constant("kWheelToStepRate", "int16_t", std::lround(rate_hz), "Hz per count/step: the control rate");
  add_constant("kWheelToStepRateShift", "int8_t", wheel_.frac - step_rate_.frac, "wheel format -> 2^-16 count/step");
  BoundedValue rate_l = left;
  rate_l.f = step_rate_;
  for (double* v : {&rate_l.lo, &rate_l.hi, &rate_l.err}) *v *= d_.counts_per_rad;
  BoundedValue rate_r = rate_l;
  if (wheel_.frac > step_rate_.frac) {
    // forward and turn are shifted apart, each floor lowering its term by
    // less than floor_hz: their difference moves either way by less than
    // one floor, their sum down by less than two.
    const double floor_hz = rate_hz * step_rate_.lsb();
    rate_l.err += floor_hz;
    rate_l.lo -= floor_hz;
    rate_l.hi += floor_hz;
    rate_r.err += 2 * floor_hz;
    rate_r.lo -= 2 * floor_hz;
  }
  record("step_rate_left", "outputs", "Hz", rate_l, ErrorKind::one_step).is_output = true;
  record("step_rate_right", "outputs", "Hz", rate_r, ErrorKind::one_step).is_output = true;
  plan_.budgets.push_back({"step_rate_left", rate_l.err, spec_.fixed_point.step_rate_error_budget_hz, "Hz"});
  plan_.budgets.push_back({"step_rate_right", rate_r.err, spec_.fixed_point.step_rate_error_budget_hz, "Hz"});
}

// dc: the motor-speed PID per wheel; the error and last error in the wheel format.
void Analyser::motor_pid(const BoundedValue& left) {
  const double dt = d_.period_s;
  const auto& g = d_.gains;
  const BoundedValue motor_error = add(left, wheel_left_, -1);
  record("motor_error_left", "motor_pid", "rad/s", motor_error, ErrorKind::one_step).is_state = true;
  record("motor_error_right", "motor_pid", "rad/s", motor_error, ErrorKind::one_step).is_state = true;
  const BoundedValue motor_integral = symmetric(duty_, 1.0);
  const BoundedValue motor_integral_next = clamp(
      "FullDuty", sum("motor_integral_sum", motor_integral, product("MotorKi", ProductWidth::hi32, motor_error, g.motor_ki * dt, duty_, "duty per rad/s (ki dt)", "", Form::wide_integrated), +1), 1.0,
      "duty");
  record("motor_integral_left", "motor_pid", "1", motor_integral_next, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  record("motor_integral_right", "motor_pid", "1", motor_integral_next, ErrorKind::one_step, Saturation::at_a_site).is_state = true;
  BoundedValue last = symmetric(wheel_, motor_error.mag());
  const BoundedValue deriv = add(motor_error, last, -1);
  check_fits("motor_error_change", deriv);
  const BoundedValue duty_sum =
      sum("duty_sum", sum("duty_pi_sum", product("MotorKp", ProductWidth::hi32, motor_error, g.motor_kp, duty_, "duty per rad/s", "", Form::chosen), motor_integral_next, +1),
          product("MotorKd", ProductWidth::hi32, deriv, g.motor_kd / dt, duty_, "duty per rad/s change per step (kd / dt)", "", Form::chosen), +1);
  const BoundedValue duty = clamp("Duty", duty_sum, 1.0, "duty", LimitConstant::declared_elsewhere);
  record("duty_left", "motor_pid", "1", duty, ErrorKind::one_step, Saturation::at_a_site).is_output = true;
  record("duty_right", "motor_pid", "1", duty, ErrorKind::one_step, Saturation::at_a_site).is_output = true;
  plan_.budgets.push_back({"duty_left", duty.err, spec_.fixed_point.duty_error_budget_fraction, "1"});
  plan_.budgets.push_back({"duty_right", duty.err, spec_.fixed_point.duty_error_budget_fraction, "1"});
}

void Analyser::control_blocks() {
  const BoundedValue wheel_setpoint = steering(angle_loop(speed_loop()));
  if (plan_.dc_motor) motor_pid(wheel_setpoint);
  else step_rate_outputs(wheel_setpoint);
}

FixedPointPlan Analyser::run() {
  const double unit = 1.0 / (d_.counts_per_rad * d_.period_s);  // rad/s per count/step
  const double w_max = d_.max_wheel_speed_rad_s;
  const double turn_max = d_.max_turn_rate_rad_s * d_.half_track_m / d_.wheel_radius_m;
  // The angle PID's sum before its clamp, at the largest settable gains:
  // P on the armed tilt error, the clamped integral, D on the full gyro range.
  const double gmax = max_gain_percent / 100.0;
  const double tilt_error_max = d_.fall_cutoff_rad + d_.tilt_setpoint_limit_rad + 0.01;
  const double gyro_max = 65536 * d_.gyro_rad_s_per_lsb;
  const double angle_sum_max =
      gmax * (std::fabs(d_.gains.angle_kp) * tilt_error_max + std::fabs(d_.gains.angle_kd) * gyro_max) + w_max;
  if (plan_.dc_motor) {
    const double delta_rad_s = input_domain(d_).encoder_delta_limit * unit;
    const double cmd = d_.max_speed_m_s / d_.wheel_radius_m;
    // The motor PID's error change spans four times the wheel range.
    wheel_ = format("count/step", unit, std::max(4 * (w_max + turn_max + delta_rad_s + cmd), angle_sum_max) * 1.01,
                    "wheel_speed");
    duty_ = format("full duty", 1.0, 1.01, "duty");
  } else {
    // The speed loop's error spans command, wheel and tilt rates.
    const double rate_max = 65535 * d_.gyro_rad_s_per_lsb;
    wheel_ = format("count/step", unit,
                    std::max(w_max + turn_max + rate_max + d_.max_speed_m_s / d_.wheel_radius_m, angle_sum_max) * 1.01,
                    "wheel_speed");
    step_rate_ = {32, 16, 1.0, "Hz"};
    if (wheel_.frac < 16) throw FixedPointError("wheel_speed: format coarser than the step rate's");
  }
  atan_block();
  tilt_block();
  rate_block();
  command_block();
  encoder_block();
  control_blocks();
  add_constant("kMaxGainPercent", "uint8_t", max_gain_percent, "run-time gains: 0 .. this percent of the default");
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

namespace {

// The largest bound / budget ratio of a plan (above 1: a budget missed).
double worst_budget_ratio(const FixedPointPlan& plan, std::string* failure = nullptr) {
  double worst = 0;
  for (const Budget& b : plan.budgets) {
    if (!(b.budget > 0)) continue;
    if (b.bound > b.budget && failure && failure->empty())
      *failure = fmt::format("{}: error bound {:.3g} {} exceeds the budget {:.3g} {}", b.signal, b.bound, b.si_unit,
                             b.budget, b.si_unit);
    worst = std::max(worst, b.bound / b.budget);
  }
  return worst;
}

// Narrower products where the budgets allow, greedily: each round takes the
// one change (a product to its half or narrow form) that raises the worst
// bound / budget ratio least, while every bound stays within its budget.
FixedPointPlan narrowed(const RobotSpec& spec, const ControllerDesign& design, int percent, FixedPointPlan plan) {
  std::map<std::string, ProductForm> forms;
  for (;;) {
    bool found = false;
    double best_ratio = 0;
    std::map<std::string, ProductForm> best_forms;
    FixedPointPlan best;
    for (const std::string& name : plan.narrowable_products) {
      const ProductForm now = forms.count(name) ? forms[name] : ProductForm::wide;
      for (ProductForm f : {ProductForm::half, ProductForm::narrow}) {
        if (static_cast<int>(f) <= static_cast<int>(now)) continue;
        std::map<std::string, ProductForm> trial = forms;
        trial[name] = f;
        FixedPointPlan p;
        try {
          p = Analyser(spec, design, percent, trial).run();
        } catch (const std::runtime_error&) {
          continue;
        }
        const double ratio = worst_budget_ratio(p);
        if (ratio <= 1 && (!found || ratio < best_ratio)) {
          found = true;
          best_ratio = ratio;
          best_forms = trial;
          best = std::move(p);
        }
      }
    }
    if (!found) return plan;
    forms = best_forms;
    plan = std::move(best);
  }
}

}  // namespace

// The run-time gains get the widest settable range (at most twice the
// defaults) whose bounds all meet the budgets; then the products are
// narrowed as far as the budgets allow at that range.
FixedPointPlan analyse(const RobotSpec& spec, const ControllerDesign& design) {
  std::string first_failure;
  for (int percent : {200, 175, 150, 140, 130, 120, 110, 100}) {
    FixedPointPlan plan;
    try {
      plan = Analyser(spec, design, percent).run();
    } catch (const std::runtime_error& e) {
      if (first_failure.empty()) first_failure = e.what();
      continue;
    }
    std::string failure;
    worst_budget_ratio(plan, &failure);
    if (failure.empty()) return narrowed(spec, design, percent, std::move(plan));
    if (first_failure.empty()) first_failure = failure + fmt::format(" (gains up to {} %)", percent);
  }
  throw FixedPointError(first_failure + "; also with the gains fixed at their defaults");
}

Realisability realisability(const RobotSpec& spec, const ControllerDesign& design) {
  Realisability r;
  try {
    const FixedPointPlan plan = Analyser(spec, design, 100).run();
    r.worst_budget_ratio = worst_budget_ratio(plan, &r.limiting);
    if (r.limiting.empty())
      for (const Budget& b : plan.budgets)
        if (b.budget > 0 && b.bound / b.budget >= r.worst_budget_ratio)
          r.limiting = fmt::format("{}: error bound {:.3g} {} of the budget {:.3g} {}", b.signal, b.bound, b.si_unit,
                                   b.budget, b.si_unit);
  } catch (const std::runtime_error& e) {
    r.worst_budget_ratio = std::numeric_limits<double>::infinity();
    r.limiting = e.what();
  }
  return r;
}

int32_t fixed_accel_tilt(const FixedPointPlan& plan, int16_t accel_x, int16_t accel_z) {
  atan_impl::AtanConstants k = atan_impl::make_constants(plan.signal("tilt").format.frac);
  k.reciprocal = plan.atan_reciprocal_table;
  k.excess = plan.atan_excess_table;
  return atan_impl::accel_tilt(k, accel_x, accel_z);
}

}  // namespace upright::fixedpoint
