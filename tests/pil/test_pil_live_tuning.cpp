// Live tuning through the link, end to end: EZ-GUI's SET_PID reaches the
// running controller, not only RAM. The robot balances from a held start;
// a SET_PID that sets every gain to 0 % of its tuned value (the MSP byte is
// a percentage, firmware/app/controller_port.hpp) leaves the controller with
// no feedback, and the robot falls; the PID reply shows the zeros in force.
// The same run without the request stays up.
#include "pil_test_support.hpp"

namespace upright::test {
namespace {

constexpr std::uint8_t kMspPid = 112, kMspSetPid = 202;

PilRun balancing_run(const RobotSpec& spec, bool zero_gains_at_3s) {
  PilOptions o;
  o.seconds = 4.5;
  o.initial_tilt_rad = 0.02;
  o.hand.hold = true;
  o.stop_when_fallen = false;
  if (zero_gains_at_3s) {
    o.uart.push_back({3.0, msp_request(kMspSetPid, std::vector<std::uint8_t>(30, 0))});
    o.uart.push_back({3.1, msp_request(kMspPid)});
  }
  return run_pil(spec, seed_firmware(), o);
}

double peak_tilt_after(const PilRun& run, double from_s) {
  double peak = 0;
  for (const PilSample& s : run.trajectory)
    if (s.avr_time_s >= from_s) peak = std::max(peak, std::fabs(s.tilt_rad));
  return peak;
}

TEST(PilLiveTuning, SetPidChangesTheRunningController) {
  const RobotSpec spec = seed_spec();
  const PilRun tuned = balancing_run(spec, false);
  ASSERT_GT(tuned.released_at_s, 0);
  ASSERT_LT(tuned.released_at_s, 2.9);
  EXPECT_LT(peak_tilt_after(tuned, 3.0), radians_from_degrees(2));  // balancing throughout

  const PilRun zeroed = balancing_run(spec, true);
  ASSERT_GT(zeroed.released_at_s, 0);
  EXPECT_LT(peak_tilt_after(zeroed, 2.0) - peak_tilt_after(zeroed, 3.0), 1e-12);  // upright until the request
  EXPECT_GT(peak_tilt_after(zeroed, 3.0), radians_from_degrees(20));                        // no feedback: it topples
  const std::vector<MspReply> pid = replies(zeroed, kMspPid);
  ASSERT_FALSE(pid.empty());
  ASSERT_GE(pid.back().payload.size(), 30u);
  EXPECT_EQ(pid.back().payload[3], 0);   // pitch P
  EXPECT_EQ(pid.back().payload[27], 0);  // vel P
}

}  // namespace
}  // namespace upright::test
