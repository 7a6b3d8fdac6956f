// Factors from the units written in spec keys to SI.
#pragma once

#include "upright/spec.hpp"
#include "upright/yaml_reader.hpp"

namespace upright::units {

inline constexpr yaml::Unit m{1.0};
inline constexpr yaml::Unit mm{1e-3};
inline constexpr yaml::Unit kg{1.0};
inline constexpr yaml::Unit kg_m2{1.0};
inline constexpr yaml::Unit s{1.0};
inline constexpr yaml::Unit ms{1e-3};
inline constexpr yaml::Unit hz{1.0};
inline constexpr yaml::Unit deg{upright::radians_per_degree};
inline constexpr yaml::Unit dps{upright::radians_per_degree};           // deg/s -> rad/s
inline constexpr yaml::Unit dps2{upright::radians_per_degree};          // deg/s^2 -> rad/s^2
inline constexpr yaml::Unit rps{2.0 * upright::pi};             // rev/s -> rad/s
inline constexpr yaml::Unit mg{1e-3 * standard_gravity_m_s2};        // milli-g -> m/s^2
inline constexpr yaml::Unit ug{1e-6 * standard_gravity_m_s2};        // micro-g -> m/s^2
inline constexpr yaml::Unit N_m{1.0};
inline constexpr yaml::Unit N_s{1.0};
inline constexpr yaml::Unit N_m_s_per_rad{1.0};
inline constexpr yaml::Unit N_m_per_A{1.0};
inline constexpr yaml::Unit V{1.0};
inline constexpr yaml::Unit A{1.0};
inline constexpr yaml::Unit ohm{1.0};
inline constexpr yaml::Unit mAh{1e-3};                                // -> Ah
inline constexpr yaml::Unit m_s{1.0};
inline constexpr yaml::Unit pct{0.01};                                // -> fraction
inline constexpr yaml::Unit db{1.0};
inline constexpr yaml::Unit ratio{1.0};

}  // namespace upright::units
