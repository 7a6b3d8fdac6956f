// MPU6050 model: the chip as the firmware sees it over I2C.
//
// Inputs, at any instants the caller chooses (plant steps, PIL pin edges):
// the true specific force (station acceleration minus gravity; at rest
// upright it is (0, 0, +9.80665)) and angular rate at the mounting point,
// both in the sensor frame (= body frame: x forward, y left, z up), and
// optionally the die temperature. Between two calls the inputs are taken as
// linear in time.
//
// Inside, the chip runs on its own clock: the accelerometer path at 1 kHz,
// the gyro path at 1 kHz (8 kHz when DLPF_CFG is 0 or 7). Each path is
//   true value + bias + white noise -> clip at full scale (ADC) -> DLPF
// and every (1 + SMPLRT_DIV) gyro ticks a sample is quantised to int16 LSB at
// the configured range and written to the output registers, which then hold
// it until the next sample. The register file honours what the firmware
// writes (ranges, DLPF, sample-rate divider, sleep, reset), so the spec says
// what the firmware should configure and the model reports what it actually
// configured.
//
// DLPF model (the datasheet gives only bandwidth and delay per DLPF_CFG):
//   y[n] = (1 - a) y[n-1] + a (c u[n-D] + (1 - c) u[n-D-1])
// a pure delay of D internal ticks, a two-tap fractional delay (weight c),
// and a first-order low-pass (a), at the internal rate. Its DC group delay
// D + (1 - c) + (1 - a)/a is set equal to the table's delay at every
// setting; D and c are then chosen so that the -3 dB frequency matches the
// table's bandwidth. The step-response delay (the area between the unit
// step and the response, i.e. the impulse response's centroid) therefore
// equals the table's delay exactly. Bandwidth against the table:
//   DLPF_CFG       0      1      2     3     4     5     6
//   accel table  260    184     94    44    21    10     5 Hz (0/2.0/3.0/4.9/8.5/13.8/19.0 ms)
//   accel model  500    184     94    44    21  11.1   8.2 Hz
//   gyro table   256    188     98    42    20    10     5 Hz (0.98/1.9/2.8/4.8/8.3/13.4/18.6 ms)
//   gyro model   256    188     98    42    20  11.5   8.3 Hz
// CFG 0's accelerometer (0 ms) is a pass-through at 1 kHz (its bandwidth is
// the Nyquist frequency). At CFG 5 and 6 no first-order filter has both the
// table's bandwidth and its delay (a 10 Hz first-order lag alone is 15.9 ms):
// the delay, which is what the control loop's phase margin feels, is kept
// and the bandwidth is 11-67 % wider. CFG 7 (reserved) behaves as CFG 0.
// dlpf_design() returns the realised figures.
//
// Noise: white noise is added at the filter input with a variance chosen
// so that the output RMS is density * sqrt(table bandwidth), the datasheet's
// convention (0.005 deg/s/sqrt(Hz) at 100 Hz -> 0.05 deg/s RMS); samples
// are therefore correlated as the real chip's are. The random source is
// std::mt19937_64 (fully specified by the C++ standard) with Box-Muller on
// its raw output, so a seed gives the same noise with any standard library.
//
// Not modelled: start-up transients after wake (the filters start settled
// on the current input), temperature drift, cross-axis sensitivity, scale
// errors, the FIFO, the auxiliary I2C master, self-test, low-power cycling.
// The data registers hold their last sample while asleep and read zero from
// reset until the first sample (the seed robot's all-zeros failure: the
// firmware never cleared the sleep bit).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>

#include "upright/spec.hpp"

namespace upright {

namespace mpu6050 {

// Register addresses (MPU-6000/MPU-6050 Register Map, rev. 4.2).
inline constexpr std::uint8_t kSmplrtDiv = 0x19;
inline constexpr std::uint8_t kConfig = 0x1A;       // DLPF_CFG in bits 2..0
inline constexpr std::uint8_t kGyroConfig = 0x1B;   // FS_SEL in bits 4..3
inline constexpr std::uint8_t kAccelConfig = 0x1C;  // AFS_SEL in bits 4..3
inline constexpr std::uint8_t kIntPinCfg = 0x37;
inline constexpr std::uint8_t kIntEnable = 0x38;
inline constexpr std::uint8_t kIntStatus = 0x3A;
inline constexpr std::uint8_t kAccelXoutH = 0x3B;   // first byte of the output image
inline constexpr std::uint8_t kTempOutH = 0x41;
inline constexpr std::uint8_t kGyroXoutH = 0x43;
inline constexpr std::uint8_t kGyroZoutL = 0x48;    // last byte of the output image
inline constexpr std::uint8_t kUserCtrl = 0x6A;
inline constexpr std::uint8_t kPwrMgmt1 = 0x6B;
inline constexpr std::uint8_t kPwrMgmt2 = 0x6C;
inline constexpr std::uint8_t kWhoAmI = 0x75;
inline constexpr std::size_t kRegisterCount = 0x80;

inline constexpr std::uint8_t kPwrMgmt1DeviceReset = 0x80;
inline constexpr std::uint8_t kPwrMgmt1Sleep = 0x40;
inline constexpr std::uint8_t kPwrMgmt1ClockPllGyroX = 0x01;
inline constexpr std::uint8_t kIntPinCfgIntRdClear = 0x10;  // any read clears INT_STATUS
inline constexpr std::uint8_t kIntDataReady = 0x01;         // INT_ENABLE / INT_STATUS bit 0
inline constexpr std::uint8_t kWhoAmIValue = 0x68;
inline constexpr std::uint8_t kPowerOnPwrMgmt1 = 0x40;      // asleep after reset

inline constexpr std::size_t kOutputImageBytes = 14;  // 0x3B .. 0x48
inline constexpr double kStandardGravity_m_s2 = standard_gravity_m_s2;
inline constexpr double kBaseClock_hz = 8000;  // the fastest internal rate; ticks are counted in it
inline constexpr double kTempLsbPerDegC = 340;
inline constexpr double kTempOffsetDegC = 36.53;

// Datasheet typical figures (MPU-6000/6050 Product Specification rev. 3.4).
inline constexpr double kTypicalGyroNoiseDensity_dps_per_sqrt_hz = 0.005;
inline constexpr double kTypicalAccelNoiseDensity_ug_per_sqrt_hz = 400;

// Sensitivities (LSB per unit) by the FS_SEL / AFS_SEL codes 0..3.
double gyro_lsb_per_dps(int fs_sel);   // 131, 65.5, 32.8, 16.4
double accel_lsb_per_g(int afs_sel);   // 16384, 8192, 4096, 2048
int gyro_range_dps(int fs_sel);        // 250, 500, 1000, 2000
int accel_range_g(int afs_sel);        // 2, 4, 8, 16
// Inverse: the code for a full scale; throws std::invalid_argument.
int gyro_fs_sel_for_range(int range_dps);
int accel_afs_sel_for_range(int range_g);

enum class Sensor { accel, gyro };

// One DLPF setting: the datasheet's row and the filter that realises it.
struct DlpfDesign {
  int dlpf_cfg = 0;
  double rate_hz = 0;              // internal rate the filter runs at
  double table_bandwidth_hz = 0;
  double table_delay_s = 0;
  int delay_ticks = 0;             // D
  double newest_weight = 1;        // c
  double alpha = 1;                // a
  double delay_s = 0;              // realised DC group delay (= table_delay_s)
  double bandwidth_hz = 0;         // realised -3 dB frequency
  double noise_gain = 1;           // sqrt(sum of h[n]^2): output RMS per unit input RMS of white noise
};
// The design for DLPF_CFG 0..7 (computed once, then cached).
const DlpfDesign& dlpf_design(Sensor sensor, int dlpf_cfg);

// The register values a firmware should write for this spec (its ranges,
// DLPF and sample rate); throws std::invalid_argument when the spec asks
// for something the chip cannot do (e.g. a sample rate that is not
// 1 kHz (8 kHz at DLPF_CFG 0) divided by 1..256).
struct RegisterSettings {
  std::uint8_t pwr_mgmt_1 = kPwrMgmt1ClockPllGyroX;  // awake, PLL on the X gyro (datasheet advice)
  std::uint8_t smplrt_div = 0;
  std::uint8_t config = 0;
  std::uint8_t gyro_config = 0;
  std::uint8_t accel_config = 0;
};
RegisterSettings register_settings_for(const ImuSpec& imu);

}  // namespace mpu6050

// Standard normal deviates, identical on every platform for a given seed:
// Box-Muller on 53-bit uniforms taken from std::mt19937_64's raw output.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : engine_(seed) {}
  double next();

 private:
  double uniform_open_unit();  // in (0, 1), never 0
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// The truth at the mounting point, in the sensor frame.
struct ImuKinematics {
  std::array<double, 3> specific_force_m_s2{0, 0, mpu6050::kStandardGravity_m_s2};
  std::array<double, 3> angular_rate_rad_s{0, 0, 0};
  double die_temperature_C = 25;
};

// How the chip sits on the robot: as the spec says (sensor frame = body
// frame: x forward, y left, z up), or built in wrong (the wiring self-test's cases).
enum class ImuMounting {
  as_specified,
  rotated_180_about_z,  // x backward, y right: the pitch rate's sign reversed
  upside_down,          // rotated 180 deg about x: y right, z down
};

// The body-frame truth as a chip mounted so senses it.
inline ImuKinematics mounted(const ImuKinematics& body, ImuMounting mounting) {
  ImuKinematics sensed = body;
  const auto turn = [&](int a, int b) {
    sensed.specific_force_m_s2[a] = -body.specific_force_m_s2[a];
    sensed.specific_force_m_s2[b] = -body.specific_force_m_s2[b];
    sensed.angular_rate_rad_s[a] = -body.angular_rate_rad_s[a];
    sensed.angular_rate_rad_s[b] = -body.angular_rate_rad_s[b];
  };
  if (mounting == ImuMounting::rotated_180_about_z) turn(0, 1);
  if (mounting == ImuMounting::upside_down) turn(1, 2);
  return sensed;
}

// Properties of one chip (not settable over I2C).
struct Mpu6050Params {
  int i2c_address = 0x68;  // 7-bit; 0x69 with AD0 high (WHO_AM_I stays 0x68)
  double gyro_noise_density_rad_s_per_sqrt_hz = 0;
  double accel_noise_density_m_s2_per_sqrt_hz = 0;
  std::array<double, 3> gyro_bias_rad_s{};
  std::array<double, 3> accel_bias_m_s2{};
  std::uint64_t seed = 1;

  static Mpu6050Params from_spec(const ImuSpec& imu, std::uint64_t seed);
};

// Injectable faults; any combination. Defaults = healthy chip.
struct Mpu6050Faults {
  bool all_zeros = false;     // the output registers (0x3B..0x48) read 0
  bool frozen = false;        // the output registers stop changing (data-ready still fires)
  bool absent = false;        // no ACK to its address: i2c_start() returns false
  bool sda_held_low = false;  // for the PIL board: the chip holds SDA low; i2c_start() returns false
  std::optional<std::uint8_t> who_am_i;          // WHO_AM_I reads this instead of 0x68
  std::array<double, 3> extra_gyro_bias_rad_s{};  // added to the spec's bias
  double noise_multiplier = 1;                    // scales both noise densities
};

// One sample as a firmware would decode it from the output registers.
struct Mpu6050Sample {
  double time_s = 0;            // chip time at which it was sampled
  std::uint64_t index = 0;      // samples taken since power-on; 0 = none yet
  std::array<std::int16_t, 3> accel_counts{};
  std::int16_t temp_counts = 0;
  std::array<std::int16_t, 3> gyro_counts{};
  std::array<double, 3> specific_force_m_s2{};  // counts / sensitivity at the range of the sample
  std::array<double, 3> angular_rate_rad_s{};
  double temperature_C = 0;     // raw / 340 + 36.53
};

// Decodes a 14-byte output image (big-endian, ACCEL_XOUT_H first).
Mpu6050Sample decode_output_image(const std::array<std::uint8_t, mpu6050::kOutputImageBytes>& image,
                                  double gyro_lsb_per_dps, double accel_lsb_per_g);

class Mpu6050 {
 public:
  using Image = std::array<std::uint8_t, mpu6050::kOutputImageBytes>;

  explicit Mpu6050(const Mpu6050Params& params);
  // A chip already woken and configured as the spec says (for MIL runs
  // without firmware).
  static Mpu6050 configured_from_spec(const ImuSpec& imu, std::uint64_t seed);

  // Power-on reset: registers to their defaults (asleep), outputs zero.
  // The chip's clock, the random source and injected faults carry on.
  void reset();
  // Writes the settings as a firmware would: PWR_MGMT_1 last.
  void configure(const mpu6050::RegisterSettings& settings);

  // Advances the chip's clock to time_s (non-decreasing; throws
  // std::invalid_argument otherwise), running every internal tick in
  // between on inputs interpolated from the previous call's.
  void advance_to(double time_s, const ImuKinematics& truth);
  double time_s() const { return time_s_; }

  // Register file. read_register has the chip's side effects (reading
  // INT_STATUS clears it); peek_register has none.
  std::uint8_t read_register(std::uint8_t address);
  std::uint8_t peek_register(std::uint8_t address) const;
  void write_register(std::uint8_t address, std::uint8_t value);  // read-only registers ignore writes
  // A complete burst read transaction (pointer write, repeated start, n
  // reads with auto-increment, stop), as the firmware does it.
  void read_burst(std::uint8_t first_address, std::uint8_t* out, std::size_t count);

  // I2C slave, byte by byte, for the PIL board's TWI glue. A start
  // addressed to this chip returns its ACK; after SLA+W the first byte sets
  // the register pointer and later ones write with auto-increment; reads
  // return the register at the pointer and increment it. While a
  // transaction is open, new samples wait in the internal register set and
  // reach the user-facing output registers at stop, so a burst read always
  // returns one sampling instant (as the register map promises).
  bool i2c_start(int address_7bit, bool read);  // also for repeated starts
  bool i2c_write(std::uint8_t byte);            // returns ACK
  std::uint8_t i2c_read();
  void i2c_stop();
  bool acknowledges(int address_7bit) const;

  // What a burst read of 0x3B..0x48 would return now (faults included).
  Image output_image() const;
  // That image decoded with the ranges in force when it was sampled.
  Mpu6050Sample latest_sample() const;

  void set_faults(const Mpu6050Faults& faults) { faults_ = faults; }
  const Mpu6050Faults& faults() const { return faults_; }
  const Mpu6050Params& params() const { return params_; }

  // Configuration in force (decoded from the registers).
  bool asleep() const;
  int dlpf_cfg() const;
  int gyro_range_dps() const;
  int accel_range_g() const;
  double gyro_lsb_per_dps() const;
  double accel_lsb_per_g() const;
  double sample_rate_hz() const;   // gyro output rate / (1 + SMPLRT_DIV)
  bool data_ready() const;         // INT_STATUS DATA_RDY_INT
  bool interrupt_asserted() const; // the INT pin: data ready and enabled in INT_ENABLE
  std::uint64_t samples_taken() const { return samples_taken_; }

 private:
  // A three-axis DLPF at one internal rate.
  class Dlpf {
   public:
    void set_design(const mpu6050::DlpfDesign& design);  // keeps the output, refills the delay line with it
    void settle(const std::array<double, 3>& value);      // as if the input had always been value
    void step(const std::array<double, 3>& input);
    const std::array<double, 3>& output() const { return y_; }

   private:
    std::array<double, 3> delayed(int ticks_ago) const;
    int delay_ticks_ = 0;
    double c_ = 1, a_ = 1;
    std::array<std::array<double, 3>, 64> history_{};  // ring of the last inputs, newest at head_
    int head_ = 0;
    std::array<double, 3> y_{};
  };

  struct Published {
    Image image{};
    double time_s = 0;
    std::uint64_t index = 0;
    double gyro_lsb_per_dps = 131;
    double accel_lsb_per_g = 16384;
  };

  void run_tick(std::int64_t tick, const ImuKinematics& truth);
  void step_accel(const ImuKinematics& truth);
  void step_gyro(const ImuKinematics& truth);
  std::array<double, 3> filter_input(mpu6050::Sensor sensor, const std::array<double, 3>& truth,
                                     const std::array<double, 3>& bias, const std::array<double, 3>& extra,
                                     double noise_density, double full_scale);
  void take_sample(double time_s, double die_temperature_C);
  void publish_if_idle();
  void on_config_written();
  int gyro_ticks_per_step() const;  // base ticks per gyro tick: 1 (8 kHz) or 8 (1 kHz)
  std::array<double, 3> noise(double input_rms);  // three white-noise draws

  Mpu6050Params params_;
  Mpu6050Faults faults_;
  NormalSource normal_;
  std::array<std::uint8_t, mpu6050::kRegisterCount> registers_{};

  Dlpf accel_filter_, gyro_filter_;
  int designed_cfg_ = -1;
  bool filters_settled_ = false;
  int gyro_ticks_since_sample_ = 0;

  Published internal_;   // the internal register set, updated at each sample
  Published published_;  // the user-facing set, copied from internal_ when the bus is idle
  std::uint64_t samples_taken_ = 0;

  bool transaction_open_ = false;
  bool expecting_pointer_ = false;
  std::uint8_t pointer_ = 0;

  double time_s_ = 0;
  std::int64_t next_tick_ = 0;
  bool have_truth_ = false;
  ImuKinematics last_truth_;
};

}  // namespace upright
