// Generated controllers register themselves here by robot name (one adapter
// object per robot, linked through the upright_sil_generated target).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "upright/sil.hpp"

namespace upright::fixedpoint {

using GeneratedFactory = std::function<std::unique_ptr<GeneratedController>()>;
bool register_generated_controller(const std::string& robot, GeneratedFactory factory);
std::vector<std::string> generated_robots();

}  // namespace upright::fixedpoint
