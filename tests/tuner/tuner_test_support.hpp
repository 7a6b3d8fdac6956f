#pragma once

#include <string>

#include "upright/controller_design.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {

inline RobotSpec seed() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"); }

// A hand-found cascade that balances the seed robot's linear loop.
inline CascadeGains balancing_gains() {
  CascadeGains g;
  g.filter_time_constant_s = 0.2;
  g.rate_lowpass_hz = 5;
  g.angle_kp = 60;
  g.angle_ki = 800;
  g.angle_kd = 0.01;
  g.speed_kp = 0.03;
  g.speed_ki = 0.01;
  return g;
}

}  // namespace upright::test
