#include "upright/spec_summary.hpp"

#include <fmt/format.h>

#include <cmath>

namespace upright {

namespace {
constexpr double g0 = standard_gravity_m_s2;
constexpr double deg = radians_per_degree;
}  // namespace

double ImuSpec::gyro_lsb_per_dps() const {
  switch (gyro_range_dps) {
    case 250: return 131.0;
    case 500: return 65.5;
    case 1000: return 32.8;
    case 2000: return 16.4;
    default: return 0.0;
  }
}

double ImuSpec::accel_lsb_per_g() const { return accel_range_g > 0 ? 32768.0 / accel_range_g : 0.0; }

double ImuSpec::gyro_lsb_rad_s() const { return deg / gyro_lsb_per_dps(); }

double ImuSpec::accel_lsb_m_s2() const { return g0 / accel_lsb_per_g(); }

double lying_tilt_rad(const RobotSpec& s) {
  const double top_m = s.body.chassis_top_m(), radius_m = s.wheels.radius_m();
  return top_m > radius_m ? std::acos(-radius_m / top_m) : pi;
}

DerivedFigures derive_figures(const RobotSpec& s) {
  DerivedFigures f;
  const double circumference_m = pi * s.wheels.diameter_m;
  if (s.actuator.type == ActuatorType::stepper) {
    f.microsteps_per_wheel_rev = double(s.actuator.stepper.full_steps_per_rev) * s.actuator.stepper_driver.microsteps;
    f.mm_per_microstep = 1e3 * circumference_m / f.microsteps_per_wheel_rev;
    f.max_wheel_speed_m_s = s.actuator.stepper_driver.max_step_rate_hz / f.microsteps_per_wheel_rev * circumference_m;
    f.holding_torque_at_current_N_m = s.actuator.stepper.holding_torque_N_m *
        std::min(1.0, s.actuator.stepper_driver.current_limit_A / s.actuator.stepper.rated_current_A);
  } else {
    const auto& m = s.actuator.dc_motor;
    f.encoder_counts_per_wheel_rev = m.encoder_counts_per_wheel_rev();
    f.mm_per_encoder_count = f.encoder_counts_per_wheel_rev > 0 ? 1e3 * circumference_m / f.encoder_counts_per_wheel_rev : 0;
    // No-load: supply voltage balanced by back-EMF at the motor shaft.
    double motor_speed_rad_s = s.actuator.dc_driver.supply_V / m.torque_constant_N_m_per_A;
    f.max_wheel_speed_m_s = motor_speed_rad_s / m.gear_ratio * s.wheels.radius_m();
  }
  f.gyro_lsb_dps = 1.0 / s.imu.gyro_lsb_per_dps();
  f.accel_lsb_mg = 1e3 / s.imu.accel_lsb_per_g();
  f.control_period_s = s.mcu.control_period_s();
  f.control_period_cycles = s.mcu.cycles_per_control_period();
  const double l = s.body.com_height_m, m = s.body.mass_kg;
  f.fall_time_constant_point_s = std::sqrt(l / g0);
  f.fall_time_constant_s = std::sqrt((s.body.pitch_inertia_kg_m2 + m * l * l) / (m * g0 * l));
  f.battery_adc_counts_at_cutoff = s.battery.low_cutoff_V / s.battery.adc_divider_ratio / s.battery.adc_reference_V * 1023.0;
  f.lying_tilt_rad = lying_tilt_rad(s);
  return f;
}

std::string summary_text(const RobotSpec& s) {
  const DerivedFigures f = derive_figures(s);
  const bool stepper = s.actuator.type == ActuatorType::stepper;
  std::string out;
  auto line = [&out](const std::string& label, const std::string& value) {
    out += fmt::format("  {:<36} {}\n", label, value);
  };
  out += fmt::format("{}: {}\n", s.name, s.description);
  out += fmt::format("spec {} (sha256 {})\n\n", s.source_path, s.source_sha256.substr(0, 16));
  out += "parts\n";
  line("body", fmt::format("{:.3f} kg, CoM {:.1f} mm above the axle, pitch inertia {:.2e} kg m^2", s.body.mass_kg,
                           1e3 * s.body.com_height_m, s.body.pitch_inertia_kg_m2));
  line("wheels", fmt::format("{:.0f} mm x {:.0f} mm, {:.3f} kg, track {:.0f} mm", 1e3 * s.wheels.diameter_m,
                             1e3 * s.wheels.thickness_m, s.wheels.mass_kg, 1e3 * s.body.track_width_m));
  if (stepper)
    line("actuator", fmt::format("{} stepper, {} steps/rev, {} driver at 1/{} step, {:.2f} A, {:.1f} V",
                                 s.actuator.stepper.model, s.actuator.stepper.full_steps_per_rev,
                                 s.actuator.stepper_driver.model, s.actuator.stepper_driver.microsteps,
                                 s.actuator.stepper_driver.current_limit_A, s.actuator.stepper_driver.supply_V));
  else
    line("actuator", fmt::format("{} DC gear motor 1:{:g}, {} driver at {:.1f} V", s.actuator.dc_motor.model,
                                 s.actuator.dc_motor.gear_ratio, s.actuator.dc_driver.model, s.actuator.dc_driver.supply_V));
  line("imu", fmt::format("{} at 0x{:02X}, +-{} deg/s, +-{} g, DLPF_CFG {}, {:g} Hz", s.imu.model, s.imu.i2c_address,
                          s.imu.gyro_range_dps, s.imu.accel_range_g, s.imu.dlpf_cfg, s.imu.sample_rate_hz));
  line("mcu", fmt::format("{} at {:g} MHz, control at {:g} Hz", s.mcu.model, s.mcu.clock_hz / 1e6, s.mcu.control_rate_hz));
  line("link", fmt::format("{} at {} baud, {}, timeout {:g} ms", s.link.module, s.link.baud, s.link.protocol,
                           1e3 * s.link.timeout_s));
  out += "\nderived figures\n";
  if (stepper) {
    line("microsteps per wheel revolution", fmt::format("{:.0f}", f.microsteps_per_wheel_rev));
    line("wheel travel per microstep", fmt::format("{:.4f} mm", f.mm_per_microstep));
    line("holding torque at current limit", fmt::format("{:.3f} N m", f.holding_torque_at_current_N_m));
    line("top speed at max step rate", fmt::format("{:.3f} m/s", f.max_wheel_speed_m_s));
  } else {
    line("encoder counts per wheel revolution", fmt::format("{:.0f}", f.encoder_counts_per_wheel_rev));
    line("wheel travel per encoder count", fmt::format("{:.4f} mm", f.mm_per_encoder_count));
    line("no-load top speed", fmt::format("{:.3f} m/s", f.max_wheel_speed_m_s));
  }
  line("gyro LSB", fmt::format("{:.5f} deg/s ({:g} LSB per deg/s)", f.gyro_lsb_dps, s.imu.gyro_lsb_per_dps()));
  line("accelerometer LSB", fmt::format("{:.5f} mg ({:g} LSB per g)", f.accel_lsb_mg, s.imu.accel_lsb_per_g()));
  line("control period", fmt::format("{:.3f} ms = {:.0f} CPU cycles", 1e3 * f.control_period_s, f.control_period_cycles));
  line("falling time constant sqrt(l/g)", fmt::format("{:.1f} ms", 1e3 * f.fall_time_constant_point_s));
  line("  with the body's pitch inertia", fmt::format("{:.1f} ms", 1e3 * f.fall_time_constant_s));
  line("fallen: lying at tilt", fmt::format("+-{:.1f} deg (chassis top {:.0f} mm above the axle{})",
                                            f.lying_tilt_rad / deg, 1e3 * s.body.chassis_top_m(),
                                            s.body.chassis_height_m > 0 ? "" : ", twice the CoM height"));
  line("ADC counts at low-battery cut-off", fmt::format("{:.0f} of 1023", f.battery_adc_counts_at_cutoff));
  return out;
}

}  // namespace upright
