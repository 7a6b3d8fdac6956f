#include "drivers/mpu6050.hpp"

#include <util/delay.h>

#include "drivers/control_timer.hpp"
#include "drivers/twi.hpp"
#include "upright_firmware_config.hpp"

namespace upright { namespace fw {

namespace {

// Register map (MPU-6000/6050 Register Map and Descriptions, rev. 4.2).
const uint8_t kRegSampleRateDivider = 0x19;
const uint8_t kRegConfig = 0x1A;
const uint8_t kRegGyroConfig = 0x1B;
const uint8_t kRegAccelConfig = 0x1C;
const uint8_t kRegAccelXoutH = 0x3B;
const uint8_t kRegPowerManagement1 = 0x6B;
const uint8_t kRegWhoAmI = 0x75;
const uint8_t kDeviceReset = 0x80;
const uint8_t kClockPllGyroX = 0x01;  // more stable than the internal oscillator

uint8_t fault_of(TwiResult r) { return r == kTwiOk ? kFaultNone : kFaultImuAbsent; }

// WHO_AM_I, then the configuration; the device reset (100 ms) only at start,
// never while the control loop runs.
uint8_t configure(bool reset_device) {
  const uint8_t a = config::kImuAddress;
  uint8_t id = 0;
  TwiResult r = twi_read_registers(a, kRegWhoAmI, &id, 1);
  if (r != kTwiOk) return kFaultImuAbsent;
  // Bits 6..1 hold the address bits; bits 7 and 0 are reserved.
  if ((id & 0x7E) != (config::kMpuWhoAmI & 0x7E)) return kFaultImuWrongId;
  if (reset_device) {
    r = twi_write_register(a, kRegPowerManagement1, kDeviceReset);
    _delay_ms(100);  // the register reset takes up to 100 ms (datasheet 4.28)
  }
  if (r == kTwiOk) r = twi_write_register(a, kRegPowerManagement1, kClockPllGyroX);
  if (r == kTwiOk) r = twi_write_register(a, kRegSampleRateDivider, config::kMpuSampleRateDivider);
  if (r == kTwiOk) r = twi_write_register(a, kRegConfig, config::kMpuConfig);
  if (r == kTwiOk) r = twi_write_register(a, kRegGyroConfig, config::kMpuGyroConfig);
  if (r == kTwiOk) r = twi_write_register(a, kRegAccelConfig, config::kMpuAccelConfig);
  return fault_of(r);
}

}  // namespace

uint8_t mpu6050_init() { return configure(true); }

bool mpu6050_read_image(uint8_t* image) {
  return twi_read_registers(config::kImuAddress, kRegAccelXoutH, image, kMpuImageBytes) == kTwiOk;
}

void mpu6050_start_read(uint8_t* image) {
  twi_burst_start(config::kImuAddress, kRegAccelXoutH, image, kMpuImageBytes);
}

bool mpu6050_finish_read(uint8_t deadline) {
  control_timer_sleep_while(twi_burst_state_byte(), kTwiBurstBusy, deadline);
  const TwiBurst state = twi_burst_state();
  if (state == kTwiBurstBusy) twi_burst_abort(config::kTwiBitRate);
  return state == kTwiBurstDone;
}

uint8_t mpu6050_recover() {
  twi_recover_bus(config::kTwiBitRate);
  return configure(false);
}

}}  // namespace upright::fw
