// The fixed-point arithmetic every generated controller is built from, the
// same for every robot: the shared blocks (cascade_blocks.inc) and the motor
// stages are written in it, and generated/<robot>/ keeps only that robot's
// constants and formats. It is the arithmetic an 8-bit AVR does cheaply:
// every product is built from 16 x 16 -> 32-bit multiplies (mul_hi, mul16_hi, mul_ss; a gain's product as narrow
// as its error budget allows, see product()), every shift is by whole bytes
// (a left one by at most seven more doublings), nothing is wider than 32 bits
// and nothing divides. codegen/fixedpoint's analyser mirrors it operation for
// operation (fixed_atan.hpp for the atan2) and proves every range and error
// bound from that; tests/fixedpoint checks it on its own, on the host
// (test_fixed_arith.cpp) and on the simulated AVR (avr_arithmetic.cpp).
// fixed_arith.cpp holds what must exist once: the AVR's two out-of-line
// multiply routines and the atan2's tables. Only <stdint.h>, no float, no
// heap, as for generated code.
#ifndef UPRIGHT_FIXED_ARITH_HPP
#define UPRIGHT_FIXED_ARITH_HPP

#include <stdint.h>

// Test builds may count saturations per site.
#ifndef UPRIGHT_SATURATED
#define UPRIGHT_SATURATED(site) ((void)(site))
#endif

#define UPRIGHT_ALWAYS_INLINE __attribute__((always_inline)) inline

// The atan2's two tables live in flash on the AVR (read with LPM through Z,
// as avr-libc's pgm_read_word does), in memory elsewhere.
#if defined(__AVR__)
#define UPRIGHT_FIXED_FLASH __attribute__((__progmem__))
#else
#define UPRIGHT_FIXED_FLASH
#endif

#if defined(__AVR__)
// mul_hi and mul16_hi on the AVR (fixed_arith.cpp): one routine each serves
// every call site; inline, each copy cost about 200 bytes of flash.
extern "C" int32_t upright_mul_hi(int32_t x, int32_t k);
extern "C" int32_t upright_mul16_hi(int16_t x, int32_t k);
#endif

namespace upright {
namespace fixed {

const uint32_t kTwoPow31 = 2147483648u;      // 2^31
const uint32_t kQuarterPiQ32 = 3373259426u;  // pi/4 rad in Q32, rounded

// 2^31 / d at d = 2^15 + 2^10 i, rounded; the first (2^16) held at 65535.
const uint8_t kReciprocalEntries = 33;
extern const uint16_t kReciprocalTable[kReciprocalEntries] UPRIGHT_FIXED_FLASH;

// g(t) = t - atan(t) at t = i / 256 up to just past 5/11, Q21, rounded.
const uint8_t kAtanExcessEntries = 118;
extern const uint16_t kAtanExcessTable[kAtanExcessEntries] UPRIGHT_FIXED_FLASH;

// Internal linkage on purpose: every controller gets its own copy of each
// helper, so that avr-gcc inlines them, allocates registers across them and
// drops the unused ones as it would within one file.
namespace {

// ---------------------------------------------------------------- products


// A 32-bit value's two halves. avr-gcc forms a 16 x 16 -> 32 product
// (__mulhisi3 and its kin) only when it sees 16-bit operands; read through a
// union (GNU C++ defines this), the halves are plain register pairs.
#if __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the halves below assume a little-endian target (AVR and x86 are)"
#endif
union Halves {
  int32_t whole;
  struct {
    uint16_t lo;
    int16_t hi;
  } half;
};

// Hides where a 16-bit value came from: after inlining, avr-gcc otherwise
// sees the upper half of a 32-bit value as that value shifted and forms a
// 32 x 32 product (__mulsi3) instead of the 16 x 16 one. Bit-identical.
template <typename T>
inline T opaque(T x) {
  asm("" : "+r"(x));
  return x;
}

// The three exact 16 x 16 -> 32-bit products everything else is built from.
// On the AVR each is four hardware MULs inline: libgcc's __mulhisi3 family
// costs a call and a nested call each, and -Os does not inline it. MULS and
// MULSU read r16..r23 (constraint "a"); MUL leaves its product in r1:r0, and
// r1 is avr-gcc's zero register, cleared again at the end. After a MULSU or
// MULS the carry is the product's sign bit: sbc of the zero byte extends it.
// Elsewhere (SIL on the host) plain C computes the same exact products.
#if defined(__AVR__)
UPRIGHT_ALWAYS_INLINE int32_t mul_ss(int16_t a, int16_t b) {
  int32_t p;
  uint8_t zero;
  asm("clr %[z]\n\t"
      "mul %A[a], %A[b]\n\t"  // a_lo b_lo
      "movw %A[p], r0\n\t"
      "muls %B[a], %B[b]\n\t"  // a_hi b_hi
      "movw %C[p], r0\n\t"
      "mulsu %B[a], %A[b]\n\t"  // a_hi b_lo, signed
      "sbc %D[p], %[z]\n\t"
      "add %B[p], r0\n\t"
      "adc %C[p], r1\n\t"
      "adc %D[p], %[z]\n\t"
      "mulsu %B[b], %A[a]\n\t"  // b_hi a_lo, signed
      "sbc %D[p], %[z]\n\t"
      "add %B[p], r0\n\t"
      "adc %C[p], r1\n\t"
      "adc %D[p], %[z]\n\t"
      "clr r1"
      : [p] "=&r"(p), [z] "=&r"(zero)
      : [a] "a"(a), [b] "a"(b));
  return p;
}

UPRIGHT_ALWAYS_INLINE int32_t mul_su(int16_t a, uint16_t b) {
  int32_t p;
  uint8_t zero;
  asm("clr %[z]\n\t"
      "mul %A[a], %A[b]\n\t"  // a_lo b_lo
      "movw %A[p], r0\n\t"
      "mulsu %B[a], %B[b]\n\t"  // a_hi b_hi, signed
      "movw %C[p], r0\n\t"
      "mulsu %B[a], %A[b]\n\t"  // a_hi b_lo, signed
      "sbc %D[p], %[z]\n\t"
      "add %B[p], r0\n\t"
      "adc %C[p], r1\n\t"
      "adc %D[p], %[z]\n\t"
      "mul %B[b], %A[a]\n\t"  // b_hi a_lo, unsigned
      "add %B[p], r0\n\t"
      "adc %C[p], r1\n\t"
      "adc %D[p], %[z]\n\t"
      "clr r1"
      : [p] "=&r"(p), [z] "=&r"(zero)
      : [a] "a"(a), [b] "a"(b));
  return p;
}

UPRIGHT_ALWAYS_INLINE uint32_t mul_uu(uint16_t a, uint16_t b) {
  uint32_t p;
  uint8_t zero;
  asm("clr %[z]\n\t"
      "mul %A[a], %A[b]\n\t"
      "movw %A[p], r0\n\t"
      "mul %B[a], %B[b]\n\t"
      "movw %C[p], r0\n\t"
      "mul %B[a], %A[b]\n\t"
      "add %B[p], r0\n\t"
      "adc %C[p], r1\n\t"
      "adc %D[p], %[z]\n\t"
      "mul %B[b], %A[a]\n\t"
      "add %B[p], r0\n\t"
      "adc %C[p], r1\n\t"
      "adc %D[p], %[z]\n\t"
      "clr r1"
      : [p] "=&r"(p), [z] "=&r"(zero)
      : [a] "r"(a), [b] "r"(b));
  return p;
}

// floor(a b / 2^8) for an 8-bit b: two MULs (a 16 x 16 product takes four).
UPRIGHT_ALWAYS_INLINE uint16_t mul_u8_hi(uint16_t a, uint8_t b) {
  uint16_t p;
  uint8_t lo;
  asm("mul %A[a], %[b]\n\t"
      "mov %[lo], r1\n\t"
      "mul %B[a], %[b]\n\t"
      "movw %A[p], r0\n\t"
      "add %A[p], %[lo]\n\t"
      "clr r1\n\t"  // eor: the carry stays
      "adc %B[p], r1"
      : [p] "=&r"(p), [lo] "=&r"(lo)
      : [a] "r"(a), [b] "r"(b));
  return p;
}

// floor((2^31 - d r) / 2^8) modulo 2^16: bits 8..23 of -(d r), so only the
// product's lower 24 bits are formed (four MULs, no 32-bit subtraction).
UPRIGHT_ALWAYS_INLINE int16_t residual_q23(uint16_t d, uint16_t r) {
  uint16_t e;
  uint8_t b0, b1, b2;
  asm("mul %A[d], %A[r]\n\t"
      "mov %[b0], r0\n\t"
      "mov %[b1], r1\n\t"
      "mul %B[d], %B[r]\n\t"
      "mov %[b2], r0\n\t"
      "mul %A[d], %B[r]\n\t"
      "add %[b1], r0\n\t"
      "adc %[b2], r1\n\t"
      "mul %B[d], %A[r]\n\t"
      "add %[b1], r0\n\t"
      "adc %[b2], r1\n\t"
      "clr r1\n\t"
      "cp r1, %[b0]\n\t"  // the borrow of 0 - byte 0
      "clr %A[e]\n\t"
      "sbc %A[e], %[b1]\n\t"
      "clr %B[e]\n\t"
      "sbc %B[e], %[b2]"
      : [e] "=&r"(e), [b0] "=&r"(b0), [b1] "=&r"(b1), [b2] "=&r"(b2)
      : [d] "r"(d), [r] "r"(r));
  return (int16_t)e;
}

// whole:low += step, a 40-bit sum (low the fraction byte, step in its
// units): one carry chain, step's upper bytes and sign onto whole.
UPRIGHT_ALWAYS_INLINE void add_40(int32_t& whole, uint8_t& low, int32_t step) {
  uint8_t sign;
  asm("mov %[s], %D[step]\n\t"
      "lsl %[s]\n\t"        // the carry is step's sign
      "sbc %[s], %[s]\n\t"  // 0 or 0xFF
      "add %[l], %A[step]\n\t"
      "adc %A[w], %B[step]\n\t"
      "adc %B[w], %C[step]\n\t"
      "adc %C[w], %D[step]\n\t"
      "adc %D[w], %[s]"
      : [w] "+r"(whole), [l] "+r"(low), [s] "=&r"(sign)
      : [step] "r"(step));
}
#else
UPRIGHT_ALWAYS_INLINE void add_40(int32_t& whole, uint8_t& low, int32_t step) {
  const uint16_t sum = (uint16_t)(low + (uint8_t)step);  // 0..510: its bit 8 carries
  whole += (step >> 8) + (uint8_t)(sum >> 8);
  low = (uint8_t)sum;
}
UPRIGHT_ALWAYS_INLINE uint16_t mul_u8_hi(uint16_t a, uint8_t b) { return (uint16_t)(((uint32_t)a * b) >> 8); }
UPRIGHT_ALWAYS_INLINE int16_t residual_q23(uint16_t d, uint16_t r) {
  return (int16_t)((int32_t)(kTwoPow31 - (uint32_t)d * r) >> 8);
}
UPRIGHT_ALWAYS_INLINE int32_t mul_ss(int16_t a, int16_t b) { return (int32_t)a * (int32_t)b; }
UPRIGHT_ALWAYS_INLINE int32_t mul_su(int16_t a, uint16_t b) { return (int32_t)a * (int32_t)(uint32_t)b; }
UPRIGHT_ALWAYS_INLINE uint32_t mul_uu(uint16_t a, uint16_t b) { return (uint32_t)a * (uint32_t)b; }
#endif

// x * k / 2^32 from three 16 x 16 products: x_hi k_hi + floor(x_hi k_lo /
// 2^16) + floor(k_hi x_lo / 2^16). The low x low product and the two floors
// are dropped, so the result is at most 3 below the exact value.
#if defined(__AVR__)
// On the AVR: upright_mul_hi (fixed_arith.cpp), 66 cycles with its RET.
inline int32_t mul_hi(int32_t x, int32_t k) { return upright_mul_hi(x, k); }

// floor(x * k / 2^16) exactly: upright_mul16_hi (fixed_arith.cpp), 52 cycles.
inline int32_t mul16_hi(int16_t x, int32_t k) { return upright_mul16_hi(x, k); }
#else
inline int32_t mul_hi(int32_t x, int32_t k) {
  Halves hx, hk;
  hx.whole = x;
  hk.whole = k;
  return mul_ss(hx.half.hi, hk.half.hi) + (mul_su(hx.half.hi, hk.half.lo) >> 16) +
         (mul_su(hk.half.hi, hx.half.lo) >> 16);
}

// floor(x * k / 2^16) exactly, from two 16 x 16 products.
inline int32_t mul16_hi(int16_t x, int32_t k) {
  Halves hk;
  hk.whole = k;
  return mul_ss(x, hk.half.hi) + (mul_su(x, hk.half.lo) >> 16);
}
#endif

// floor(x / 2^16): the upper half of x, a register pair (no shift).
UPRIGHT_ALWAYS_INLINE int16_t hi16(int32_t x) {
  Halves h;
  h.whole = x;
  return h.half.hi;
}

// A gain's product in the form the generator chose for it (params.hpp's
// k<Gain>Form): the narrowest whose error keeps every bound within the
// spec's budgets. kWideProduct: x k / 2^32 (mul_hi, twelve MULs);
// kHalfProduct: floor(x / 2^16) k / 2^16 (mul16_hi, eight); kNarrowProduct:
// floor(x / 2^16) k for a 16-bit k (mul_ss, four, exact). `form` is a
// constant: one branch remains.
const uint8_t kWideProduct = 0;
const uint8_t kHalfProduct = 1;
const uint8_t kNarrowProduct = 2;
UPRIGHT_ALWAYS_INLINE int32_t product(int32_t x, int32_t k, uint8_t form) {
  if (form == kNarrowProduct) return mul_ss(hi16(x), (int16_t)k);
  if (form == kHalfProduct) return mul16_hi(hi16(x), k);
  return mul_hi(x, k);
}

// x * c for a 16-bit c where the product fits int32: x's lower half times c
// (16 x 16 -> 32) plus its upper half times c in the upper 16 bits (16 x 16
// -> 16, inline MULs; 1u keeps it unsigned, modulo 2^16 on either int
// width). Equal to x * c.
UPRIGHT_ALWAYS_INLINE int32_t mul_by16(int32_t x, int16_t c) {
  Halves h;
  h.whole = x;
  return (int32_t)((uint32_t)mul_su(c, h.half.lo) + ((uint32_t)(uint16_t)(1u * h.half.hi * c) << 16));
}

// u * 2^n by up to seven doublings, unrolled (avr-gcc -Os loops on a count
// above one; four cycles each); larger n by the plain shift.
UPRIGHT_ALWAYS_INLINE uint32_t doubled(uint32_t u, int8_t n) {
  if (n > 7) return u << n;
  for (int8_t i = 0; i < n; ++i) u = opaque(u + u);  // n is a constant: unrolled
  return u;
}

// v / 2^n (floor) by up to three halvings, unrolled; larger n by the plain shift.
UPRIGHT_ALWAYS_INLINE int32_t halved(int32_t v, int8_t n) {
  if (n > 3) return v >> n;
  if (n >= 1) v = opaque(v >> 1);
  if (n >= 2) v = opaque(v >> 1);
  if (n >= 3) v = opaque(v >> 1);
  return v;
}

// The gyro in the rate format: in the upper half (register moves), then
// halved down to the format by `halvings`, a constant (cheaper than a 16 x
// 16 product).
UPRIGHT_ALWAYS_INLINE int32_t gyro_to_rate(int16_t gyro, int8_t halvings) {
  Halves h;
  h.half.hi = gyro;
  h.half.lo = 0;
  return halved(h.whole, halvings);
}

// v / 2^s (floor) for s >= 0, v * 2^-s for s < 0; s is a constant. avr-gcc
// moves whole bytes but loops once per bit of the rest, so the bytes go
// first (opaque keeps it from merging the two shifts again); the result is
// that of the single shift. The generator picks right shifts of whole bytes.
UPRIGHT_ALWAYS_INLINE int32_t shift(int32_t v, int8_t s) {
  if (s >= 16) return opaque(v >> 16) >> (s - 16);
  if (s >= 8) return opaque(v >> 8) >> (s - 8);
  if (s >= 0) return v >> s;
  if (s <= -16) return (int32_t)doubled(opaque((uint32_t)v << 16), (int8_t)(-s - 16));
  if (s <= -8) return (int32_t)doubled(opaque((uint32_t)v << 8), (int8_t)(-s - 8));
  return (int32_t)doubled((uint32_t)v, (int8_t)-s);
}

// x held to +-limit, a constant. For a limit of at least 2^16, x's upper
// half tells most values well inside (|x| below the limit's whole multiples
// of 2^16) with one 16-bit compare, and of the rest its sign says which one
// 32-bit compare can bite; below 2^16 the halves decide with 16-bit
// compares. The result is that of the two 32-bit compares.
UPRIGHT_ALWAYS_INLINE int32_t clamp(int32_t x, int32_t limit, uint8_t site) {
  const int16_t whole = (int16_t)(limit >> 16);
  if (whole > 0) {
    const int16_t h = hi16(x);
    if ((uint16_t)((uint16_t)h + (uint16_t)whole) < (uint16_t)(2 * whole)) return x;
    if (h >= 0) {
      if (x <= limit) return x;
      UPRIGHT_SATURATED(site);
      return limit;
    }
    if (x >= -limit) return x;
    UPRIGHT_SATURATED(site);
    return -limit;
  }
  if (limit > 0) {  // below 2^16: inside only with an upper half of 0 or -1
    const int16_t h = hi16(x);
    const uint16_t lo = (uint16_t)x;
    if (h >= 0) {
      if (h == 0 && lo <= (uint16_t)limit) return x;
      UPRIGHT_SATURATED(site);
      return limit;
    }
    if (h == -1 && lo >= (uint16_t)(0x10000L - limit)) return x;
    UPRIGHT_SATURATED(site);
    return -limit;
  }
  if (x > limit) {
    UPRIGHT_SATURATED(site);
    return limit;
  }
  if (x < -limit) {
    UPRIGHT_SATURATED(site);
    return -limit;
  }
  return x;
}

inline int32_t abs32(int32_t x) { return x < 0 ? -x : x; }

// ---------------------------------------------------------------- atan2

// A table entry: LPM on the AVR, a plain read elsewhere.
#if defined(__AVR__)
inline uint16_t table_word(const uint16_t* entry) {
  uint16_t word;
  asm("lpm %A0, Z+\n\t"
      "lpm %B0, Z"
      : "=r"(word), "+z"(entry));
  return word;
}
#else
inline uint16_t table_word(const uint16_t* entry) { return *entry; }
#endif

// About 2^31 / d for d in [2^15, 2^16): the chord between the two entries
// around d (within 2.5e-4 relative); the caller measures what is left.
__attribute__((unused)) uint16_t reciprocal(uint16_t d) {
  const uint8_t i = (uint8_t)((d >> 10) & 31);
  const uint16_t r_lo = table_word(&kReciprocalTable[i]);
  const uint16_t drop = (uint16_t)(r_lo - table_word(&kReciprocalTable[i + 1]));
  const uint8_t f = (uint8_t)(d >> 2);  // d's place in its segment, Q8 (a 16-bit shift by 6 loops)
  return (uint16_t)(r_lo - mul_u8_hi(drop, f));
}

// n / d in Q31 for 0 <= n <= 5/11 d, d in [2^15, 2^16): t0 = n r is
// n / d (1 - eps) with eps = 1 - d r / 2^31 measured exactly; t0 (1 + eps)
// leaves eps^2 (below 3e-8).
__attribute__((unused)) uint32_t ratio_q31(uint16_t n, uint16_t d) {
  const uint16_t r = reciprocal(d);
  const int16_t eps = residual_q23(d, r);  // Q23
  const uint32_t t0 = mul_uu(n, r);
  const int32_t correction = mul_su(eps, opaque((uint16_t)(t0 >> 16))) >> 8;  // Q30
  return t0 + (uint32_t)(correction * 2);
}

// g(t) = t - atan(t) for t = t_q31 / 2^31 in [0, 5/11], Q21: the chord of g
// between t = i / 256 and (i + 1) / 256.
__attribute__((unused)) uint16_t atan_excess(uint32_t t_q31) {
  Halves h;
  h.whole = (int32_t)t_q31;
  const uint8_t i = (uint8_t)((uint16_t)h.half.hi >> 7);                    // t_q31 >> 23
  const uint16_t f = (uint16_t)(opaque((uint16_t)(t_q31 >> 8)) << 1);  // t's place in the segment, Q16
  const uint16_t g_lo = table_word(&kAtanExcessTable[i]);
  const uint16_t rise = (uint16_t)(table_word(&kAtanExcessTable[i + 1]) - g_lo);
  return (uint16_t)(g_lo + (uint16_t)(mul_uu(rise, f) >> 16));
}

// When the tilt format is Q32 floored by one byte (octant shift 8, a
// filter time constant under about 14 s): atan(t) = 2 t_q31 - 2^11 g in Q32
// has 2^11 g whole in it (8 g), so the floor falls on 2 t_q31 alone.
const int32_t kQuarterPiTilt = (int32_t)(kQuarterPiQ32 >> 8);

// Tilt from gravity, atan2(-accel_x, accel_z), in a robot's tilt format:
// Q32 floored by octant_shift, with half_pi_tilt and pi_tilt rounded to it (all three
// constants, so that one branch remains). Octant reduction to n <= d, then
// pi/4 - atan((d - n) / (d + n)) above 3/8 keeps the ratio at most 5/11; d
// is normalised to 16 bits (the ratio is unchanged). Magnitudes are 16-bit
// (|-32768| fits); n = d (and 0 = 0) reflect to a zero ratio. The caller
// keeps it out of line.
UPRIGHT_ALWAYS_INLINE int32_t tilt_from_gravity(int16_t accel_x, int16_t accel_z, uint8_t octant_shift,
                                                int32_t half_pi_tilt, int32_t pi_tilt) {
  const uint16_t ay = accel_x < 0 ? (uint16_t)(0u - (uint16_t)accel_x) : (uint16_t)accel_x;
  const uint16_t ax = accel_z < 0 ? (uint16_t)(0u - (uint16_t)accel_z) : (uint16_t)accel_z;
  const bool swap = ay > ax;
  uint16_t n = swap ? ax : ay;
  uint16_t d = swap ? ay : ax;
  // n / d > 3/8, i.e. n > floor(3 d / 8) = floor((d + floor(d / 2)) / 4);
  // d <= 2^15 keeps d + d / 2 in 16 bits.
  const bool reflect = n > (uint16_t)((uint16_t)(d + (d >> 1)) >> 2);
  // The four folds back to the circle as bits of one byte (opaque): as
  // comparisons their operands stayed live across the ratio and the atan,
  // ten registers saved and restored. Bit 7 is accel_z's sign bit.
  uint8_t folds = (uint8_t)((uint8_t)((uint16_t)accel_z >> 8) & 0x80);
  if (accel_x >= 0) folds |= 0x40;  // y <= 0: atan2(-0.0, x < 0) is -pi
  if (swap) folds |= 0x02;
  if (reflect) folds |= 0x01;
  folds = opaque(folds);
  uint32_t t2 = 0;  // twice the reduced ratio, Q32 (its atan is t2 - 2^11 g)
  uint16_t g = 0;   // t - atan(t), Q21
  if (n != d) {
    if (reflect) {
      const uint16_t sum = (uint16_t)(d + n);  // below 2^16: n < d <= 2^15
      n = (uint16_t)(d - n);
      d = sum;
    }
    if (d < 0x100u) {
      d = (uint16_t)(d << 8);
      n = (uint16_t)(n << 8);
    }
    while (d < 0x8000u) {
      d = (uint16_t)(d << 1);
      n = (uint16_t)(n << 1);
    }
    const uint32_t t = ratio_q31(n, d);
    g = atan_excess(t);
    t2 = t << 1;
  }
  // The octant's angle in [0, pi/4], tilt format: floor(atan / 2^8), or
  // floor((pi/4 - atan) / 2^8) with the borrow of the low bytes (pi/4 in Q32
  // and t2).
  // Other formats take the Q32 angle and its floor (a constant branch).
  int32_t angle;
  if (octant_shift == 8) {
    const int32_t t2_tilt = (int32_t)(t2 >> 8);
    const int32_t g_tilt = (int32_t)doubled(g, 3);
    angle = t2_tilt - g_tilt;
    if (folds & 0x01) angle = kQuarterPiTilt - t2_tilt - ((uint8_t)t2 > (uint8_t)kQuarterPiQ32 ? 1 : 0) + g_tilt;
  } else {
    const uint32_t a = t2 - doubled(g, 11);
    angle = (int32_t)(((folds & 0x01) ? kQuarterPiQ32 - a : a) >> octant_shift);
  }
  if (folds & 0x02) angle = half_pi_tilt - angle;
  if (folds & 0x80) angle = pi_tilt - angle;
  if (folds & 0x40) angle = -angle;
  return angle;
}

}  // namespace
}  // namespace fixed
}  // namespace upright

#endif
