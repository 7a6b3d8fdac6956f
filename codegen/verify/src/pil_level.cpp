#include "upright/pil_level.hpp"

#include <fmt/format.h>

#include "upright/pil_vectors.hpp"
#include "upright/sil_closed_loop.hpp"

namespace upright::verify {

namespace {

// The nominal runs' recorded inputs up to `samples`; how many steps they give is `recorded`.
std::vector<HarnessRun> recorded_runs(const std::vector<VerifiedRun>& mil, std::size_t samples, std::size_t& recorded) {
  std::vector<VerifiedRun> nominal;
  for (const VerifiedRun& v : mil)
    if (v.run.corner == "nominal") nominal.push_back(v);
  std::vector<HarnessRun> runs;
  recorded = 0;
  for (const fixedpoint::SilRun& r : recorded_sil_runs(nominal)) {
    if (recorded >= samples) break;
    HarnessRun h = harness_run(r);
    if (h.steps.size() > samples - recorded) h.steps.resize(samples - recorded);
    recorded += h.steps.size();
    runs.push_back(std::move(h));
  }
  return runs;
}

}  // namespace

HarnessComparison compare_pil_level(const RobotSpec& spec, const ControllerDesign& design,
                                    const std::vector<VerifiedRun>& mil, const fixedpoint::GeneratedLibrary& host,
                                    const std::string& harness_elf, const std::function<void(const std::string&)>& progress,
                                    std::size_t samples) {
  std::size_t recorded = 0;
  std::vector<HarnessRun> runs = recorded_runs(mil, samples, recorded);
  if (recorded < samples)
    for (const fixedpoint::SilRun& r : fixedpoint::make_sil_runs(design, samples - recorded, 42))
      runs.push_back(harness_run(r));
  const HostController host_side = host_controller(host.make(), spec.actuator.type);
  if (progress)
    progress(fmt::format("{} samples ({} recorded in the nominal MIL runs, {} random and extreme) on {}", samples,
                         recorded, samples - recorded, harness_elf));
  ControllerHarness avr(harness_elf, spec.mcu.clock_hz);
  return compare_on_avr(avr, host_side, runs);
}

}  // namespace upright::verify
