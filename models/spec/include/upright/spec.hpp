// Robot spec: the typed, SI-unit form of models/<robot>.yaml.
// Every quantity here is in SI (m, kg, s, rad, N, V, A, Hz) unless its name
// says otherwise; the YAML keys carry their units and the loader converts
// once, at load. Choices that are part numbers or register settings keep
// their natural integer form (microsteps, dlpf_cfg, i2c_address).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "upright/physical_constants.hpp"

namespace upright {

struct BodySpec {
  double mass_kg = 0;             // everything that pitches with the chassis
  double com_height_m = 0;        // centre of mass above the wheel axle
  double pitch_inertia_kg_m2 = 0; // about the CoM, axis parallel to the axle
  double yaw_inertia_kg_m2 = 0;   // about the CoM, vertical axis
  double roll_inertia_kg_m2 = 0;  // about the CoM, forward axis
  double track_width_m = 0;       // wheel centre to wheel centre
  // The chassis' top above the axle, what touches the floor when the robot
  // has fallen (optional key chassis_height_m). Unset (0), it is taken as
  // twice com_height_m: a uniform column standing on the axle.
  double chassis_height_m = 0;
  double chassis_top_m() const { return chassis_height_m > 0 ? chassis_height_m : 2 * com_height_m; }
};

struct WheelSpec {
  double diameter_m = 0;
  double thickness_m = 0;
  double mass_kg = 0;             // one wheel, hub and tyre
  double radius_m() const { return 0.5 * diameter_m; }
  // Solid disc about its axle.
  double axial_inertia_kg_m2() const { return 0.5 * mass_kg * radius_m() * radius_m(); }
};

struct TorqueSpeedPoint {
  double speed_rad_s = 0;         // rotor speed
  double torque_N_m = 0;          // pull-out torque at that speed
};

struct StepperSpec {
  std::string model;              // e.g. "NEMA17"
  int full_steps_per_rev = 0;     // 200 for a 1.8 degree motor
  double holding_torque_N_m = 0;  // at the rated current
  double rated_current_A = 0;
  double rotor_inertia_kg_m2 = 0;
  double damping_N_m_s_per_rad = 0;   // viscous, rotor relative to stator
  std::vector<TorqueSpeedPoint> pull_out_curve;  // at the driver's current and supply
  int rotor_teeth() const { return full_steps_per_rev / 4; }  // 2-phase hybrid
};

struct StepperDriverSpec {
  std::string model;              // "A4988"
  int microsteps = 0;             // 1, 2, 4, 8 or 16
  double current_limit_A = 0;     // per phase, set by the driver's trimmer
  double supply_V = 0;
  double max_step_rate_hz = 0;    // STEP pulse rate the firmware may command
};

struct DcMotorSpec {
  std::string model;
  double gear_ratio = 0;                  // motor turns per wheel turn
  double torque_constant_N_m_per_A = 0;   // motor side; equals back-EMF constant in V s/rad
  double winding_resistance_ohm = 0;
  double rotor_inertia_kg_m2 = 0;         // motor side
  double friction_torque_N_m = 0;         // Coulomb, wheel side
  double viscous_friction_N_m_s_per_rad = 0;  // wheel side
  int encoder_counts_per_motor_rev = 0;   // quadrature edges per motor-shaft revolution; 0 = no encoder
  double encoder_counts_per_wheel_rev() const { return encoder_counts_per_motor_rev * gear_ratio; }
};

struct DcDriverSpec {
  std::string model;              // e.g. "TB6612FNG"
  double supply_V = 0;
  double pwm_frequency_hz = 0;
  int pwm_resolution_counts = 0;  // full duty in timer counts, e.g. 255
};

enum class ActuatorType { stepper, dc_motor };

struct ActuatorSpec {
  ActuatorType type = ActuatorType::stepper;
  StepperSpec stepper;            // valid when type == stepper
  StepperDriverSpec stepper_driver;
  DcMotorSpec dc_motor;           // valid when type == dc_motor
  DcDriverSpec dc_driver;
};

struct ImuSpec {
  std::string model;              // "MPU6050"
  int i2c_address = 0;            // 7-bit
  double i2c_clock_hz = 0;
  int gyro_range_dps = 0;         // full scale: 250, 500, 1000 or 2000
  int accel_range_g = 0;          // full scale: 2, 4, 8 or 16
  int dlpf_cfg = 0;               // CONFIG register DLPF_CFG, 0..6
  double sample_rate_hz = 0;
  std::array<double, 3> position_m{};   // sensor origin in the body frame, from the axle midpoint (x forward, y left, z up)
  double gyro_noise_density_rad_s_per_sqrt_hz = 0;
  double accel_noise_density_m_s2_per_sqrt_hz = 0;
  std::array<double, 3> gyro_bias_rad_s{};
  std::array<double, 3> accel_bias_m_s2{};

  // Datasheet sensitivities (LSB per unit) of the raw int16 outputs.
  double gyro_lsb_per_dps() const;    // 131, 65.5, 32.8, 16.4
  double accel_lsb_per_g() const;     // 16384, 8192, 4096, 2048
  double gyro_lsb_rad_s() const;      // one LSB in rad/s
  double accel_lsb_m_s2() const;      // one LSB in m/s^2
};

struct McuSpec {
  std::string model;              // "ATmega328P"
  double clock_hz = 0;
  double control_rate_hz = 0;
  int flash_bytes = 0;
  int bootloader_bytes = 0;
  int ram_bytes = 0;
  int eeprom_bytes = 0;
  double control_period_s() const { return 1.0 / control_rate_hz; }
  double cycles_per_control_period() const { return clock_hz / control_rate_hz; }
};

struct BatterySpec {
  std::string chemistry;          // "LiPo"
  int cells = 0;
  double nominal_V = 0;
  double capacity_Ah = 0;
  double low_cutoff_V = 0;        // motors off below this
  double adc_divider_ratio = 0;   // battery volts per ADC-pin volt
  double adc_reference_V = 0;
};

struct LinkSpec {
  std::string module;             // "HC-05"
  int baud = 0;
  std::string protocol;           // "msp_v1"
  double timeout_s = 0;           // drive commands expire after this
};

enum class ControllerStructure {
  cascade,                        // filter -> speed PI -> angle PID -> step rate
  cascade_with_motor_speed_pid,   // ... -> angle PID -> wheel speed -> motor speed PID -> PWM duty
};

struct ControllerLimits {
  double tilt_setpoint_limit_rad = 0;
  double fall_cutoff_rad = 0;
  double rearm_tilt_rad = 0;      // re-armed only when within this of upright
  double max_speed_m_s = 0;       // commanded forward speed limit
  double max_turn_rate_rad_s = 0;
  double max_wheel_accel_rad_s2 = 0;
};

// Which SET_PID percentages of each run-time gain the firmware accepts:
// those within which the loop keeps the spec's margins at every corner
// (upright::live_tuning_bands), or, for experiments, the whole range the
// fixed-point code is proved over.
enum class LiveTuningBand { margins, proved_range };

struct ControllerSpec {
  ControllerStructure structure = ControllerStructure::cascade;
  LiveTuningBand live_tuning_band = LiveTuningBand::margins;
  double filter_time_constant_s = 0;  // complementary filter; the tuner's starting point
  ControllerLimits limits;
};

struct Scenario {
  std::string name;
  double initial_tilt_rad = 0;
  double push_N_s = 0;            // horizontal impulse on the body at its CoM
  double push_at_s = 0;
  double speed_step_m_s = 0;      // commanded forward speed step
  double duration_s = 0;
  // Released from a tilt, a scenario starts at boot and includes working off
  // the accelerometer's bias; a push or a speed step is given to a robot that
  // is already balancing (trimmed), as a person tests it. The linear model
  // and MIL/SIL/PIL all follow this rule.
  bool starts_balanced() const { return initial_tilt_rad == 0; }
};

struct RobustnessSpec {
  double mass_fraction = 0;       // +/- relative change of body mass, e.g. 0.2
  double com_height_fraction = 0;
  double inertia_fraction = 0;
};

struct RequirementsSpec {
  double settling_time_s = 0;
  double settling_band_rad = 0;   // tilt within this band ...
  double settling_band_speed_m_s = 0;  // ... and forward speed within this band
  double max_overshoot_fraction = 0;
  double min_gain_margin_db = 0;
  double min_phase_margin_rad = 0;
  double min_delay_margin_s = 0;
  double max_spectral_radius = 0; // of the closed discrete-time loop at every corner
  double sil_tilt_tolerance_rad = 0;
  std::vector<Scenario> scenarios;
  RobustnessSpec robustness;
};

struct FixedPointSpec {
  double tilt_error_budget_rad = 0;
  double step_rate_error_budget_hz = 0;   // stepper output
  double duty_error_budget_fraction = 0;  // DC output, of full duty
};

struct RobotSpec {
  std::string name;
  std::string description;
  std::string source_path;        // file the spec was loaded from
  std::string source_sha256;      // of the file's bytes
  BodySpec body;
  WheelSpec wheels;
  ActuatorSpec actuator;
  ImuSpec imu;
  McuSpec mcu;
  BatterySpec battery;
  LinkSpec link;
  ControllerSpec controller;
  RequirementsSpec requirements;
  FixedPointSpec fixed_point;
};

}  // namespace upright
