// The spec schema: one function per section, each line one key with its
// unit and the values the part supports. Cross-field contradictions are
// checked after all sections are read, so every error of a file is listed.
#include "upright/spec_loader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "units.hpp"
#include "upright/firmware_cycles.hpp"
#include "upright/sha256.hpp"
#include "upright/yaml_reader.hpp"

namespace upright {

namespace {

using yaml::Bounds;
using yaml::Mapping;
namespace u = units;

void read_robot(Mapping m, RobotSpec& spec) {
  spec.name = m.text("name");
  spec.description = m.text("description");
  bool name_ok = !spec.name.empty() &&
                 std::all_of(spec.name.begin(), spec.name.end(), [](char c) {
                   return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
                 });
  if (!spec.name.empty() && !name_ok)
    m.error("name", "must be letters, digits, '-' or '_' (it names the generated/ folder)");
}

// Simbody asserts a rigid body's principal moments obey the triangle
// inequality (no real mass distribution breaks it); said here at the key.
void check_inertia_triangle(Mapping& m, const BodySpec& b) {
  const struct { const char* key; double value, other1, other2; } moments[] = {
      {"pitch_inertia_kg_m2", b.pitch_inertia_kg_m2, b.roll_inertia_kg_m2, b.yaw_inertia_kg_m2},
      {"roll_inertia_kg_m2", b.roll_inertia_kg_m2, b.pitch_inertia_kg_m2, b.yaw_inertia_kg_m2},
      {"yaw_inertia_kg_m2", b.yaw_inertia_kg_m2, b.pitch_inertia_kg_m2, b.roll_inertia_kg_m2}};
  for (const auto& i : moments)
    if (i.value > (i.other1 + i.other2) * (1 + 1e-9))
      m.error(i.key, fmt::format("{:g} exceeds the sum of the other two principal moments ({:g}): no rigid body "
                                 "has such inertia (triangle inequality)",
                                 i.value, i.other1 + i.other2));
}

// A body's parts lie within its height (about twice the CoM height), its
// width (the track) and half a metre more of masts, bumpers and batteries;
// and nothing carrying two motors and a board is smaller than a 1 mm bead.
// A radius of gyration outside that is a slip of the unit or the exponent.
void check_radii_of_gyration(Mapping& m, const BodySpec& b) {
  const double largest_m = std::sqrt(b.com_height_m * b.com_height_m + b.track_width_m * b.track_width_m + 0.25);
  const double smallest_m = 1e-3;
  const struct { const char* key; double value; } moments[] = {{"pitch_inertia_kg_m2", b.pitch_inertia_kg_m2},
                                                                {"roll_inertia_kg_m2", b.roll_inertia_kg_m2},
                                                                {"yaw_inertia_kg_m2", b.yaw_inertia_kg_m2}};
  for (const auto& i : moments) {
    const double radius_m = std::sqrt(i.value / b.mass_kg);
    if (radius_m > largest_m || radius_m < smallest_m)
      m.error(i.key, fmt::format("{:g} with mass_kg {:g} is a radius of gyration of {:.3g} m: must be between {:g} m "
                                 "and {:.3g} m (sqrt(com_height^2 + track_width^2 + (0.5 m)^2), the body's reach)",
                                 i.value, b.mass_kg, radius_m, smallest_m, largest_m));
  }
}

void read_body(Mapping m, BodySpec& b) {
  // From a bare board with two micro motors (50 g) to a rideable Segway (50 kg).
  b.mass_kg = m.number("mass_kg", u::kg, Bounds::positive().within(0.05, 50.0, "a balancing robot's body"));
  // Up to a robot as tall as a person (CoM at 2 m).
  b.com_height_m = m.number("com_height_m", u::m, Bounds::positive().within(1e-3, 2.0, "up to a person-tall robot"));
  b.pitch_inertia_kg_m2 = m.number("pitch_inertia_kg_m2", u::kg_m2, Bounds::positive());
  b.roll_inertia_kg_m2 = m.number("roll_inertia_kg_m2", u::kg_m2, Bounds::positive());
  b.yaw_inertia_kg_m2 = m.number("yaw_inertia_kg_m2", u::kg_m2, Bounds::positive());
  // Bounded by the wheels' size (check_physical_reason).
  b.track_width_m = m.number("track_width_m", u::m, Bounds::positive());
  b.chassis_height_m = m.optional_number("chassis_height_m", u::m, Bounds::positive()).value_or(0.0);
  if (b.chassis_height_m > 0 && b.com_height_m > 0 && b.chassis_height_m < b.com_height_m)
    m.error("chassis_height_m", "must not be below com_height_m (the chassis' top is above its centre of mass)");
  const bool all_read = b.mass_kg > 0 && b.com_height_m > 0 && b.pitch_inertia_kg_m2 > 0 &&
                        b.roll_inertia_kg_m2 > 0 && b.yaw_inertia_kg_m2 > 0 && b.track_width_m > 0;
  if (!all_read) return;
  check_inertia_triangle(m, b);
  check_radii_of_gyration(m, b);
}

void read_wheels(Mapping m, WheelSpec& w) {
  // From a 20 mm micro-robot wheel to a 500 mm scooter wheel.
  w.diameter_m = m.number("diameter_mm", u::mm, Bounds::positive().within(20.0, 500.0, "hobby robot wheels"));
  // A wheel that carries a robot is at least a 1 mm disc.
  w.thickness_m = m.number("thickness_mm", u::mm, Bounds::positive().within(1.0, 500.0, "a wheel's width"));
  // From a 3D-printed micro wheel (0.5 g) to a solid rubber scooter wheel (5 kg).
  w.mass_kg = m.number("mass_kg", u::kg, Bounds::positive().within(5e-4, 5.0, "one wheel, hub and tyre"));
  if (w.diameter_m <= 0 || w.thickness_m <= 0 || w.mass_kg <= 0) return;
  // Wider than two diameters it is a drum, not the thin disc rolling on its
  // centre line that the plant models.
  if (w.thickness_m > 2 * w.diameter_m)
    m.error("thickness_mm", fmt::format("{:g} mm is more than twice diameter_mm: a drum, not a wheel",
                                        1e3 * w.thickness_m));
  // No wheel is denser than solid lead (11,340 kg/m^3) of its size.
  const double lead_disc_kg = 11340 * pi * w.radius_m() * w.radius_m() * w.thickness_m;
  if (w.mass_kg > lead_disc_kg)
    m.error("mass_kg", fmt::format("{:g} kg is heavier than a solid lead disc of the wheel's size ({:.3g} kg)",
                                   w.mass_kg, lead_disc_kg));
}

void read_pull_out_curve(Mapping& motor, StepperSpec& s) {
  double last_speed = -1.0;
  for (Mapping& point : motor.list_of_mappings("pull_out_curve")) {
    TorqueSpeedPoint p;
    // Hybrid steppers have no torque left beyond about 50 rev/s (3,000 rpm).
    p.speed_rad_s = point.number("speed_rps", u::rps, Bounds::non_negative().within(0, 100, "a stepper's speeds"));
    p.torque_N_m = point.number("torque_N_m", u::N_m, Bounds::positive());
    if (p.speed_rad_s <= last_speed)
      point.error("speed_rps", "speeds must increase along the curve");
    last_speed = p.speed_rad_s;
    s.pull_out_curve.push_back(p);
  }
}

void read_stepper(Mapping m, StepperSpec& s) {
  s.model = m.text("model");
  s.full_steps_per_rev = m.integer_of("full_steps_per_rev", {200, 400});
  // NEMA 8 (0.02 N m, 0.2 A, 2 g cm^2) to NEMA 42 (30 N m, 8 A, 20,000 g cm^2), with room either side.
  s.holding_torque_N_m = m.number("holding_torque_N_m", u::N_m, Bounds::positive().within(5e-3, 50.0, "NEMA 8 to 42"));
  s.rated_current_A = m.number("rated_current_A", u::A, Bounds::positive().within(0.05, 10.0, "NEMA 8 to 42"));
  s.rotor_inertia_kg_m2 = m.number("rotor_inertia_kg_m2", u::kg_m2, Bounds::positive().within(1e-8, 1e-2, "NEMA 8 to 42"));
  s.damping_N_m_s_per_rad = m.number("damping_N_m_s_per_rad", u::N_m_s_per_rad, Bounds::non_negative());
  read_pull_out_curve(m, s);
}

void read_stepper_driver(Mapping m, StepperDriverSpec& d) {
  d.model = m.choice("model", {"A4988"});
  d.microsteps = m.integer_of("microsteps", {1, 2, 4, 8, 16});
  // A4988 datasheet: 8-35 V motor supply, up to 2 A per phase with cooling.
  d.current_limit_A = m.number("current_limit_A", u::A, Bounds::between(0.05, 2.0));
  d.supply_V = m.number("supply_V", u::V, Bounds::between(8.0, 35.0));
  d.max_step_rate_hz = m.number("max_step_rate_hz", u::hz, Bounds::between(1.0, 100000.0));
}

void read_dc_motor(Mapping m, DcMotorSpec& d) {
  d.model = m.text("model");
  // Direct drive to the 1000:1 micro metal gear motors.
  d.gear_ratio = m.number("gear_ratio", u::ratio, Bounds::positive().within(1.0, 1000.0, "direct drive to 1000:1"));
  // A 6 mm pager motor (0.5 mN m/A, 30 ohm, 0.01 g cm^2) to a hub motor (1 N m/A, 0.1 ohm, 10,000 g cm^2).
  d.torque_constant_N_m_per_A = m.number("torque_constant_N_m_per_A", u::N_m_per_A,
                                         Bounds::positive().within(1e-4, 2.0, "pager motor to hub motor"));
  d.winding_resistance_ohm = m.number("winding_resistance_ohm", u::ohm,
                                      Bounds::positive().within(0.01, 1000.0, "pager motor to hub motor"));
  d.rotor_inertia_kg_m2 = m.number("rotor_inertia_kg_m2", u::kg_m2,
                                   Bounds::positive().within(1e-9, 1e-2, "pager motor to hub motor"));
  d.friction_torque_N_m = m.number("friction_torque_N_m", u::N_m, Bounds::non_negative());
  d.viscous_friction_N_m_s_per_rad = m.number("viscous_friction_N_m_s_per_rad", u::N_m_s_per_rad, Bounds::non_negative());
  if (m.has("encoder_counts_per_motor_rev"))
    d.encoder_counts_per_motor_rev = m.integer("encoder_counts_per_motor_rev", Bounds::between(1, 100000));
}

// Each bridge's motor-supply range (datasheets: TB6612FNG VM 2.5-13.5 V,
// L298N Vs up to 46 V above its 4.5 V logic, DRV8833 VM 2.7-10.8 V).
void check_dc_driver_supply(Mapping& m, const DcDriverSpec& d) {
  const struct { const char* model; double lo_V, hi_V; } parts[] = {
      {"TB6612FNG", 2.5, 13.5}, {"L298N", 4.5, 46.0}, {"DRV8833", 2.7, 10.8}};
  for (const auto& p : parts)
    if (d.model == p.model && d.supply_V > 0 && !(d.supply_V >= p.lo_V && d.supply_V <= p.hi_V))
      m.error("supply_V", fmt::format("the {} takes {:g} to {:g} V, got {:g}", p.model, p.lo_V, p.hi_V, d.supply_V));
}

void read_dc_driver(Mapping m, DcDriverSpec& d) {
  d.model = m.choice("model", {"TB6612FNG", "L298N", "DRV8833"});
  d.supply_V = m.number("supply_V", u::V, Bounds::positive());
  check_dc_driver_supply(m, d);
  d.pwm_frequency_hz = m.number("pwm_frequency_hz", u::hz, Bounds::between(100.0, 100000.0));
  d.pwm_resolution_counts = m.integer("pwm_resolution_counts", Bounds::between(15, 65535));
}

void read_actuator(Mapping m, ActuatorSpec& a) {
  std::string type = m.choice("type", {"stepper", "dc_motor"});
  if (type == "stepper") {
    a.type = ActuatorType::stepper;
    read_stepper(m.mapping("stepper"), a.stepper);
    read_stepper_driver(m.mapping("driver"), a.stepper_driver);
  } else if (type == "dc_motor") {
    a.type = ActuatorType::dc_motor;
    read_dc_motor(m.mapping("dc_motor"), a.dc_motor);
    read_dc_driver(m.mapping("driver"), a.dc_driver);
  }
}

void read_imu(Mapping m, ImuSpec& i) {
  i.model = m.choice("model", {"MPU6050"});
  i.i2c_address = m.integer_of("i2c_address", {0x68, 0x69});  // AD0 low or high
  i.i2c_clock_hz = m.number("i2c_clock_hz", u::hz, Bounds::between(10e3, 400e3));
  i.gyro_range_dps = m.integer_of("gyro_range_dps", {250, 500, 1000, 2000});
  i.accel_range_g = m.integer_of("accel_range_g", {2, 4, 8, 16});
  i.dlpf_cfg = m.integer("dlpf_cfg", Bounds::between(0, 6));
  i.sample_rate_hz = m.number("sample_rate_hz", u::hz, Bounds::between(4.0, 1000.0));
  // On the robot: within 2 m of the axle.
  i.position_m = m.vector3("position_mm", u::mm, Bounds::between(-2000.0, 2000.0));
  // Up to 200 and 250 times the datasheet's 0.005 deg/s and 400 ug per sqrt(Hz).
  i.gyro_noise_density_rad_s_per_sqrt_hz = m.number("gyro_noise_density_dps_per_sqrt_hz", u::dps,
                                                    Bounds::non_negative().within(0, 1.0, "200 x the MPU6050's"));
  i.accel_noise_density_m_s2_per_sqrt_hz = m.number("accel_noise_density_ug_per_sqrt_hz", u::ug,
                                                    Bounds::non_negative().within(0, 1e5, "250 x the MPU6050's"));
  // Five times the MPU6050's zero-rate (+-20 deg/s) and zero-g (+-80 mg) tolerances.
  i.gyro_bias_rad_s = m.vector3("gyro_bias_dps", u::dps, Bounds::between(-100.0, 100.0));
  i.accel_bias_m_s2 = m.vector3("accel_bias_mg", u::mg, Bounds::between(-400.0, 400.0));
  // The sample rate is 1 kHz / (1 + SMPLRT_DIV) with the DLPF on.
  if (i.sample_rate_hz > 0 && i.dlpf_cfg != 0) {
    double divider = 1000.0 / i.sample_rate_hz;
    if (std::fabs(divider - std::round(divider)) > 1e-9)
      m.error("sample_rate_hz", "must be 1000 Hz divided by a whole number (the MPU6050's SMPLRT_DIV)");
  }
}

void read_mcu(Mapping m, McuSpec& c) {
  c.model = m.choice("model", {"ATmega328P"});
  c.clock_hz = m.number("clock_hz", u::hz, Bounds::between(1e6, 20e6));
  c.control_rate_hz = m.number("control_rate_hz", u::hz, Bounds::between(50.0, 1000.0));
  c.flash_bytes = m.integer_of("flash_bytes", {32768});
  c.bootloader_bytes = m.integer_of("bootloader_bytes", {0, 512, 1024, 2048, 4096});
  c.ram_bytes = m.integer_of("ram_bytes", {2048});
  c.eeprom_bytes = m.integer_of("eeprom_bytes", {1024});
}

void read_battery(Mapping m, BatterySpec& b) {
  b.chemistry = m.choice("chemistry", {"LiPo", "Li-ion", "NiMH"});
  b.cells = m.integer("cells", Bounds::between(1, 12));
  // One NiMH cell (1.2 V) to twelve LiPo cells (44 V); a 10 mAh coin cell to a 100 Ah pack.
  b.nominal_V = m.number("nominal_V", u::V, Bounds::positive().within(1.0, 50.0, "1 to 12 cells"));
  b.capacity_Ah = m.number("capacity_mAh", u::mAh, Bounds::positive().within(10.0, 1e5, "coin cell to 100 Ah"));
  b.low_cutoff_V = m.number("low_cutoff_V", u::V, Bounds::positive());
  b.adc_divider_ratio = m.number("adc_divider_ratio", u::ratio, Bounds::between(1.0, 100.0));
  b.adc_reference_V = m.number("adc_reference_V", u::V, Bounds::between(1.0, 5.5));
  if (b.low_cutoff_V >= b.nominal_V && b.nominal_V > 0)
    m.error("low_cutoff_V", "must be below nominal_V");
}

void read_link(Mapping m, LinkSpec& l) {
  l.module = m.choice("module", {"HC-05", "HC-06", "USB"});
  l.baud = m.integer_of("baud", {9600, 19200, 38400, 57600, 115200});
  l.protocol = m.choice("protocol", {"msp_v1"});
  l.timeout_s = m.number("timeout_ms", u::ms, Bounds::between(20.0, 5000.0));
}

void read_limits(Mapping m, ControllerLimits& l) {
  l.tilt_setpoint_limit_rad = m.number("tilt_setpoint_limit_deg", u::deg, Bounds::between(0.5, 45.0));
  l.fall_cutoff_rad = m.number("fall_cutoff_deg", u::deg, Bounds::between(5.0, 85.0));
  l.rearm_tilt_rad = m.number("rearm_tilt_deg", u::deg, Bounds::between(0.5, 30.0));
  // Up to twice a Segway's 20 km/h; up to ten turns a second; up to 10,000
  // rad/s^2 (300 m/s^2, 30 g, at a 60 mm wheel's rim).
  l.max_speed_m_s = m.number("max_speed_m_s", u::m_s, Bounds::positive().within(0.01, 11.0, "up to 40 km/h"));
  l.max_turn_rate_rad_s = m.number("max_turn_rate_dps", u::dps, Bounds::positive().within(1.0, 3600.0, "up to 10 turns/s"));
  l.max_wheel_accel_rad_s2 = m.number("max_wheel_accel_rad_s2", yaml::si,
                                      Bounds::positive().within(0.1, 1e4, "up to 30 g at a 60 mm rim"));
  if (l.rearm_tilt_rad >= l.fall_cutoff_rad && l.fall_cutoff_rad > 0)
    m.error("rearm_tilt_deg", "must be smaller than fall_cutoff_deg");
  if (l.tilt_setpoint_limit_rad >= l.fall_cutoff_rad && l.fall_cutoff_rad > 0)
    m.error("tilt_setpoint_limit_deg", "must be smaller than fall_cutoff_deg");
}

void read_controller(Mapping m, ControllerSpec& c) {
  std::string s = m.choice("structure", {"cascade", "cascade_with_motor_speed_pid"});
  c.structure = s == "cascade_with_motor_speed_pid" ? ControllerStructure::cascade_with_motor_speed_pid
                                                    : ControllerStructure::cascade;
  c.filter_time_constant_s = m.number("filter_time_constant_s", u::s, Bounds::between(0.01, 10.0));
  if (m.has("live_tuning_band") && m.choice("live_tuning_band", {"margins", "proved_range"}) == "proved_range")
    c.live_tuning_band = LiveTuningBand::proved_range;
  read_limits(m.mapping("limits"), c.limits);
}

void read_scenarios(Mapping& m, RequirementsSpec& r) {
  std::set<std::string> names;
  for (Mapping& sm : m.list_of_mappings("scenarios")) {
    Scenario s;
    s.name = sm.text("name");
    if (!s.name.empty() && !names.insert(s.name).second) sm.error("name", "duplicate scenario name");
    s.duration_s = sm.number("duration_s", u::s, Bounds::between(0.1, 600.0));
    s.initial_tilt_rad = sm.optional_number("initial_tilt_deg", u::deg, Bounds::between(-45.0, 45.0)).value_or(0.0);
    s.push_N_s = sm.optional_number("push_N_s", u::N_s, Bounds::between(-100.0, 100.0)).value_or(0.0);
    s.push_at_s = sm.optional_number("push_at_s", u::s, Bounds::non_negative()).value_or(0.0);
    s.speed_step_m_s = sm.optional_number("speed_step_m_s", u::m_s, Bounds::between(-10.0, 10.0)).value_or(0.0);
    if (s.initial_tilt_rad == 0 && s.push_N_s == 0 && s.speed_step_m_s == 0 && !s.name.empty())
      sm.error("name", "scenario excites nothing: give initial_tilt_deg, push_N_s or speed_step_m_s");
    if (s.push_at_s >= s.duration_s && s.duration_s > 0) sm.error("push_at_s", "must be before the scenario ends");
    r.scenarios.push_back(s);
  }
}

void read_robustness(Mapping m, RobustnessSpec& r) {
  r.mass_fraction = m.number("mass_pct", u::pct, Bounds::between(0.0, 90.0));
  r.com_height_fraction = m.number("com_height_pct", u::pct, Bounds::between(0.0, 90.0));
  r.inertia_fraction = m.number("inertia_pct", u::pct, Bounds::between(0.0, 90.0));
}

void read_requirements(Mapping m, RequirementsSpec& r) {
  r.settling_time_s = m.number("settling_time_s", u::s, Bounds::positive());
  r.settling_band_rad = m.number("settling_band_deg", u::deg, Bounds::positive());
  r.settling_band_speed_m_s = m.number("settling_band_speed_m_s", u::m_s, Bounds::positive());
  r.max_overshoot_fraction = m.number("max_overshoot_pct", u::pct, Bounds::non_negative());
  r.min_gain_margin_db = m.number("min_gain_margin_db", u::db, Bounds::non_negative());
  r.min_phase_margin_rad = m.number("min_phase_margin_deg", u::deg, Bounds::between(0.0, 90.0));
  r.min_delay_margin_s = m.number("min_delay_margin_ms", u::ms, Bounds::non_negative());
  r.max_spectral_radius = m.number("max_spectral_radius", u::ratio, Bounds::between(0.0, 1.0));
  r.sil_tilt_tolerance_rad = m.number("sil_tilt_tolerance_deg", u::deg, Bounds::positive());
  read_scenarios(m, r);
  read_robustness(m.mapping("robustness"), r.robustness);
}

void read_fixed_point(Mapping m, FixedPointSpec& f, ActuatorType type) {
  f.tilt_error_budget_rad = m.number("tilt_error_budget_deg", u::deg, Bounds::positive());
  if (type == ActuatorType::stepper)
    f.step_rate_error_budget_hz = m.number("step_rate_error_budget_hz", u::hz, Bounds::positive());
  else
    f.duty_error_budget_fraction = m.number("duty_error_budget_pct", u::pct, Bounds::positive());
}

// Sizes and forces between sections that no robot combines.
void check_physical_reason(Mapping& top, const RobotSpec& s) {
  const double track_m = s.body.track_width_m, diameter_m = s.wheels.diameter_m;
  // Wheel centre planes closer than a wheel's width put the wheels into each other.
  if (track_m < s.wheels.thickness_m)
    top.error_in("body.track_width_m", fmt::format("{:g} m is narrower than a wheel ({:g} mm thick): the wheels overlap",
                                                   track_m, 1e3 * s.wheels.thickness_m));
  // Beyond 100 diameters the yaw loop turns the robot by less than a
  // hundredth of the wheels' differential travel: two robots, not one.
  if (track_m > 100 * diameter_m)
    top.error_in("body.track_width_m", fmt::format("{:g} m is more than 100 wheel diameters ({:g} mm)", track_m,
                                                   1e3 * diameter_m));
  if (s.actuator.type == ActuatorType::dc_motor) {
    const DcMotorSpec& m = s.actuator.dc_motor;
    const double stall_at_wheel_N_m = m.gear_ratio * m.torque_constant_N_m_per_A * s.actuator.dc_driver.supply_V /
                                      m.winding_resistance_ohm;
    if (m.friction_torque_N_m >= stall_at_wheel_N_m)
      top.error_in("actuator.dc_motor.friction_torque_N_m",
                   fmt::format("{:g} N m is at or above the motor's stall torque at the wheel ({:.3g} N m at supply_V): "
                               "the wheel never turns",
                               m.friction_torque_N_m, stall_at_wheel_N_m));
  }
}

// The interrupts at the spec's top speed (a STEP pulse or an encoder edge
// each, on both wheels) beside the control loop, against the clock
// (upright/firmware_cycles.hpp has the figures and where they come from).
// Turning at top speed speeds one wheel up further; that is left to the
// margin under the limit.
void check_interrupt_load(Mapping& top, const RobotSpec& s) {
  namespace cycles = firmware_cycles;
  const bool stepper = s.actuator.type == ActuatorType::stepper;
  const double wheel_rev_per_s = s.controller.limits.max_speed_m_s / (pi * s.wheels.diameter_m);
  const double events_per_rev =
      stepper ? double(s.actuator.stepper.full_steps_per_rev) * s.actuator.stepper_driver.microsteps
              : s.actuator.dc_motor.encoder_counts_per_wheel_rev();
  const double events_per_s = 2 * wheel_rev_per_s * events_per_rev;
  const double interrupt_fraction =
      events_per_s * (stepper ? cycles::step_pulse_interrupt : cycles::encoder_edge_interrupt) / s.mcu.clock_hz;
  const double loop_fraction = cycles::control_step * s.mcu.control_rate_hz / s.mcu.clock_hz;
  const double load = interrupt_fraction + loop_fraction;
  if (load <= cycles::max_load_fraction) return;
  top.error_in("controller.limits.max_speed_m_s",
               fmt::format("{:g} m/s needs {:.0f} {}/s on both wheels ({:g} cycles each): {:.1f} % of the {:g} MHz "
                           "clock, beside the control loop's {:.1f} % ({:g} cycles per step at {:g} Hz), is {:.1f} %, "
                           "{:.1f} points over the {:.0f} % the firmware can serve",
                           s.controller.limits.max_speed_m_s, events_per_s, stepper ? "STEP pulses" : "encoder edges",
                           stepper ? cycles::step_pulse_interrupt : cycles::encoder_edge_interrupt,
                           100 * interrupt_fraction, s.mcu.clock_hz / 1e6, 100 * loop_fraction, cycles::control_step,
                           s.mcu.control_rate_hz, 100 * load, 100 * (load - cycles::max_load_fraction),
                           100 * cycles::max_load_fraction));
}

// The link's bytes in two control periods (10 bits a byte) against the
// firmware's receive ring, which the main loop drains once a step.
void check_link_load(Mapping& top, const RobotSpec& s) {
  const double bytes = 2 * s.link.baud / (10 * s.mcu.control_rate_hz);
  if (bytes <= firmware_cycles::receive_ring_bytes) return;
  top.error_in("link.baud", fmt::format("{} baud brings {:.0f} bytes in two control periods at {:g} Hz; the "
                                        "firmware's receive ring holds {:g}: lower the baud or raise the control rate",
                                        s.link.baud, bytes, s.mcu.control_rate_hz, firmware_cycles::receive_ring_bytes));
}

// Contradictions between sections, found once every section is read.
void check_consistency(Mapping& top, const RobotSpec& s) {
  check_physical_reason(top, s);
  check_interrupt_load(top, s);
  check_link_load(top, s);
  const bool dc = s.actuator.type == ActuatorType::dc_motor;
  const bool inner_loop = s.controller.structure == ControllerStructure::cascade_with_motor_speed_pid;
  if (dc && !inner_loop)
    top.error("controller", "a dc_motor actuator needs structure 'cascade_with_motor_speed_pid' (the motor-speed PID)");
  if (!dc && inner_loop)
    top.error("controller", "a stepper has no motor-speed loop: use structure 'cascade'");
  if (dc && inner_loop && s.actuator.dc_motor.encoder_counts_per_motor_rev == 0 && s.actuator.dc_motor.gear_ratio > 0)
    top.error("actuator", "dc_motor has no encoder (encoder_counts_per_motor_rev): the motor-speed PID needs one");
  if (s.mcu.control_rate_hz > s.imu.sample_rate_hz && s.imu.sample_rate_hz > 0)
    top.error("mcu", fmt::format("control_rate_hz {:g} exceeds the IMU's sample_rate_hz {:g}", s.mcu.control_rate_hz, s.imu.sample_rate_hz));
  if (!dc && s.actuator.stepper_driver.microsteps > 0 && s.wheels.diameter_m > 0) {
    double steps_per_m = s.actuator.stepper.full_steps_per_rev * s.actuator.stepper_driver.microsteps /
                         (pi * s.wheels.diameter_m);
    double needed_hz = s.controller.limits.max_speed_m_s * steps_per_m;
    if (needed_hz > s.actuator.stepper_driver.max_step_rate_hz && s.actuator.stepper_driver.max_step_rate_hz > 0)
      top.error("controller", fmt::format("limits.max_speed_m_s {:g} needs {:.0f} steps/s, above the driver's max_step_rate_hz {:g}",
                                          s.controller.limits.max_speed_m_s, needed_hz, s.actuator.stepper_driver.max_step_rate_hz));
    const auto& curve = s.actuator.stepper.pull_out_curve;
    double holding = s.actuator.stepper.holding_torque_N_m *
                     std::min(1.0, s.actuator.stepper_driver.current_limit_A / std::max(1e-9, s.actuator.stepper.rated_current_A));
    if (!curve.empty() && curve.front().torque_N_m > holding * 1.0001 && holding > 0)
      top.error("actuator", fmt::format("stepper.pull_out_curve starts at {:g} N m, above the holding torque at the driver's current ({:.3f} N m)",
                                        curve.front().torque_N_m, holding));
  }
  double full_battery_V = s.battery.cells * 4.2;
  if (s.battery.chemistry == "LiPo" && s.battery.adc_divider_ratio > 0 && s.battery.adc_reference_V > 0 &&
      full_battery_V / s.battery.adc_divider_ratio > s.battery.adc_reference_V)
    top.error("battery", fmt::format("a full battery ({:.1f} V) through adc_divider_ratio {:g} exceeds adc_reference_V {:g}",
                                     full_battery_V, s.battery.adc_divider_ratio, s.battery.adc_reference_V));
  if (s.requirements.settling_time_s > 0 && s.mcu.control_rate_hz > 0 &&
      s.requirements.settling_time_s < 10.0 / s.mcu.control_rate_hz)
    top.error("requirements", "settling_time_s is shorter than ten control periods");
  for (const Scenario& sc : s.requirements.scenarios)
    if (sc.duration_s > 0 && sc.duration_s < s.requirements.settling_time_s)
      top.error("requirements", fmt::format("scenario '{}' is shorter than settling_time_s", sc.name));
}

RobotSpec read_spec(const YAML::Node& root, yaml::Diagnostics& diags) {
  RobotSpec spec;
  Mapping top(diags, root, "", YAML::Mark());
  read_robot(top.mapping("robot"), spec);
  read_body(top.mapping("body"), spec.body);
  read_wheels(top.mapping("wheels"), spec.wheels);
  read_actuator(top.mapping("actuator"), spec.actuator);
  read_imu(top.mapping("imu"), spec.imu);
  read_mcu(top.mapping("mcu"), spec.mcu);
  read_battery(top.mapping("battery"), spec.battery);
  read_link(top.mapping("link"), spec.link);
  read_controller(top.mapping("controller"), spec.controller);
  read_requirements(top.mapping("requirements"), spec.requirements);
  read_fixed_point(top.mapping("fixed_point"), spec.fixed_point, spec.actuator.type);
  if (diags.empty()) check_consistency(top, spec);
  return spec;
}

}  // namespace

std::string SpecDiagnostic::format() const {
  std::string where = line > 0 ? fmt::format("{}:{}:{}", file, line, column) : file;
  return key_path.empty() ? fmt::format("{}: error: {}", where, message)
                          : fmt::format("{}: error: {}: {}", where, key_path, message);
}

static std::string join(const std::vector<SpecDiagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) out += d.format() + "\n";
  return out;
}

SpecError::SpecError(std::vector<SpecDiagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

RobotSpec parse_spec(const std::string& text, const std::string& file_name) {
  yaml::Diagnostics diags(file_name);
  const YAML::Node root = yaml::load(text, diags);
  if (root.IsNull()) {
    diags.add(YAML::Mark(), "", "the spec is empty");
    throw SpecError(diags.sorted());
  }
  RobotSpec spec = read_spec(root, diags);
  if (!diags.empty()) throw SpecError(diags.sorted());
  spec.source_path = file_name;
  spec.source_sha256 = sha256_hex(text);
  return spec;
}

std::string read_spec_text(const std::string& path) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path, ec) || !in) {
    SpecDiagnostic d;
    d.file = path;
    d.message = "cannot open the spec file (missing or unreadable)";
    throw SpecError({d});
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) {
    SpecDiagnostic d;
    d.file = path;
    d.message = "cannot read the spec file";
    throw SpecError({d});
  }
  return bytes.str();
}

RobotSpec load_spec(const std::string& path) { return parse_spec(read_spec_text(path), path); }

}  // namespace upright
