#include "drivers/dc_motor.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

#include "board/pins.hpp"
#include "common/flash_table.hpp"

namespace upright { namespace fw {

namespace {

volatile int32_t g_left_counts;
volatile int32_t g_right_counts;
volatile uint16_t g_errors;
volatile uint8_t g_last_pins;

void set_bridge(uint8_t in1, uint8_t in2, int16_t duty, volatile uint8_t& ocr) {
  if (duty > 0) {
    PORTB = static_cast<uint8_t>((PORTB | in1) & ~in2);
  } else if (duty < 0) {
    PORTB = static_cast<uint8_t>((PORTB | in2) & ~in1);
  } else {
    PORTB &= static_cast<uint8_t>(~(in1 | in2));  // both low: the motor coasts
  }
  const int16_t magnitude = duty < 0 ? static_cast<int16_t>(-duty) : duty;
  ocr = static_cast<uint8_t>(magnitude > 255 ? 255 : magnitude);
}

}  // namespace

// Quadrature step for (previous AB << 2 | current AB), A in bit 1: +1 when A
// leads B (forward: 00 10 11 01), -1 backwards, 0 for no change, and 2 for an
// impossible jump (both channels changed between two interrupts).
extern const int8_t kQuadratureTable[16] UPRIGHT_FLASH;
const int8_t kQuadratureTable[16] UPRIGHT_FLASH = {0, -1, 1, 2, 1, 0, 2, -1, -1, 2, 0, 1, 2, 1, -1, 0};

void dc_motor_init() {
  PORTB &= static_cast<uint8_t>(~pins::kDriverStandby);
  DDRB |= pins::kLeftIn1 | pins::kLeftIn2 | pins::kRightIn1 | pins::kRightIn2 | pins::kDriverStandby;
  DDRD |= pins::kPwmLeft | pins::kPwmRight;
  // Timer0: phase-correct 8-bit PWM, non-inverting on OC0A and OC0B, clock / 1:
  // 16 MHz / 510 = 31.4 kHz, above hearing.
  OCR0A = 0;
  OCR0B = 0;
  TCCR0A = _BV(COM0A1) | _BV(COM0B1) | _BV(WGM00);
  TCCR0B = _BV(CS00);
  // Encoders: inputs with pull-ups, one pin-change interrupt for port D.
  const uint8_t encoder = pins::kLeftEncoderA | pins::kLeftEncoderB | pins::kRightEncoderA |
                          pins::kRightEncoderB;
  DDRD &= static_cast<uint8_t>(~encoder);
  PORTD |= encoder;
  g_last_pins = PIND;
  PCMSK2 = encoder;  // PCINT16..23 are PD0..PD7
  PCIFR = _BV(PCIF2);
  PCICR |= _BV(PCIE2);
}

void dc_motor_enable(bool on) {
  if (on) {
    PORTB |= pins::kDriverStandby;
  } else {
    PORTB &= static_cast<uint8_t>(~pins::kDriverStandby);
  }
}

void dc_motor_command(int16_t left, int16_t right) {
  set_bridge(pins::kLeftIn1, pins::kLeftIn2, left, OCR0A);
  set_bridge(pins::kRightIn1, pins::kRightIn2, right, OCR0B);
}

int32_t dc_encoder_left() {
  int32_t c;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { c = g_left_counts; }
  return c;
}

int32_t dc_encoder_right() {
  int32_t c;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { c = g_right_counts; }
  return c;
}

uint16_t dc_encoder_errors() {
  uint16_t e;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { e = g_errors; }
  return e;
}

}}  // namespace upright::fw

namespace fw = upright::fw;

namespace {

inline uint8_t ab(uint8_t port, uint8_t a, uint8_t b) {
  return static_cast<uint8_t>(((port & a) ? 2 : 0) | ((port & b) ? 1 : 0));
}

inline void count(volatile int32_t& counts, uint8_t before, uint8_t now) {
  const int8_t step = static_cast<int8_t>(fw::flash_read_u8(
      reinterpret_cast<const uint8_t*>(&fw::kQuadratureTable[(before << 2) | now])));
  if (step == 2) {
    if (fw::g_errors != 0xFFFF) ++fw::g_errors;
  } else {
    counts += step;
  }
}

}  // namespace

ISR(PCINT2_vect) {
  namespace pins = fw::pins;
  const uint8_t now = PIND;
  const uint8_t before = fw::g_last_pins;
  fw::g_last_pins = now;
  count(fw::g_left_counts, ab(before, pins::kLeftEncoderA, pins::kLeftEncoderB),
        ab(now, pins::kLeftEncoderA, pins::kLeftEncoderB));
  count(fw::g_right_counts, ab(before, pins::kRightEncoderA, pins::kRightEncoderB),
        ab(now, pins::kRightEncoderA, pins::kRightEncoderB));
}
