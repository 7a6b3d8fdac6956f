// The robot specs the plant tests run on.
#pragma once

#include <string>

#include "upright/spec_loader.hpp"

namespace upright::test {

inline RobotSpec seed_spec() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"); }
inline RobotSpec dc_spec() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml"); }

constexpr double kDeg = radians_per_degree;

}  // namespace upright::test
