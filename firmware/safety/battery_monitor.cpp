#include "safety/battery_monitor.hpp"

namespace upright { namespace fw {

BatteryMonitor::BatteryMonitor(const BatteryConfig& config)
    : config_(config), low_(true), run_(0), last_(0) {}

bool BatteryMonitor::update(uint16_t adc_counts) {
  last_ = adc_counts;
  const bool argues_for_change =
      low_ ? adc_counts >= config_.recover_counts : adc_counts < config_.cutoff_counts;
  if (!argues_for_change) {
    run_ = 0;
    return low_;
  }
  if (run_ != 0xFFFF) ++run_;
  if (run_ >= config_.trip_samples) {
    low_ = !low_;
    run_ = 0;
  }
  return low_;
}

}}  // namespace upright::fw
