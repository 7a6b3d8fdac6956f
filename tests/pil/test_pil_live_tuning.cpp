// Live tuning through the link, end to end, within the design's live-tuning
// band (generated/seed-robot/design.yaml: the SET_PID percentages within
// which the loop keeps the spec's margins at every corner). The robot
// balances from a held start. A SET_PID inside every band reaches the
// running controller: the PID reply shows it in force and the robot's
// response changes from then on. One outside a band (every gain at 0 %, no
// feedback at all) gets an error reply, the gains stay, and the robot stays
// up.
#include "pil_test_support.hpp"
#include "upright/design_file.hpp"

namespace upright::test {
namespace {

constexpr std::uint8_t kMspPid = 112, kMspSetPid = 202;
constexpr double kRequestAt_s = 3.0;

// A PID table at 100 % everywhere but the angle loop's D byte (row pitch).
std::vector<std::uint8_t> pid_table(std::uint8_t angle_kd_percent) {
  std::vector<std::uint8_t> table(30, 100);
  table[5] = angle_kd_percent;
  return table;
}

PilRun balancing_run(const RobotSpec& spec, const std::optional<std::vector<std::uint8_t>>& set_pid) {
  PilOptions o;
  o.seconds = 4.5;
  o.initial_tilt_rad = 0.02;
  o.hand.hold = true;
  o.stop_when_fallen = false;
  if (set_pid) {
    o.uart.push_back({kRequestAt_s, msp_request(kMspSetPid, *set_pid)});
    o.uart.push_back({kRequestAt_s + 0.1, msp_request(kMspPid)});
  }
  return run_pil(spec, seed_firmware(), o);
}

double peak_tilt_after(const PilRun& run, double from_s) {
  double peak = 0;
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= from_s) peak = std::max(peak, std::fabs(s.tilt_rad));
  return peak;
}

// The largest tilt difference of two runs, sample by sample, in [from_s, to_s).
double largest_difference(const PilRun& a, const PilRun& b, double from_s, double to_s) {
  double largest = 0;
  for (size_t i = 0; i < std::min(a.trajectory.size(), b.trajectory.size()); ++i) {
    const double t = a.trajectory[i].avr_time_s;
    if (t >= from_s && t < to_s) largest = std::max(largest, std::fabs(a.trajectory[i].tilt_rad - b.trajectory[i].tilt_rad));
  }
  return largest;
}

GainBand angle_kd_band() {
  for (const GainBand& b : read_design_file(UPRIGHT_SEED_DESIGN).live_tuning_bands)
    if (b.gain == "angle_kd") return b;
  throw std::runtime_error("no angle_kd band in the seed's design");
}

bool set_pid_refused(const PilRun& run) {
  for (const MspReply& r : run.msp_replies)
    if (r.command == kMspSetPid) return r.error;
  throw std::runtime_error("no SET_PID reply");
}

TEST(PilLiveTuning, ASetPidInsideTheBandChangesTheRunningController) {
  const RobotSpec spec = seed_spec();
  const GainBand band = angle_kd_band();
  ASSERT_GT(band.high_percent, 100) << "the seed's angle kd band leaves no room above the tuned value";
  const PilRun tuned = balancing_run(spec, std::nullopt);
  ASSERT_GT(tuned.released_at_s, 0);
  ASSERT_LT(tuned.released_at_s, kRequestAt_s - 0.1);
  EXPECT_LT(peak_tilt_after(tuned, kRequestAt_s), radians_from_degrees(2));  // balancing throughout

  const PilRun changed = balancing_run(spec, pid_table(static_cast<std::uint8_t>(band.high_percent)));
  EXPECT_FALSE(set_pid_refused(changed));
  const std::vector<MspReply> pid = replies(changed, kMspPid);
  ASSERT_FALSE(pid.empty());
  ASSERT_GE(pid.back().payload.size(), 30u);
  EXPECT_EQ(pid.back().payload[5], band.high_percent);  // pitch D in force
  EXPECT_EQ(largest_difference(tuned, changed, 0.0, kRequestAt_s), 0.0) << "the runs differ before the request";
  EXPECT_GT(largest_difference(tuned, changed, kRequestAt_s, 1e9), 1e-5);  // the response changed, rad
  EXPECT_LT(peak_tilt_after(changed, kRequestAt_s), radians_from_degrees(2));  // and still balances
}

TEST(PilLiveTuning, ASetPidOutsideTheBandIsRefusedAndTheGainsStay) {
  const RobotSpec spec = seed_spec();
  const PilRun zeroed = balancing_run(spec, std::vector<std::uint8_t>(30, 0));
  ASSERT_GT(zeroed.released_at_s, 0);
  EXPECT_TRUE(set_pid_refused(zeroed));
  const std::vector<MspReply> pid = replies(zeroed, kMspPid);
  ASSERT_FALSE(pid.empty());
  ASSERT_GE(pid.back().payload.size(), 30u);
  EXPECT_EQ(pid.back().payload[3], 100);   // pitch P as tuned
  EXPECT_EQ(pid.back().payload[27], 100);  // vel P as tuned
  EXPECT_LT(peak_tilt_after(zeroed, kRequestAt_s), radians_from_degrees(2));  // the robot stays up

  // Just past the band's top: refused as well.
  const GainBand band = angle_kd_band();
  if (band.high_percent < 255)
    EXPECT_TRUE(set_pid_refused(balancing_run(spec, pid_table(static_cast<std::uint8_t>(band.high_percent + 1)))));
}

}  // namespace
}  // namespace upright::test
