#include "upright/sil_closed_loop.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <cmath>
#include <cstdint>
#include <utility>

#include "upright/scenarios.hpp"

namespace upright::verify {

ControllerFactory sil_controller_factory(const RobotSpec& spec, const ControllerDesign& design,
                                         const fixedpoint::GeneratedLibrary& generated) {
  const fixedpoint::FixedPointPlan plan = fixedpoint::analyse(spec, design);
  return [plan, generated]() -> std::unique_ptr<LoopController> {
    return std::make_unique<SilLoopController>(fixedpoint::SilController(plan, generated.make()));
  };
}

TiltComparison compare_tilt(const MilRun& mil, const MilRun& sil) {
  TiltComparison c;
  c.same_length = mil.samples.size() == sil.samples.size();
  c.compared = std::min(mil.samples.size(), sil.samples.size());
  for (size_t k = 0; k < c.compared; ++k) {
    const double d = std::fabs(mil.samples[k].tilt_rad - sil.samples[k].tilt_rad);
    if (d > c.max_difference_rad) {
      c.max_difference_rad = d;
      c.at_s = mil.samples[k].time_s;
    }
  }
  return c;
}

std::vector<fixedpoint::SilRun> recorded_sil_runs(const std::vector<VerifiedRun>& runs) {
  std::vector<fixedpoint::SilRun> out;
  for (const VerifiedRun& v : runs) {
    fixedpoint::SilRun r;
    r.kind = "recorded";
    r.gyro_bias_q8 = static_cast<int32_t>(std::lround(v.run.gyro_bias_lsb * 256));
    r.steps.reserve(v.run.samples.size());
    for (const MilSample& s : v.run.samples) r.steps.push_back(s.inputs);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<fixedpoint::SilRun> sil_open_loop_runs(const ControllerDesign& design, const std::vector<VerifiedRun>& mil) {
  std::vector<fixedpoint::SilRun> runs = fixedpoint::make_sil_runs(design, kSilRandomSteps, 42);
  const std::vector<fixedpoint::SilRun> recorded = recorded_sil_runs(mil);
  runs.insert(runs.end(), recorded.begin(), recorded.end());
  return runs;
}

SilAgainstMil compare_with_mil(const std::vector<VerifiedRun>& mil, const std::vector<VerifiedRun>& sil,
                               double tolerance_rad) {
  SilAgainstMil out;
  out.within = mil.size() == sil.size();
  for (size_t i = 0; i < mil.size() && i < sil.size(); ++i) {
    out.runs.push_back(compare_tilt(mil[i].run, sil[i].run));
    out.worst_rad = std::max(out.worst_rad, out.runs.back().max_difference_rad);
    out.within = out.within && out.runs.back().within(tolerance_rad);
  }
  return out;
}

namespace {

// Each window's lowest and highest tilt of a run, over its first n samples.
using Extents = std::vector<std::pair<double, double>>;
Extents window_extents(const MilRun& r, size_t n, size_t window_samples) {
  const size_t w = std::max<size_t>(1, window_samples);
  Extents out;
  for (size_t start = 0; start < n; start += w) {
    double lo = r.samples[start].tilt_rad, hi = lo;
    for (size_t k = start; k < std::min(n, start + w); ++k)
      lo = std::min(lo, r.samples[k].tilt_rad), hi = std::max(hi, r.samples[k].tilt_rad);
    out.push_back({lo, hi});
  }
  return out;
}

// How far `run`'s extents leave those of the envelope's runs (all but `skip`).
double outside_extents(const Extents& run, const std::vector<Extents>& envelope, size_t skip = SIZE_MAX) {
  double outside = 0;
  for (size_t k = 0; k < run.size(); ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t j = 0; j < envelope.size(); ++j)
      if (j != skip) lo = std::min(lo, envelope[j][k].first), hi = std::max(hi, envelope[j][k].second);
    outside = std::max({outside, run[k].second - hi, lo - run[k].first});
  }
  return outside;
}

size_t shared_length(const MilRun& run, const std::vector<MilRun>& others) {
  size_t n = run.samples.size();
  for (const MilRun& m : others) n = std::min(n, m.samples.size());
  return n;
}

std::vector<Extents> extents_of(const std::vector<MilRun>& runs, size_t n, size_t window_samples) {
  std::vector<Extents> out;
  for (const MilRun& m : runs) out.push_back(window_extents(m, n, window_samples));
  return out;
}

}  // namespace

double outside_envelope(const MilRun& run, const std::vector<MilRun>& envelope, size_t window_samples) {
  const size_t n = shared_length(run, envelope);
  return outside_extents(window_extents(run, n, window_samples), extents_of(envelope, n, window_samples));
}

size_t limit_cycle_window_samples(const MilRun& run) {
  const size_t n = run.samples.size(), half = n / 2;
  if (n < 4) return 1;
  double mean = 0;
  for (size_t k = half; k < n; ++k) mean += run.samples[k].tilt_rad;
  mean /= static_cast<double>(n - half);
  int crossings = 0;
  for (size_t k = half + 1; k < n; ++k)
    crossings += (run.samples[k - 1].tilt_rad - mean) * (run.samples[k].tilt_rad - mean) < 0;
  const size_t third = std::max<size_t>(1, n / 3);
  if (crossings < 2) return third;
  const double period_samples = 2.0 * static_cast<double>(n - half) / crossings;
  const size_t least = static_cast<size_t>(std::ceil(kShortestCycleWindow_s / run.period_s));
  return std::clamp(static_cast<size_t>(std::ceil(2 * period_samples)), std::min(least, third), third);
}

namespace {

// The largest excursion of one of the runs outside the envelope of the others.
double largest_leave_one_out(const std::vector<MilRun>& runs, size_t window_samples) {
  const std::vector<Extents> extents = extents_of(runs, shared_length(runs.front(), runs), window_samples);
  double worst = 0;
  for (size_t i = 0; i < runs.size(); ++i) worst = std::max(worst, outside_extents(extents[i], extents, i));
  return worst;
}

}  // namespace

TiltComparison compare_with_noise_seeds(const MilRun& sil, const std::vector<MilRun>& seeds, double tolerance_rad) {
  TiltComparison c = compare_tilt(seeds.front(), sil);
  for (size_t k = 1; k < seeds.size(); ++k)
    c.noise_spread_rad = std::max(c.noise_spread_rad, compare_tilt(seeds.front(), seeds[k]).max_difference_rad);
  c.ill_posed = c.noise_spread_rad > tolerance_rad;
  if (c.ill_posed) {
    const size_t window = limit_cycle_window_samples(seeds.front());
    c.window_s = static_cast<double>(window) * seeds.front().period_s;
    c.outside_envelope_rad = outside_envelope(sil, seeds, window);
    c.mil_outside_others_rad = largest_leave_one_out(seeds, window);
  }
  return c;
}

SilAgainstMil compare_with_mil(const RobotSpec& spec, const std::vector<VerifiedRun>& mil,
                               const std::vector<VerifiedRun>& sil, const ControllerFactory& reference,
                               const MilOptions& options) {
  const double tolerance = spec.requirements.sil_tilt_tolerance_rad;
  SilAgainstMil out = compare_with_mil(mil, sil, tolerance);
  const std::vector<Corner> corners = robustness_corners(spec);
  out.within = mil.size() == sil.size();
  out.worst_rad = 0;
  for (size_t i = 0; i < out.runs.size(); ++i) {
    TiltComparison& c = out.runs[i];
    const auto corner = std::find_if(corners.begin(), corners.end(),
                                     [&](const Corner& k) { return k.name == mil[i].run.corner; });
    if (!c.within(tolerance) && corner != corners.end()) {
      std::vector<MilRun> seeds = {mil[i].run};
      for (int k = 1; k <= kMilNoiseSeeds; ++k) {
        MilOptions o = options;
        o.sensor_seed = options.sensor_seed + 1000 * k;
        seeds.push_back(run_mil(corner->spec, scenario_named(spec, mil[i].run.scenario), *reference(), o, corner->name));
      }
      c = compare_with_noise_seeds(sil[i].run, seeds, tolerance);
    }
    out.worst_rad = std::max(out.worst_rad, c.excess_rad());
    out.within = out.within && c.within(tolerance);
  }
  return out;
}

std::string envelope_note(const TiltComparison& c) {
  if (!c.ill_posed) return "";
  return fmt::format("MIL's noise seeds part by {:.3f} deg; over {:.2f} s windows one leaves the others' envelope "
                     "by {:.4f} deg, SIL leaves theirs by {:.4f} deg",
                     degrees_from_radians(c.noise_spread_rad), c.window_s, degrees_from_radians(c.mil_outside_others_rad),
                     degrees_from_radians(c.outside_envelope_rad));
}

}  // namespace upright::verify
