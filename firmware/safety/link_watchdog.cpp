#include "safety/link_watchdog.hpp"

namespace upright { namespace fw {

LinkWatchdog::LinkWatchdog(uint16_t timeout_samples)
    : timeout_(timeout_samples == 0 ? 1 : timeout_samples), age_(0xFFFF), expiries_(0) {}

bool LinkWatchdog::step() {
  const bool was_fresh = fresh();
  if (age_ != 0xFFFF) ++age_;
  if (was_fresh && !fresh() && expiries_ != 0xFFFF) ++expiries_;
  return fresh();
}

namespace {

int16_t stick(uint16_t value_us, uint16_t dead_band_us) {
  int16_t offset = static_cast<int16_t>(static_cast<int32_t>(value_us) - kMspRcCentre);
  if (offset > 500) offset = 500;
  if (offset < -500) offset = -500;
  const int16_t band = static_cast<int16_t>(dead_band_us);
  if (offset > band) return static_cast<int16_t>(offset - band);
  if (offset < -band) return static_cast<int16_t>(offset + band);
  return 0;
}

// Rescales so that full stick is still +-500 after the dead band.
int16_t rescale(int16_t value, uint16_t dead_band_us) {
  const int16_t span = static_cast<int16_t>(500 - static_cast<int16_t>(dead_band_us));
  if (span <= 0) return 0;
  return static_cast<int16_t>(static_cast<int32_t>(value) * 500 / span);
}

}  // namespace

DriveDemand drive_demand(const MspChannels& rc, bool fresh, const DriveMapping& mapping) {
  DriveDemand demand = {0, 0};
  if (!fresh || mapping.forward_channel >= kMspChannels || mapping.turn_channel >= kMspChannels) {
    return demand;
  }
  demand.forward = rescale(stick(rc.value[mapping.forward_channel], mapping.dead_band_us),
                           mapping.dead_band_us);
  demand.turn = rescale(stick(rc.value[mapping.turn_channel], mapping.dead_band_us),
                        mapping.dead_band_us);
  return demand;
}

}}  // namespace upright::fw
