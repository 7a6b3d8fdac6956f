// AVR program: the static arithmetic's inline-assembly helpers (and clamp's
// fast paths) against their exact model in plain C (avr-gcc's own 32- and
// 64-bit arithmetic), over every input or a dense set; it sends the
// mismatch counts over the UART and sleeps with interrupts off. Built from
// templates/static/fixed_arith.hpp and .cpp alone, as the firmware builds them.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "fixed_arith.hpp"

namespace upright {
namespace fixed {

// Every normalised divisor with the reciprocal the atan2 pairs it with, and
// with an arbitrary second factor (every byte pattern of both operands).
uint32_t residual_mismatches() {
  uint32_t bad = 0;
  for (uint32_t d = 0x8000; d <= 0xFFFF; ++d) {
    const uint16_t rs[2] = {reciprocal((uint16_t)d), (uint16_t)(d * 40503u)};
    for (uint16_t r : rs) {
      const int16_t exact = (int16_t)((int32_t)(kTwoPow31 - (uint32_t)d * r) >> 8);
      if (residual_q23((uint16_t)d, r) != exact) ++bad;
    }
  }
  return bad;
}

// Every 16-bit a at eight 8-bit factors, and every 8-bit b at four a.
uint32_t mul_u8_mismatches() {
  uint32_t bad = 0;
  const uint8_t bs[8] = {0, 1, 2, 0x55, 0x7F, 0x80, 0xAA, 0xFF};
  for (uint32_t a = 0; a <= 0xFFFF; ++a)
    for (uint8_t b : bs)
      if (mul_u8_hi((uint16_t)a, b) != (uint16_t)(((uint32_t)a * b) >> 8)) ++bad;
  const uint16_t as[4] = {0xFFFF, 0x8001, 0x00FF, 0x1234};
  for (uint16_t a : as)
    for (uint16_t b = 0; b <= 0xFF; ++b)
      if (mul_u8_hi(a, (uint8_t)b) != (uint16_t)(((uint32_t)a * b) >> 8)) ++bad;
  return bad;
}

// Every gyro reading, at the seed's two halvings.
uint32_t gyro_mismatches() {
  const int8_t halvings = 2;
  uint32_t bad = 0;
  for (int32_t g = -32768; g <= 32767; ++g)
    if (gyro_to_rate((int16_t)g, halvings) != g * ((int32_t)1 << (16 - halvings))) ++bad;
  return bad;
}

// The two out-of-line routines at pseudo-random operands of every
// magnitude: mul16_hi is floor(x k / 2^16) exactly, mul_hi at most 2 below
// floor(x k / 2^32).
uint32_t mul_hi_mismatches() {
  uint32_t bad = 0;
  uint32_t random = 7;
  for (uint16_t i = 0; i < 4000; ++i) {
    random = random * 1664525u + 1013904223u;
    const int32_t x = (int32_t)random >> (i % 32);
    random = random * 1664525u + 1013904223u;
    const int32_t k = (int32_t)random >> ((i / 32) % 32);
    const int64_t wide = ((int64_t)x * k) >> 32;
    const int64_t below = wide - mul_hi(x, k);
    if (below < 0 || below > 2) ++bad;
    const int64_t half = ((int64_t)(int16_t)x * k) >> 16;
    if (half >= INT32_MIN && half <= INT32_MAX && mul16_hi((int16_t)x, k) != half) ++bad;
  }
  return bad;
}

// add_40 against the 40-bit sum in plain C: every step byte pattern's edges
// (0, +-1, the byte and sign boundaries) and a pseudo-random spread, at
// tilts that carry or borrow through every byte, with every low byte.
uint32_t add_40_mismatches() {
  uint32_t bad = 0;
  const int32_t steps[12] = {0, 1, -1, 255, 256, -256, -257, 65535L, -65536L, 16777215L, -16777216L, 2147483647L};
  const int32_t tilts[6] = {0, -1, 255, -256, 16777215L, -2147483647L};
  uint32_t random = 1;
  for (uint16_t k = 0; k < 12 + 100; ++k) {
    random = random * 1664525u + 1013904223u;
    const int32_t step = k < 12 ? steps[k] : (int32_t)random >> (k % 24);
    for (int32_t tilt : tilts)
      for (uint16_t low = 0; low <= 0xFF; ++low) {
        int32_t whole = tilt;
        uint8_t l = (uint8_t)low;
        add_40(whole, l, step);
        const int32_t hi = (int32_t)((uint32_t)tilt + (uint32_t)(step >> 8) + ((low + (uint16_t)(step & 0xFF)) >> 8));
        if (whole != hi || l != (uint8_t)(low + (uint16_t)step)) ++bad;
      }
  }
  return bad;
}

// clamp's 16-bit fast paths against the two plain 32-bit compares, at a
// constant limit (as every call site has one): x around each edge the fast
// paths test (+-limit, +-its whole multiples of 2^16, the halves' 0 / -1
// boundaries), and a coarse sweep of the whole int32 range.
int32_t clamp_model(int32_t x, int32_t limit) { return x > limit ? limit : x < -limit ? -limit : x; }

template <int32_t Limit>
uint32_t clamp_mismatches_at() {
  uint32_t bad = 0;
  const int32_t whole = (Limit >> 16) * 65536L;
  const int32_t edges[8] = {Limit, -Limit, whole, -whole, 0, -1, 65535L, -65536L};
  for (int32_t e : edges)
    for (int32_t dx = -300; dx <= 300; ++dx)
      if (clamp(e + dx, Limit, 0) != clamp_model(e + dx, Limit)) ++bad;
  for (int32_t x = -2147483647L; x < 2147483647L - 40009L * 8; x += 40009L * 8)
    if (clamp(x, Limit, 0) != clamp_model(x, Limit)) ++bad;
  return bad;
}

// The seed's limits (both kinds: kTiltSetpointLimit, kMaxWheelSpeed,
// kMaxWheelStep, kMaxGyroBias) and a few beside them.
uint32_t clamp_mismatches() {
  return clamp_mismatches_at<3806630L>() + clamp_mismatches_at<2621440L>() + clamp_mismatches_at<40053L>() +
         clamp_mismatches_at<8388352L>() + clamp_mismatches_at<1>() + clamp_mismatches_at<65535L>() +
         clamp_mismatches_at<65536L>() + clamp_mismatches_at<2147418111L>();
}

}  // namespace fixed
}  // namespace upright

namespace {

void send(uint8_t b) {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  UDR0 = b;
}

void send32(uint32_t v) {
  for (uint8_t i = 0; i < 4; ++i) send((uint8_t)(v >> (8 * i)));
}

}  // namespace

int main() {
  UBRR0H = 0;
  UBRR0L = (uint8_t)(F_CPU / 8 / 115200 - 1);  // 115200 baud, double speed
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
  UCSR0B = _BV(TXEN0);
  send('A');
  send32(upright::fixed::residual_mismatches());
  send32(upright::fixed::mul_u8_mismatches());
  send32(upright::fixed::gyro_mismatches());
  send32(upright::fixed::clamp_mismatches());
  send32(upright::fixed::add_40_mismatches());
  send32(upright::fixed::mul_hi_mismatches());
  send('Z');
  while (!(UCSR0A & _BV(TXC0))) {
  }
  cli();
  sleep_enable();
  sleep_cpu();
}
