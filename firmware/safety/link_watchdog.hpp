// Drive commands from the link expire: a robot whose Bluetooth link drops
// stops instead of driving on the last stick position (BalancingWii's
// behaviour). Time is counted in control steps.
#pragma once

#include <stdint.h>

#include "protocol/msp_messages.hpp"

namespace upright { namespace fw {

class LinkWatchdog {
 public:
  // timeout_samples = floor(timeout_s * control_rate_hz), at least 1.
  explicit LinkWatchdog(uint16_t timeout_samples);

  // A valid drive command (SET_RAW_RC) arrived since the last step.
  void command_received() { age_ = 0; }

  // Once per control step. A command is in force on the steps after it
  // arrived while fewer than timeout_samples steps have passed, so it has
  // expired by the step at which the timeout has elapsed.
  bool step();

  bool fresh() const { return age_ < timeout_; }
  uint16_t expiries() const { return expiries_; }

 private:
  uint16_t timeout_;
  uint16_t age_;       // steps since the last command
  uint16_t expiries_;  // fresh -> expired transitions
};

// Forward and turn demands in [-500, 500] (per mille of half the stick
// range), taken from RC channels; zero when the link has expired or inside
// the dead band around the centre.
struct DriveDemand {
  int16_t forward;
  int16_t turn;
};

struct DriveMapping {
  uint8_t forward_channel;   // kRcPitch for EZ-GUI's stick
  uint8_t turn_channel;      // kRcRoll
  uint16_t dead_band_us;     // around 1500
};

DriveDemand drive_demand(const MspChannels& rc, bool fresh, const DriveMapping& mapping);

}}  // namespace upright::fw
