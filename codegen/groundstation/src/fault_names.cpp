#include "upright/fault_names.hpp"

#include <fmt/format.h>

#include <iterator>

#include "safety/fault_code.hpp"

namespace upright::groundstation {

namespace {

struct Entry {
  int code;
  const char* name;
  const char* meaning;
};

// The firmware's comments in fault_code.hpp, spelled for the user.
constexpr Entry kFaults[] = {
    {fw::kFaultNone, "none", "no fault"},
    {fw::kFaultImuAbsent, "imu_absent", "the MPU6050 does not acknowledge its address (wiring, power)"},
    {fw::kFaultImuWrongId, "imu_wrong_id", "the IMU's WHO_AM_I is not the MPU6050's"},
    {fw::kFaultImuAllZero, "imu_all_zero", "every accelerometer and gyro byte reads zero"},
    {fw::kFaultImuFrozen, "imu_frozen", "the IMU repeats the same reading"},
    {fw::kFaultAccelNorm, "accel_norm", "the acceleration is far from 1 g for too long"},
    {fw::kFaultI2cErrors, "i2c_errors", "repeated failed I2C reads"},
    {fw::kFaultFall, "fall", "the tilt passed the fall cut-off while armed"},
    {fw::kFaultLowBattery, "low_battery", "the battery is below the cut-off"},
    {fw::kFaultCalibration, "calibration", "the robot moved during the gyro-bias calibration"},
    {fw::kFaultOverrun, "overrun", "the control step repeatedly missed its deadline"},
    {fw::kFaultImuMounting, "imu_mounting",
     "wiring self-test: the IMU is mounted upside down or turned about z (or, on a stepper, both DIR lines reversed)"},
    {fw::kFaultMotorsSwapped, "motors_swapped", "wiring self-test: the left and right motors are swapped"},
    {fw::kFaultMotorReversed, "motor_reversed", "wiring self-test: a motor turns backward (its DIR line or leads reversed)"},
    {fw::kFaultEncoderSwapped, "encoder_swapped", "wiring self-test: an encoder's A and B channels are swapped"},
    {fw::kFaultWiringTest, "wiring_test",
     "the wiring self-test runs (hold the robot upright) or could not decide (no reaction)"},
};
static_assert(std::size(kFaults) == fw::kFaultCodeCount, "a fault code of the firmware has no words here");

}  // namespace

FaultName fault_name(int code) {
  for (const Entry& e : kFaults)
    if (e.code == code) return {code, e.name, e.meaning};
  return {code, fmt::format("fault_{}", code), fmt::format("fault code {}, unknown to this ground station", code)};
}

}  // namespace upright::groundstation
