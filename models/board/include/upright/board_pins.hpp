// Where the PIL board's virtual parts touch the simulated ATmega328P.
//
// This is the one place that knows the wiring. The defaults mirror
// firmware/board/pins.hpp (the firmware's Arduino Nano map; that header
// includes <avr/io.h>, so the host cannot include it): change both together.
// As the firmware map and firmware/README.md say:
//   - DIR high drives a wheel forward on both sides (the mirrored right
//     motor has one coil's leads swapped in the wiring);
//   - the debug pin, high while the firmware runs its control step (the
//     cycle counters): D7 (PD7), stepper build only.
#pragma once

#include <array>

#include "upright/mpu6050.hpp"

namespace upright {

// A port pin of the ATmega328P: port 'B', 'C' or 'D', bit 0..7.
struct AvrPin {
  char port = 0;       // 0: not connected
  int bit = 0;
  bool connected() const { return port != 0; }
};

// A4988 STEP/DIR per wheel (0 = left, 1 = right) and the shared ENABLE.
struct StepperPins {
  std::array<AvrPin, 2> step{{{'D', 2}, {'D', 4}}};
  std::array<AvrPin, 2> dir{{{'D', 3}, {'D', 5}}};
  std::array<int, 2> dir_level_forward{{1, 1}};  // DIR level that counts a step forward
  AvrPin enable{'B', 0};                          // active low: drivers on while low
};

// TB6612FNG per wheel: PWM plus IN1/IN2 (10 forward, 01 reverse, 11 brake,
// 00 coast), STBY high = on; quadrature encoder lines driven by the board.
struct DcPins {
  std::array<AvrPin, 2> pwm{{{'D', 6}, {'D', 5}}};
  std::array<AvrPin, 2> in1{{{'B', 0}, {'B', 2}}};
  std::array<AvrPin, 2> in2{{{'B', 1}, {'B', 3}}};
  AvrPin standby{'B', 4};
  std::array<AvrPin, 2> encoder_a{{{'D', 2}, {'D', 3}}};
  std::array<AvrPin, 2> encoder_b{{{'D', 4}, {'D', 7}}};
};

struct BoardPins {
  StepperPins stepper;
  DcPins dc;
  AvrPin debug{'D', 7};        // optional; {} disconnects it
  AvrPin sda{'C', 4};          // held low by the bus fault
  int battery_adc_channel = 0; // A0, behind the spec's divider
  ImuMounting imu_mounting = ImuMounting::as_specified;  // the MPU6050 board as fitted
};

}  // namespace upright
