// upright firmware: set-up, then one control step per Timer2 tick forever.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>

#include "app/robot.hpp"
#include "board/pins.hpp"
#include "drivers/battery_adc.hpp"
#include "drivers/control_timer.hpp"
#include "drivers/twi.hpp"
#include "drivers/uart.hpp"
#include "upright_firmware_config.hpp"

int main() {
  using namespace upright::fw;
  // After a watchdog reset the watchdog stays on at its shortest period
  // (15 ms); the C start-up before main takes well under 1 ms, so turning it
  // off here is in time, and set-up (the sensor's 100 ms reset) can finish.
  MCUSR = 0;
  wdt_disable();
  uart_init(config::kUbrr);
  twi_init(config::kTwiBitRate);
  battery_adc_init(pins::kBatteryAdcChannel);
  sei();  // the UART may answer during the sensor's 100 ms reset
  robot_init();
  control_timer_init(config::kControlTimerClockSelect, config::kControlTimerTop);
  // A hung step (never seen: every wait is bounded) resets the robot with
  // its motors off; 60 ms is 30 steps at 500 Hz.
  wdt_enable(WDTO_60MS);
#if !UPRIGHT_CONFIG_DC_MOTOR
  DDRD |= pins::kDebugStep;
#endif
  for (;;) {
    const uint8_t missed = control_timer_wait();
    wdt_reset();
#if !UPRIGHT_CONFIG_DC_MOTOR
    PORTD |= pins::kDebugStep;  // two cycles (sbi/cbi) added to the step
#endif
    robot_step(missed);
#if !UPRIGHT_CONFIG_DC_MOTOR
    PORTD &= static_cast<uint8_t>(~pins::kDebugStep);
#endif
  }
}
