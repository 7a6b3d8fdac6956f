// The generated controller's inputs and entry points, the same for every
// robot. generated/<robot>/controller.hpp includes this inside the robot's
// namespace, after its Outputs, Gains, GainPercents and State (whose fields
// and formats are that robot's).

struct Inputs {
  int16_t accel_x;              // MPU6050 ACCEL_XOUT, LSB (x forward)
  int16_t accel_z;              // MPU6050 ACCEL_ZOUT, LSB (z up)
  int16_t gyro_y;               // MPU6050 GYRO_YOUT, LSB; positive leaning further forward
  int32_t wheel_counts_left;    // encoder counts (a stepper robot's cascade does not read them)
  int32_t wheel_counts_right;
  int16_t speed_command_mm_s;   // link: forward speed
  int16_t turn_command_dps;     // link: turn rate, counter-clockwise
  bool command_received;        // a command frame arrived since the last step
};

// gyro_bias_q8: the pitch-rate bias measured at calibration, gyro LSB x 2^-8.
// Resets the gains to their defaults too.
void reset(State& s, int32_t gyro_bias_q8);
Outputs step(State& s, const Inputs& in);

Gains default_gains();
// default x percent / 100, rounded; percent above kMaxGainPercent is clamped.
int32_t scaled_gain(int32_t default_gain, uint8_t percent);
Gains gains_from_percent(const GainPercents& percents);
void set_gains(State& s, const Gains& gains);
