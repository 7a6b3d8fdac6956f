// `upright simulate`'s run: the nonlinear plant, stopped at every control
// instant of the spec's rate, open loop or under LQR state feedback (ideal
// sensing, acting through the actuator model), with an optional table of the
// plant and its MPU6050 registers at every instant.
#pragma once

#include <optional>
#include <string>

#include "upright/closed_loop.hpp"
#include "upright/plant.hpp"
#include "upright/spec.hpp"

namespace upright {

enum class SimulatedController { none, lqr };
enum class InstantTable { skip, record };

struct SimulationRequest {
  SimulatedController controller = SimulatedController::lqr;
  WheelDrive drive = WheelDrive::actuator;   // actuator or ideal
  RunSettings settings;
  InstantTable table = InstantTable::skip;
};

struct SimulationOutcome {
  RunSummary summary;
  std::optional<double> lqr_spectral_radius;  // with the LQR controller
  double wall_time_s = 0;                      // the closed-loop run alone
  std::string csv;                             // one row per control instant, when recorded
};

SimulationOutcome simulate(const RobotSpec& spec, const SimulationRequest& request);

// What the command prints: the run's length, controller and wheel, the tilt
// figures, the stepper's rotor lag and the speed against real time.
std::string simulation_summary_text(const RobotSpec& spec, const SimulationRequest& request,
                                    const SimulationOutcome& outcome);

}  // namespace upright
