// Arduino Nano (ATmega328P) pin map of the upright firmware. One map per
// actuator kind; firmware/README.md shows it as a wiring table.
//
// Stepper build (two A4988 carriers):        DC build (one TB6612FNG):
//   D0/D1  PD0/PD1  HC-05 TX/RX (UART)         same
//   D2     PD2      left STEP                  left encoder A   (PCINT18)
//   D3     PD3      left DIR                   right encoder A  (PCINT19)
//   D4     PD4      right STEP                 left encoder B   (PCINT20)
//   D5     PD5      right DIR                  PWMB right (OC0B)
//   D6     PD6      -                          PWMA left  (OC0A)
//   D7     PD7      debug: high during a step  right encoder B  (PCINT23)
//   D8     PB0      ENABLE, both drivers, low  AIN1
//   D9     PB1      MS1, both drivers          AIN2
//   D10    PB2      MS2                        BIN1
//   D11    PB3      MS3                        BIN2
//   D12    PB4      -                          STBY (high: driver on)
//   D13    PB5      status LED                 status LED
//   A0     PC0      battery divider            battery divider
//   A4/A5  PC4/PC5  MPU6050 SDA/SCL (TWI)      same
//
// The STEP/DIR pairs on D2..D5 and ENABLE on D8 follow the common wiring of
// Nano A4988 balancing robots; the timer compare channels OC1A/OC1B (D9/D10)
// are used as interrupts only, so those pins are free for MS1/MS2.
#pragma once

#include <avr/io.h>

namespace upright { namespace fw { namespace pins {

// Port D: UART and the motor signals.
const uint8_t kLeftStep = _BV(PD2);
const uint8_t kLeftDir = _BV(PD3);
const uint8_t kRightStep = _BV(PD4);
const uint8_t kRightDir = _BV(PD5);
// Stepper build only (D7 is an encoder line in the DC build): high while the
// control step runs, so a logic analyser or the PIL board measures its time.
const uint8_t kDebugStep = _BV(PD7);

// Port B: driver enable, microstep select, LED.
const uint8_t kStepperEnable = _BV(PB0);  // A4988 ENABLE is active low
const uint8_t kMs1 = _BV(PB1);
const uint8_t kMs2 = _BV(PB2);
const uint8_t kMs3 = _BV(PB3);
const uint8_t kLed = _BV(PB5);

// DC build.
const uint8_t kLeftEncoderA = _BV(PD2);
const uint8_t kRightEncoderA = _BV(PD3);
const uint8_t kLeftEncoderB = _BV(PD4);
const uint8_t kRightEncoderB = _BV(PD7);
const uint8_t kPwmRight = _BV(PD5);  // OC0B
const uint8_t kPwmLeft = _BV(PD6);   // OC0A
const uint8_t kLeftIn1 = _BV(PB0);
const uint8_t kLeftIn2 = _BV(PB1);
const uint8_t kRightIn1 = _BV(PB2);
const uint8_t kRightIn2 = _BV(PB3);
const uint8_t kDriverStandby = _BV(PB4);

// Port C: battery ADC channel and the TWI lines (for bus recovery).
const uint8_t kBatteryAdcChannel = 0;
const uint8_t kSda = _BV(PC4);
const uint8_t kScl = _BV(PC5);

}}}  // namespace upright::fw::pins
