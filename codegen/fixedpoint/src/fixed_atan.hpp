// The fixed-point atan2 of templates/controller.cpp.mustache, line for line
// on the host, and the analysis of its error (fixed_atan.cpp).
#pragma once

#include <cstdint>
#include <vector>

namespace upright::fixedpoint::atan_impl {

// The integers the generated code's atan2 uses.
struct AtanConstants {
  int32_t seed_a = 0;      // kRecipSeedA: 2^15 x 48/17
  uint16_t seed_b = 0;     // kRecipSeedB: 2^15 x 32/17
  uint32_t quarter_pi_q32 = 0;
  int32_t half_pi = 0, pi = 0;  // in the tilt format
  int octant_shift = 0;         // Q32 -> tilt format
  std::vector<int16_t> c;       // Horner coefficients, Q18, c[0] = 0
};

AtanConstants make_constants(int tilt_frac, const std::vector<int16_t>& coefficients);

uint16_t reciprocal(const AtanConstants& k, uint16_t d);
uint32_t ratio_q33(const AtanConstants& k, uint16_t n, uint16_t d);
uint32_t atan_small(const AtanConstants& k, uint32_t t_q33);
int32_t accel_tilt(const AtanConstants& k, int16_t accel_x, int16_t accel_z);

struct AtanDesign {
  std::vector<int16_t> coefficients;  // Q18, c[0] = 0
  double poly_error = 0;              // atan_small against atan, given an exact t (rad)
  double ratio_error = 0;             // ratio_q33 against n / d (absolute)
  double max_eps = 0;                 // largest |1 - d r / 2^31| of the reciprocal
};

// The smallest polynomial whose error meets `target_rad`; errors found by
// exhaustive evaluation over every 16-bit input (v) and every divisor d.
AtanDesign design_atan(double target_rad);

}  // namespace upright::fixedpoint::atan_impl
