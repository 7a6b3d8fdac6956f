// The fixed-point atan2 of templates/static/fixed_arith.hpp, line for line
// on the host, and the proof of its error bound (fixed_atan.cpp).
//
// The generated atan2 reduces to one octant, reflects above 3/8 (t <= 5/11),
// divides with a reciprocal read off a flash table (linear interpolation
// between 33 entries at an 8-bit fraction, then a first-order correction by the exactly measured
// residual) and reads atan(t) = t - g(t) off a second table of
// g(t) = t - atan(t), again interpolated: no division, no Newton iteration,
// no polynomial.
#pragma once

#include <cstdint>
#include <vector>

namespace upright::fixedpoint::atan_impl {

constexpr int kReciprocalSegmentBits = 5;  // 32 segments of d in [2^15, 2^16)
constexpr int kExcessSegmentBits = 8;      // segments of t of width 2^-8
constexpr int kExcessFracBits = 21;        // g(t) in Q21

// The integers the generated code's atan2 uses.
struct AtanConstants {
  std::vector<uint16_t> reciprocal;  // 2^31 / d at d = 2^15 + 2^10 i, rounded (the first held at 65535)
  std::vector<uint16_t> excess;      // t - atan(t) at t = i / 256, Q21, rounded
  uint32_t quarter_pi_q32 = 0;
  int32_t half_pi = 0, pi = 0;  // in the tilt format
  int octant_shift = 0;         // Q32 -> tilt format
};

AtanConstants make_constants(int tilt_frac);

uint16_t reciprocal(const AtanConstants& k, uint16_t d);
uint32_t ratio_q31(const AtanConstants& k, uint16_t n, uint16_t d);
uint32_t atan_small(const AtanConstants& k, uint32_t t_q31);
int32_t accel_tilt(const AtanConstants& k, int16_t accel_x, int16_t accel_z);

struct AtanBound {
  double max_eps = 0;      // largest |1 - d r / 2^31| over every normalised d (exhaustive)
  double ratio_error = 0;  // ratio_q31 against n / d (units of t)
  double table_error = 0;  // atan_small against atan(t), given its t (rad)
};

// Proves the bounds of the constants' atan2 (every divisor checked; the
// table's chord error from g'' on each segment); throws std::runtime_error
// when an intermediate would leave its container.
AtanBound prove_atan(const AtanConstants& k);

}  // namespace upright::fixedpoint::atan_impl
