#include "upright/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace upright {

std::vector<Corner> robustness_corners(const RobotSpec& spec) {
  std::vector<Corner> corners{{"nominal", spec}};
  const auto& r = spec.requirements.robustness;
  for (int signs = 0; signs < 8; ++signs) {
    const double sm = signs & 1 ? -1 : 1, sh = signs & 2 ? -1 : 1, si = signs & 4 ? -1 : 1;
    Corner c{"", spec};
    c.spec.body.mass_kg *= 1 + sm * r.mass_fraction;
    c.spec.body.com_height_m *= 1 + sh * r.com_height_fraction;
    c.spec.body.pitch_inertia_kg_m2 *= 1 + si * r.inertia_fraction;
    c.spec.body.roll_inertia_kg_m2 *= 1 + si * r.inertia_fraction;
    c.spec.body.yaw_inertia_kg_m2 *= 1 + si * r.inertia_fraction;
    c.name = std::string("mass") + (sm > 0 ? "+" : "-") + std::to_string(int(std::lround(100 * r.mass_fraction))) +
             "% com" + (sh > 0 ? "+" : "-") + std::to_string(int(std::lround(100 * r.com_height_fraction))) +
             "% inertia" + (si > 0 ? "+" : "-") + std::to_string(int(std::lround(100 * r.inertia_fraction))) + "%";
    corners.push_back(std::move(c));
  }
  return corners;
}

int push_intervals(double duration_s, double period_s) {
  return std::max(1, static_cast<int>(std::lround(duration_s / period_s)));
}

PushSchedule::PushSchedule(const Scenario& scenario, double period_s)
    : push_N_s_(scenario.push_N_s),
      first_step_(scenario.push_N_s != 0 ? std::lround(scenario.push_at_s / period_s) : -1),
      steps_(push_intervals(kPushDuration_s, period_s)) {}

double PushSchedule::impulse_N_s(long step) const {
  const bool pushing = first_step_ >= 0 && step >= first_step_ && step < first_step_ + steps_;
  return pushing ? push_N_s_ / steps_ : 0.0;
}

bool has_excitation(const Scenario& scenario, Excitation excitation) {
  switch (excitation) {
    case Excitation::initial_tilt: return scenario.initial_tilt_rad != 0;
    case Excitation::push: return scenario.push_N_s != 0;
    case Excitation::speed_step: return scenario.speed_step_m_s != 0;
  }
  return false;
}

const Scenario* first_scenario_with(const RobotSpec& spec, std::initializer_list<Excitation> excitations) {
  for (const Scenario& s : spec.requirements.scenarios)
    for (const Excitation e : excitations)
      if (has_excitation(s, e)) return &s;
  return nullptr;
}

const Scenario& scenario_named(const RobotSpec& spec, const std::string& name) {
  for (const Scenario& s : spec.requirements.scenarios)
    if (s.name == name) return s;
  throw std::runtime_error("no scenario " + name);
}

}  // namespace upright
