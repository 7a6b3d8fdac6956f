// PIL bit-exactness: the committed generated controller of the seed robot,
// compiled for the ATmega328P with the firmware's flags
// (firmware/pil_harness), run on simavr, against the host build of the same
// code, on SIL's vectors: a nominal MIL run's recorded inputs, then random,
// full-scale and extreme runs. 20,000 samples (SIL runs 120,000 on the host;
// every AVR step here is simulated instruction by instruction).
#include <cstdio>

#include "pil_test_support.hpp"
#include "upright/controller_harness.hpp"
#include "upright/design_file.hpp"
#include "upright/mil.hpp"
#include "upright/sil.hpp"

namespace upright::test {
namespace {

constexpr std::size_t kSamples = 20000;

HarnessInputs harness_inputs(const ControllerInputs& in) {
  HarnessInputs h;
  h.accel_x = in.accel_x;
  h.accel_z = in.accel_z;
  h.gyro_y = in.gyro_y;
  h.wheel_counts_left = in.wheel_counts_left;
  h.wheel_counts_right = in.wheel_counts_right;
  h.speed_command_mm_s = in.speed_command_mm_s;
  h.turn_command_dps = in.turn_command_dps;
  h.command_received = in.command_received;
  return h;
}

ControllerInputs controller_inputs(const HarnessInputs& h) {
  ControllerInputs in;
  in.accel_x = h.accel_x;
  in.accel_z = h.accel_z;
  in.gyro_y = h.gyro_y;
  in.wheel_counts_left = h.wheel_counts_left;
  in.wheel_counts_right = h.wheel_counts_right;
  in.speed_command_mm_s = h.speed_command_mm_s;
  in.turn_command_dps = h.turn_command_dps;
  in.command_received = h.command_received;
  return in;
}

std::vector<HarnessRun> vectors(const RobotSpec& spec, const ControllerDesign& design) {
  std::vector<HarnessRun> runs;
  verify::ReferenceLoopController reference(design);
  verify::MilOptions o;
  o.stop_when_fallen = false;
  const verify::MilRun mil = verify::run_mil(spec, spec.requirements.scenarios.front(), reference, o);
  HarnessRun recorded;
  recorded.kind = "recorded";
  recorded.gyro_bias_q8 = static_cast<std::int32_t>(std::lround(mil.gyro_bias_lsb * 256));
  for (const verify::MilSample& s : mil.samples) recorded.steps.push_back(harness_inputs(s.inputs));
  runs.push_back(recorded);
  for (const fixedpoint::SilRun& r : fixedpoint::make_sil_runs(design, kSamples - recorded.steps.size(), 42)) {
    HarnessRun h;
    h.kind = r.kind;
    h.gyro_bias_q8 = r.gyro_bias_q8;
    for (const ControllerInputs& in : r.steps) h.steps.push_back(harness_inputs(in));
    runs.push_back(h);
  }
  return runs;
}

TEST(PilEquivalence, GeneratedControllerOnTheAvrIsBitExact) {
  const RobotSpec spec = seed_spec();
  const ControllerDesign design = make_controller_design(spec, read_design_file(UPRIGHT_SEED_DESIGN).gains);
  std::shared_ptr<fixedpoint::GeneratedController> generated = fixedpoint::make_generated_controller(spec.name);
  ASSERT_TRUE(generated);
  HostController host;
  host.reset = [generated](std::int32_t bias) { generated->reset(bias); };
  host.step = [generated](const HarnessInputs& in) {
    const fixedpoint::RawOutputs r = generated->step(controller_inputs(in));
    HarnessOutputs o;
    o.left = r.step_rate_left;
    o.right = r.step_rate_right;
    o.tilt = r.tilt;
    o.tilt_setpoint = r.tilt_setpoint;
    o.motors_enabled = r.motors_enabled;
    return o;
  };
  const std::vector<HarnessRun> runs = vectors(spec, design);
  ControllerHarness avr(UPRIGHT_SEED_HARNESS, spec.mcu.clock_hz);
  const HarnessComparison c = compare_on_avr(avr, host, runs);
  std::printf("%s", c.text().c_str());
  EXPECT_EQ(c.samples, kSamples);
  EXPECT_EQ(c.mismatched, 0u) << c.text();
  EXPECT_TRUE(c.bit_exact());
}

// The comparison catches a difference and names its sample: a host that
// drifts by one LSB of tilt from sample 5 on.
TEST(PilEquivalence, AMismatchIsReportedWithItsSampleIndex) {
  const RobotSpec spec = seed_spec();
  std::shared_ptr<fixedpoint::GeneratedController> generated = fixedpoint::make_generated_controller(spec.name);
  ASSERT_TRUE(generated);
  auto count = std::make_shared<int>(0);
  HostController host;
  host.reset = [generated](std::int32_t bias) { generated->reset(bias); };
  host.step = [generated, count](const HarnessInputs& in) {
    const fixedpoint::RawOutputs r = generated->step(controller_inputs(in));
    HarnessOutputs o;
    o.left = r.step_rate_left;
    o.right = r.step_rate_right;
    o.tilt = r.tilt + ((*count)++ >= 5 ? 1 : 0);
    o.tilt_setpoint = r.tilt_setpoint;
    o.motors_enabled = r.motors_enabled;
    return o;
  };
  HarnessRun run;
  run.kind = "still";
  HarnessInputs upright_still;
  upright_still.accel_z = 8192;
  run.steps.assign(8, upright_still);
  ControllerHarness avr(UPRIGHT_SEED_HARNESS, spec.mcu.clock_hz);
  const HarnessComparison c = compare_on_avr(avr, host, {run});
  EXPECT_EQ(c.mismatched, 3u);
  ASSERT_FALSE(c.first.empty());
  EXPECT_EQ(c.first[0].sample, 5u);
  EXPECT_EQ(c.first[0].avr.tilt + 1, c.first[0].host.tilt);
  EXPECT_FALSE(c.bit_exact());
}

}  // namespace
}  // namespace upright::test
