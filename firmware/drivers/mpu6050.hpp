// MPU6050 set-up and the per-step burst read, configured from the spec
// through the build-time config header.
#pragma once

#include <stdint.h>

#include "safety/fault_code.hpp"
#include "safety/health_monitor.hpp"

namespace upright { namespace fw {

// Resets and configures the sensor: wakes it on the gyro PLL, sets sample
// rate, DLPF, gyro and accelerometer ranges, and checks WHO_AM_I. Returns
// kFaultNone, kFaultImuAbsent (no acknowledge, or the bus hung) or
// kFaultImuWrongId.
uint8_t mpu6050_init();

// The 14-byte burst from ACCEL_XOUT_H; false when the read failed.
bool mpu6050_read_image(uint8_t* image);

// The same burst by interrupt: started at the top of the control step, so
// that the bytes cross the bus while the step does its other work, then
// awaited (asleep) at most until `deadline` timer counts into the step;
// false when it failed or timed out (the TWI is then reset).
void mpu6050_start_read(uint8_t* image);
bool mpu6050_finish_read(uint8_t deadline);

// After failed reads: frees the bus and configures the sensor again
// (without the 100 ms device reset, so the control loop keeps its rate).
// Returns what mpu6050_init() returns.
uint8_t mpu6050_recover();

}}  // namespace upright::fw
