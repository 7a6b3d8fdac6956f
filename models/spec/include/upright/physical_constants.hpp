// Physical constants and unit conversions, each written once. The
// conversions keep the order of operations of `radians_from_degrees(x)` and
// `degrees_from_radians(x)`, so a value converted here has the bits it had inline.
#pragma once

namespace upright {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double standard_gravity_m_s2 = 9.80665;

// A factor, for the places that scale by one (a unit table, a constant).
inline constexpr double radians_per_degree = pi / 180;
inline constexpr double degrees_per_radian = 180 / pi;

constexpr double radians_from_degrees(double degrees) { return degrees * pi / 180; }
constexpr double degrees_from_radians(double radians) { return radians * 180 / pi; }

}  // namespace upright
