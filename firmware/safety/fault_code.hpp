// Why the motors are off. The value goes over the link (the last byte of MSP
// STATUS) and onto the LED as that many blinks, so the numbers are stable
// and lower numbers take precedence when several faults are active.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

enum FaultCode : uint8_t {
  kFaultNone = 0,
  kFaultImuAbsent = 1,      // the MPU6050 does not acknowledge its address
  kFaultImuWrongId = 2,     // WHO_AM_I is not the expected value
  kFaultImuAllZero = 3,     // every accelerometer and gyro byte reads zero
  kFaultImuFrozen = 4,      // the same register image again and again
  kFaultAccelNorm = 5,      // |acceleration| far from 1 g for too long
  kFaultI2cErrors = 6,      // repeated failed reads
  kFaultFall = 7,           // tilt beyond the fall cut-off while armed
  kFaultLowBattery = 8,     // battery below the cut-off
  kFaultCalibration = 9,    // the robot moved during gyro-bias calibration
  kFaultOverrun = 10,       // the control step repeatedly missed its deadline
  // The wiring self-test's verdicts (safety/wiring_check.hpp): each stands,
  // and the robot does not arm, until the test passes.
  kFaultImuMounting = 11,   // gravity or the pitch reaction says the IMU is upside down or turned about z
  kFaultMotorsSwapped = 12, // the left pulse moved the right wheel and the right pulse the left (encoders)
  kFaultMotorReversed = 13, // a wheel pulsed forward pitched the body forward: its DIR line or leads reversed
  kFaultEncoderSwapped = 14,// a wheel went forward by the gyro and counted backward: encoder A and B swapped
  kFaultWiringTest = 15,    // the self-test runs (hold the robot upright) or could not decide
};

// The blackbox packs a fault code in 4 bits (storage/blackbox.hpp).
const uint8_t kFaultCodeCount = 16;

// The more important of two codes (kFaultNone loses to anything).
inline uint8_t worse_fault(uint8_t a, uint8_t b) {
  if (a == kFaultNone) return b;
  if (b == kFaultNone) return a;
  return a < b ? a : b;
}

}}  // namespace upright::fw
