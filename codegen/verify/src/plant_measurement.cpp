#include "upright/plant_measurement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "upright/design_file.hpp"
#include "upright/generate_from_design.hpp"
#include "upright/sil_build.hpp"
#include "upright/sil_closed_loop.hpp"
#include "upright/tune_outputs.hpp"

namespace upright::verify {

namespace {

double fraction_of(const RequirementCheck& c) { return c.bound > 0 ? c.measured / c.bound : 0; }

void add_failures(PlantMeasurement& m, const VerifiedRun& v) {
  for (const RequirementCheck& c : v.checks)
    if (!c.passed)
      m.failure += fmt::format("{}{} @ {}: {}", m.failure.empty() ? "" : "; ", v.run.scenario, v.run.corner, c.text);
}

}  // namespace

fixedpoint::Generation tuned_generation(const RobotSpec& spec, const TuneResult& tuned, const GenerationSource& source) {
  const DesignFile design = tuned_design_file(spec, tuned, source.tool_version);
  return fixedpoint::generate(spec, tuned.gains,
                              fixedpoint::design_generation_info(kDesignFileName, design_file_yaml(design),
                                                                 source.templates_dir, source.tool_version),
                              design.live_tuning_bands);
}

PlantMeasurement summarise(const std::vector<VerifiedRun>& runs, PlantLevel level) {
  PlantMeasurement m;
  m.level = level;
  m.passed = all_passed(runs);
  for (const VerifiedRun& v : runs) {
    const MilMetrics& r = v.run.metrics;
    m.worst_settling_s = std::max(m.worst_settling_s, r.settling_time_s);
    m.worst_overshoot_fraction = std::max(m.worst_overshoot_fraction, r.overshoot_fraction);
    m.worst_torque_fraction = std::max(m.worst_torque_fraction, r.peak_torque_fraction);
    for (const RequirementCheck& c : v.checks) {
      if (c.name == "step_rate" || c.name == "wheel_rate")
        m.worst_wheel_rate_fraction = std::max(m.worst_wheel_rate_fraction, fraction_of(c));
      if ((c.name == "lost_steps" || c.name == "fell") && !c.passed) m.lost_steps_or_fell = true;
    }
    add_failures(m, v);
  }
  return m;
}

PlantMeasurement measure_on_plant(const RobotSpec& spec, const TuneResult& tuned, PlantLevels levels,
                                  const GenerationSource& source, const Progress& progress) {
  const ControllerDesign design = make_controller_design(spec, tuned.gains);
  const ControllerFactory reference = reference_controller_factory(design);
  const MilOptions options;
  const std::vector<VerifiedRun> mil = run_scenarios(spec, reference, options);
  PlantMeasurement m = summarise(mil, PlantLevel::mil);
  if (progress) progress(m.passed ? "MIL: every run meets every requirement" : "MIL: " + m.failure);
  if (!m.passed || levels == PlantLevels::mil) return m;
  std::optional<fixedpoint::GeneratedLibrary> library;
  try {
    library = fixedpoint::GeneratedLibrary::load(tuned_generation(spec, tuned, source).files, spec.name);
  } catch (const fixedpoint::FixedPointError& e) {
    m.passed = false;
    m.level = PlantLevel::sil;
    m.failure = std::string("the generator cannot realise the design: ") + e.what();
    return m;
  }
  if (progress) {
    const fixedpoint::SilBuild& b = library->build();
    progress(b.reused ? "SIL: the generated code from the cache"
                      : fmt::format("SIL: compiled the generated code in {:.1f} s", b.compile_s));
  }
  const std::vector<VerifiedRun> sil = run_scenarios(spec, sil_controller_factory(spec, design, *library), options);
  PlantMeasurement s = summarise(sil, PlantLevel::sil);
  const double tolerance = spec.requirements.sil_tilt_tolerance_rad;
  const SilAgainstMil comparison = compare_with_mil(spec, mil, sil, reference, options);
  if (!comparison.within) {
    s.passed = false;
    s.missed_sil_tolerance = true;
    s.failure += fmt::format("{}tilt {:.4f} deg from MIL, tolerance {:.4f} deg", s.failure.empty() ? "" : "; ",
                             degrees_from_radians(comparison.worst_rad), degrees_from_radians(tolerance));
  }
  if (progress)
    progress(fmt::format("SIL: {}; tilt within {:.4f} deg of MIL (tolerance {:.4f})",
                         s.passed ? "every run meets every requirement" : s.failure,
                         degrees_from_radians(comparison.worst_rad), degrees_from_radians(tolerance)));
  return s;
}

PlantCheck plant_check(PlantLevels levels, const GenerationSource& source, const Progress& progress) {
  return [levels, source, progress](const RobotSpec& spec, const TuneResult& tuned) {
    return measure_on_plant(spec, tuned, levels, source, progress);
  };
}

}  // namespace upright::verify
