#include "safety/supervisor.hpp"

namespace upright { namespace fw {

Supervisor::Supervisor(const SupervisorConfig& config)
    : config_(config), armed_(false), upright_run_(0), reported_(kFaultNone), arm_count_(0) {}

bool Supervisor::update(const SupervisorInputs& in) {
  const uint8_t active = worse_fault(in.sensor_fault, in.system_fault);
  if (armed_) {
    uint8_t reason = active;
    if (reason == kFaultNone && beyond(in.tilt, config_.fall_cutoff)) reason = kFaultFall;
    if (reason != kFaultNone) {
      armed_ = false;
      upright_run_ = 0;
      reported_ = reason;
    }
    return armed_;
  }

  if (active != kFaultNone) reported_ = active;
  // Beyond the re-arm angle only for the first arming, and only held still:
  // a moving sample there restarts the hold.
  const bool held_first = arm_count_ == 0 && !in.moving;
  const int16_t bound = held_first && config_.first_arm_tilt > config_.rearm_tilt ? config_.first_arm_tilt
                                                                                   : config_.rearm_tilt;
  if (active != kFaultNone || !in.calibrated || beyond(in.tilt, bound)) {
    upright_run_ = 0;
    return false;
  }
  if (upright_run_ != 0xFFFF) ++upright_run_;
  if (upright_run_ >= config_.rearm_hold_samples) {
    armed_ = true;
    reported_ = kFaultNone;
    if (arm_count_ != 0xFFFF) ++arm_count_;
  }
  return armed_;
}

}}  // namespace upright::fw
