// The robot specs the plant tests run on.
#pragma once

#include <string>

#include "upright/spec_loader.hpp"

namespace upright::test {

inline RobotSpec seed_spec() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"); }
inline RobotSpec dc_spec() { return load_spec(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml"); }

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

}  // namespace upright::test
