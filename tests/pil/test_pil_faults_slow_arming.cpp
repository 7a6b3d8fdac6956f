// The fault matrix is robot-independent (label fault): its cases run on a
// robot that arms a second later than the seed, the DC robot at 125 Hz
// (tests/pil/CMakeLists.txt writes its spec and builds its ELF), and every
// check of every outcome holds. Cases timed for the seed (faults from 1.8 s,
// a push 1.71 s after power-on) would fault or push it before it has armed.
#include <gtest/gtest.h>

#include <cstdio>

#include "fault_case_support.hpp"

#include "upright/pil_observations.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {
namespace {

const faults::FaultContext& slow() {
  static const faults::FaultContext c{load_spec(UPRIGHT_SLOW_SPEC), UPRIGHT_SLOW_FIRMWARE,
                                      faults::FirmwareConstants::from_header(UPRIGHT_SLOW_FIRMWARE_CONFIG)};
  return c;
}

double seed_earliest_enable_s() {
  return faults::earliest_enable_s(load_spec(UPRIGHT_SEED_SPEC),
                                   faults::FirmwareConstants::from_header(UPRIGHT_SEED_FIRMWARE_CONFIG));
}

void expect_case(const std::string& name) { expect_fault_case(slow(), name); }

// The premise, measured: calibration at 125 Hz sets the arming time, a
// second after the seed's, and the firmware arms where the matrix expects.
TEST(PilFaultSlowArming, TheRobotArmsASecondAfterTheSeedWhereTheMatrixExpects) {
  const double earliest_s = faults::earliest_enable_s(slow());
  EXPECT_GT(earliest_s, seed_earliest_enable_s() + 1.0);
  const PilRun run = run_pil(slow().spec, slow().elf, faults::stand_options(faults::arming_deadline_s(slow()) + 0.1));
  const double armed_s = faults::first_enabled(run);
  EXPECT_GT(armed_s, earliest_s - 0.02);
  EXPECT_LT(armed_s, faults::arming_deadline_s(slow()));
  std::printf("armed at %.3f s: earliest %.3f s, deadline %.3f s, the seed's earliest %.3f s\n", armed_s, earliest_s,
              faults::arming_deadline_s(slow()), seed_earliest_enable_s());
}

TEST(PilFaultSlowArming, AllZerosAtBootRefusesArming) { expect_case("all_zeros_at_boot"); }
TEST(PilFaultSlowArming, AllZerosWhileArmedDisablesTheMotorsWithinTheBound) { expect_case("all_zeros_while_armed"); }
TEST(PilFaultSlowArming, AbsentSensorRefusesArming) { expect_case("absent"); }
TEST(PilFaultSlowArming, WrongWhoAmIRefusesArming) { expect_case("wrong_who_am_i"); }
TEST(PilFaultSlowArming, FrozenSamplesDisableTheMotorsWithinTheBound) { expect_case("frozen"); }
TEST(PilFaultSlowArming, BusHeldLowDisablesMotorsKeepsTheLoopAndRecovers) { expect_case("bus_held_low"); }
TEST(PilFaultSlowArming, LinkLossWhileDrivingExpiresTheCommandAfterTheTimeout) {
  expect_case("link_loss_while_driving");
}
TEST(PilFaultSlowArming, MalformedAndRandomMspBytesNeverHangTheLoop) { expect_case("malformed_and_random_msp"); }
TEST(PilFaultSlowArming, LowBatteryDisablesTheMotors) { expect_case("low_battery"); }
TEST(PilFaultSlowArming, GyroBiasIsCalibratedAway) { expect_case("gyro_bias"); }
TEST(PilFaultSlowArming, TenfoldNoiseEitherCalibratesOrIsRefused) { expect_case("noise_x10"); }
TEST(PilFaultSlowArming, PushBeyondRecoveryTripsTheFallCutoff) { expect_case("push_beyond_recovery"); }
TEST(PilFaultSlowArming, MiswiredImuUpsideDownIsFault11) { expect_case("miswired_imu_upside_down"); }
TEST(PilFaultSlowArming, MiswiredImuRotatedAboutZIsFault11) { expect_case("miswired_imu_rotated"); }
TEST(PilFaultSlowArming, MiswiredMotorsSwappedIsFault12) { expect_case("miswired_motors_swapped"); }
TEST(PilFaultSlowArming, MiswiredLeadsReversedIsFault13) { expect_case("miswired_leads_reversed"); }
TEST(PilFaultSlowArming, MiswiredEncoderSwappedIsFault14) { expect_case("miswired_encoder_swapped"); }

// A DC robot's matrix has no overload case nor the stepper's miswirings; every other case has a test above.
TEST(PilFaultSlowArming, EveryCaseOfTheMatrixIsTested) { EXPECT_EQ(faults::fault_matrix(slow().spec).size(), 17u); }

}  // namespace
}  // namespace upright::test
