#include "upright/loop_response.hpp"

#include <cmath>
#include <complex>

#include "upright/loop_model.hpp"
#include "upright/physical_constants.hpp"

namespace upright {

std::vector<LoopFrequencyPoint> nominal_loop_response(const RobotSpec& spec, const ControllerDesign& design) {
  const LoopPlant plant = make_loop_plant(spec);
  const ClosedLoop loop(plant, design);
  const double nyquist_hz = 0.5 / design.period_s;
  const int points = 200;
  std::vector<LoopFrequencyPoint> response;
  double unwrap = 0, previous = 0;
  for (int i = 0; i < points; ++i) {
    const double f = 0.05 * std::pow(nyquist_hz / 0.05, i / (points - 1.0)) * (i == points - 1 ? 0.999 : 1);
    const std::complex<double> L = loop.loop_gain(f);
    double phase = std::arg(L) * degrees_per_radian;
    if (i > 0) {
      while (phase + unwrap - previous > 180) unwrap -= 360;
      while (phase + unwrap - previous < -180) unwrap += 360;
    }
    phase += unwrap;
    previous = phase;
    response.push_back({f, 20 * std::log10(std::abs(L)), phase});
  }
  return response;
}

}  // namespace upright
