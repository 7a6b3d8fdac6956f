// Low-battery cut-off from the ADC reading of a resistor divider.
//
// Motor current pulls the pack voltage down for milliseconds at a time, so a
// single low reading does not trip: trip_samples consecutive readings below
// the cut-off do. Once tripped it stays low until trip_samples consecutive
// readings reach the higher recovery threshold (hysteresis), so a pack that
// recovers a little when the motors stop does not re-arm the robot. It starts
// low: the battery is unknown until it has been measured.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

// ADC counts for a battery voltage: pin volts = battery volts / divider,
// counts = pin volts / reference * full_scale. Meant for compile-time
// constants (it uses 64-bit arithmetic).
constexpr uint16_t battery_adc_counts(uint32_t battery_mV, uint32_t divider_ratio_permille,
                                      uint32_t reference_mV, uint32_t full_scale = 1024) {
  return static_cast<uint16_t>(static_cast<uint64_t>(battery_mV) * 1000u * full_scale /
                               (static_cast<uint64_t>(divider_ratio_permille) * reference_mV));
}

// The pack voltage in 0.1 V (MSP ANALOG's unit) per ADC count, in Q16: the
// inverse of battery_adc_counts, a compile-time constant so that the step
// converts with one 32-bit multiply (a count times the 64-bit formula's
// numerator would overflow 32 bits).
constexpr uint32_t battery_decivolts_per_count_q16(uint32_t divider_ratio_permille, uint32_t reference_mV,
                                                   uint32_t full_scale = 1024) {
  return static_cast<uint32_t>(static_cast<uint64_t>(divider_ratio_permille) * reference_mV * 65536u /
                               (static_cast<uint64_t>(full_scale) * 1000u * 100u));
}

// Rounded to the nearest 0.1 V and held at 25.5 V, the most a byte carries.
inline uint8_t battery_decivolts(uint16_t adc_counts, uint32_t decivolts_per_count_q16) {
  const uint32_t decivolts = (adc_counts * decivolts_per_count_q16 + 32768u) >> 16;
  return static_cast<uint8_t>(decivolts > 255u ? 255u : decivolts);
}

struct BatteryConfig {
  uint16_t cutoff_counts;   // below this: low
  uint16_t recover_counts;  // at least this: fine again (>= cutoff_counts)
  uint16_t trip_samples;    // consecutive readings to change state
};

class BatteryMonitor {
 public:
  explicit BatteryMonitor(const BatteryConfig& config);

  // One ADC reading; returns true while the battery counts as low.
  bool update(uint16_t adc_counts);

  bool low() const { return low_; }
  uint16_t last_counts() const { return last_; }

 private:
  BatteryConfig config_;
  bool low_;
  uint16_t run_;   // consecutive readings arguing for the other state
  uint16_t last_;
};

}}  // namespace upright::fw
