#include "upright/closed_loop.hpp"

#include <algorithm>
#include <cmath>

namespace upright {

RunSummary run_closed_loop(Plant& plant, const LqrController* controller, const RunSettings& settings,
                           const std::function<void(const Plant&)>& on_instant) {
  PlantPoint start;
  start.tilt_rad = settings.initial_tilt_rad;
  plant.reset(start);
  const double period = plant.spec().mcu.control_period_s();
  const long instants = std::lround(settings.seconds / period);
  const long push_instant = std::lround(settings.push_at_s / period);
  const bool stepper = plant.spec().actuator.type == ActuatorType::stepper;

  RunSummary summary;
  auto observe = [&] {
    summary.max_abs_tilt_rad = std::max(summary.max_abs_tilt_rad, std::abs(plant.tilt_rad()));
    if (stepper && plant.options().drive == WheelDrive::actuator)
      for (int wheel = 0; wheel < 2; ++wheel) {
        const double error = plant.commanded_microsteps(wheel) - plant.actual_microsteps(wheel);
        summary.max_step_error_microsteps =
            std::max(summary.max_step_error_microsteps, std::lround(std::abs(error)));
      }
    if (on_instant) on_instant(plant);
  };
  observe();
  for (long k = 0; k < instants; ++k) {
    const PlantInputs inputs = controller ? controller->command(plant) : PlantInputs{};
    if (settings.push_N_s != 0 && k == push_instant) plant.push_next_interval(settings.push_N_s);
    // Instants as k * period, not accumulated sums, so they never drift.
    const StepResult result = plant.step_to((k + 1) * period, inputs);
    ++summary.control_steps;
    observe();
    if (result.fallen) {
      summary.fallen = true;
      if (settings.stop_when_fallen) break;
    }
  }
  summary.end_time_s = plant.time_s();
  summary.final_abs_tilt_rad = std::abs(plant.tilt_rad());
  return summary;
}

}  // namespace upright
