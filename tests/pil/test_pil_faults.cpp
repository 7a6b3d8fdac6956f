// The fault matrix on the real firmware (label fault): the cases of
// codegen/faults (upright/fault_matrix.hpp), each set up, run on the PIL
// board with the seed robot's ELF, and every check of its outcome asserted.
// `upright all` runs the same cases for the report.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fault_case_support.hpp"

#include "pil_test_support.hpp"
#include "upright/spec_summary.hpp"

namespace upright::test {
namespace {

const faults::FaultContext& context() {
  static const faults::FaultContext c{seed_spec(), seed_firmware(),
                                      faults::FirmwareConstants::from_header(UPRIGHT_SEED_FIRMWARE_CONFIG)};
  return c;
}

void expect_case(const std::string& name) { expect_fault_case(context(), name); }

TEST(PilFault, AllZerosAtBootRefusesArming) { expect_case("all_zeros_at_boot"); }
TEST(PilFault, AllZerosWhileArmedDisablesTheMotorsWithinTheBound) { expect_case("all_zeros_while_armed"); }
TEST(PilFault, AbsentSensorRefusesArming) { expect_case("absent"); }
TEST(PilFault, WrongWhoAmIRefusesArming) { expect_case("wrong_who_am_i"); }
TEST(PilFault, FrozenSamplesDisableTheMotorsWithinTheBound) { expect_case("frozen"); }
TEST(PilFault, BusHeldLowDisablesMotorsKeepsTheLoopAndRecovers) { expect_case("bus_held_low"); }
TEST(PilFault, LinkLossWhileDrivingExpiresTheCommandAfterTheTimeout) { expect_case("link_loss_while_driving"); }
TEST(PilFault, MalformedAndRandomMspBytesNeverHangTheLoop) { expect_case("malformed_and_random_msp"); }
TEST(PilFault, LowBatteryDisablesTheMotors) { expect_case("low_battery"); }
TEST(PilFault, GyroBiasIsCalibratedAway) { expect_case("gyro_bias"); }
TEST(PilFault, TenfoldNoiseEitherCalibratesOrIsRefused) { expect_case("noise_x10"); }
TEST(PilFault, PushBeyondRecoveryTripsTheFallCutoff) { expect_case("push_beyond_recovery"); }
TEST(PilFault, OverloadLosesStepsAndTheFallCutoffDisablesTheMotors) { expect_case("overload_lost_steps"); }
TEST(PilFault, MiswiredImuUpsideDownIsFault11) { expect_case("miswired_imu_upside_down"); }
TEST(PilFault, MiswiredImuRotatedAboutZIsFault11) { expect_case("miswired_imu_rotated"); }
TEST(PilFault, MiswiredDirLineIsFault13AndNeverArms) { expect_case("miswired_dir_reversed"); }
TEST(PilFault, MiswiredBothDirLinesReadAsTheImuTurned) { expect_case("miswired_both_dir_reversed"); }

// `upright pil --fault all_zeros --fault-at-s 3` on the floor: the firmware
// sees the zeros and disables the motors, the robot falls and lies on its
// chassis' top, never turning through the floor: from the fall on the tilt
// keeps within the impact's overshoot of the lying tilt (111.0 deg), and from
// a second after it within 1 deg, to the end of the run.
TEST(PilFault, AllZerosOnTheFloorLeavesTheRobotLyingAtTheLyingTilt) {
  const RobotSpec spec = seed_spec();
  PilOptions o;
  o.seconds = 6;
  o.stop_when_fallen = false;
  o.hand.hold = true;  // as the command: held upright until the drivers come on
  Mpu6050Faults zeros;
  zeros.all_zeros = true;
  o.sensor_faults.push_back({3.0, zeros});
  poll_status(o, 0.05, o.seconds);
  const PilRun run = run_pil(spec, seed_firmware(), o);
  const double lying = lying_tilt_rad(spec);
  ASSERT_TRUE(run.fallen);
  EXPECT_GT(run.fallen_at_s, 3.0);
  EXPECT_LT(run.fallen_at_s, 4.5);
  double peak = 0, off_rest = 0;
  for (const PilSample& s : run.trajectory) {
    if (s.avr_time_s < run.fallen_at_s) continue;
    peak = std::max(peak, std::fabs(s.tilt_rad));
    if (s.avr_time_s > run.fallen_at_s + 1.0) off_rest = std::max(off_rest, std::fabs(std::fabs(s.tilt_rad) - lying));
  }
  const double end_tilt = run.trajectory.back().tilt_rad;
  std::printf("fell at %.3f s; after it |tilt| at most %.2f deg, %.3f deg off the lying %.2f deg from a second on; "
              "%.2f deg at %.1f s\n",
              run.fallen_at_s, degrees_from_radians(peak), degrees_from_radians(off_rest), degrees_from_radians(lying), degrees_from_radians(end_tilt),
              run.simulated_s);
  EXPECT_NEAR(run.simulated_s, o.seconds, 1e-3);
  EXPECT_LT(peak, lying + radians_from_degrees(2));
  EXPECT_LT(off_rest, radians_from_degrees(1));
  EXPECT_FALSE(enabled_at(run, o.seconds - 0.01));
}

// A case that stops at a failed check (before its note) still says why: the
// check and its numbers lead the line, the notes made so far follow.
TEST(PilFault, AFailedCaseSaysWhichCheckFailedWithItsNumbers) {
  faults::FaultCase failing;
  failing.name = "synthetic";
  failing.setup = [](const faults::FaultContext&) { return std::vector<faults::PilSetup>{}; };
  failing.evaluate = [](const faults::FaultContext&, const std::vector<faults::FaultRun>&, faults::Checks& k) {
    k.note("measured 3");
    if (!k.gt("armed (first enable s)", -1, 0)) return;
    k.note("never reached");
  };
  const faults::FaultOutcome outcome = faults::run_case(failing, context());
  EXPECT_FALSE(outcome.passed());
  EXPECT_EQ(outcome.summary, "armed (first enable s): -1 > 0; measured 3");
}

TEST(PilFault, APassedCaseWithoutNotesStillSaysWhatHeld) {
  faults::Checks k;
  k.le("motors off (s)", 0.02, 0.024);
  EXPECT_EQ(faults::outcome_summary(k), "1 checks held, the last: motors off (s)");
}

// Every case of the seed robot's matrix has a test above.
TEST(PilFault, EveryCaseOfTheMatrixIsTested) {
  EXPECT_EQ(faults::fault_matrix(context().spec).size(), 17u);
}

}  // namespace
}  // namespace upright::test
