// The MPU6050 chip: internal clock, sensor paths, sampling, register file
// and I2C slave behaviour.
#include "upright/mpu6050.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace upright {

using namespace mpu6050;

namespace {

constexpr double kRadPerDeg = radians_per_degree;

std::int16_t to_counts(double lsb) {
  // Round half up, then saturate at the int16 limits as the chip does.
  const double rounded = std::floor(lsb + 0.5);
  return static_cast<std::int16_t>(std::clamp(rounded, -32768.0, 32767.0));
}

void put_big_endian(Mpu6050::Image& image, std::size_t offset, std::int16_t value) {
  const auto bits = static_cast<std::uint16_t>(value);
  image[offset] = static_cast<std::uint8_t>(bits >> 8);
  image[offset + 1] = static_cast<std::uint8_t>(bits & 0xFF);
}

std::int16_t get_big_endian(const Mpu6050::Image& image, std::size_t offset) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((image[offset] << 8) | image[offset + 1]));
}

double lerp(double a, double b, double w) { return a + (b - a) * w; }

ImuKinematics interpolate(const ImuKinematics& from, double t0, const ImuKinematics& to, double t1, double t) {
  const double w = (t1 > t0) ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
  ImuKinematics k;
  for (int i = 0; i < 3; ++i) {
    k.specific_force_m_s2[i] = lerp(from.specific_force_m_s2[i], to.specific_force_m_s2[i], w);
    k.angular_rate_rad_s[i] = lerp(from.angular_rate_rad_s[i], to.angular_rate_rad_s[i], w);
  }
  k.die_temperature_C = lerp(from.die_temperature_C, to.die_temperature_C, w);
  return k;
}

bool is_read_only(std::uint8_t address) {
  // Interrupt status, sensor and external-sensor data, FIFO count, WHO_AM_I.
  return (address >= kIntStatus && address <= 0x60) || address == 0x72 || address == 0x73 || address == kWhoAmI;
}

}  // namespace

// ---------------------------------------------------------------- parameters

Mpu6050Params Mpu6050Params::from_spec(const ImuSpec& imu, std::uint64_t seed) {
  Mpu6050Params p;
  p.i2c_address = imu.i2c_address;
  p.gyro_noise_density_rad_s_per_sqrt_hz = imu.gyro_noise_density_rad_s_per_sqrt_hz;
  p.accel_noise_density_m_s2_per_sqrt_hz = imu.accel_noise_density_m_s2_per_sqrt_hz;
  p.gyro_bias_rad_s = imu.gyro_bias_rad_s;
  p.accel_bias_m_s2 = imu.accel_bias_m_s2;
  p.seed = seed;
  return p;
}

Mpu6050Sample decode_output_image(const Mpu6050::Image& image, double gyro_lsb_per_dps, double accel_lsb_per_g) {
  Mpu6050Sample s;
  for (int i = 0; i < 3; ++i) {
    s.accel_counts[i] = get_big_endian(image, 2 * i);
    s.gyro_counts[i] = get_big_endian(image, 8 + 2 * i);
    s.specific_force_m_s2[i] = s.accel_counts[i] / accel_lsb_per_g * kStandardGravity_m_s2;
    s.angular_rate_rad_s[i] = s.gyro_counts[i] / gyro_lsb_per_dps * kRadPerDeg;
  }
  s.temp_counts = get_big_endian(image, 6);
  s.temperature_C = s.temp_counts / kTempLsbPerDegC + kTempOffsetDegC;
  return s;
}

// ---------------------------------------------------------------- DLPF

void Mpu6050::Dlpf::set_design(const DlpfDesign& design) {
  if (design.delay_ticks + 2 > static_cast<int>(history_.size()))
    throw std::logic_error("MPU6050 DLPF delay line too short for DLPF_CFG " + std::to_string(design.dlpf_cfg));
  delay_ticks_ = design.delay_ticks;
  c_ = design.newest_weight;
  a_ = design.alpha;
  history_.fill(y_);  // a change of setting keeps the output continuous
}

void Mpu6050::Dlpf::settle(const std::array<double, 3>& value) {
  history_.fill(value);
  y_ = value;
}

std::array<double, 3> Mpu6050::Dlpf::delayed(int ticks_ago) const {
  const int n = static_cast<int>(history_.size());
  return history_[(head_ - ticks_ago + n) % n];
}

void Mpu6050::Dlpf::step(const std::array<double, 3>& input) {
  head_ = (head_ + 1) % static_cast<int>(history_.size());
  history_[head_] = input;
  const auto newer = delayed(delay_ticks_);
  const auto older = delayed(delay_ticks_ + 1);
  for (int i = 0; i < 3; ++i) y_[i] += a_ * (c_ * newer[i] + (1 - c_) * older[i] - y_[i]);
}

// ---------------------------------------------------------------- chip

Mpu6050::Mpu6050(const Mpu6050Params& params) : params_(params), normal_(params.seed) { reset(); }

Mpu6050 Mpu6050::configured_from_spec(const ImuSpec& imu, std::uint64_t seed) {
  Mpu6050 chip(Mpu6050Params::from_spec(imu, seed));
  chip.configure(register_settings_for(imu));
  return chip;
}

void Mpu6050::reset() {
  registers_.fill(0);
  registers_[kPwrMgmt1] = kPowerOnPwrMgmt1;
  registers_[kWhoAmI] = kWhoAmIValue;
  internal_ = Published{};
  published_ = Published{};
  samples_taken_ = 0;
  filters_settled_ = false;
  gyro_ticks_since_sample_ = 0;
  designed_cfg_ = -1;
  on_config_written();
}

void Mpu6050::configure(const RegisterSettings& settings) {
  write_register(kSmplrtDiv, settings.smplrt_div);
  write_register(kConfig, settings.config);
  write_register(kGyroConfig, settings.gyro_config);
  write_register(kAccelConfig, settings.accel_config);
  write_register(kPwrMgmt1, settings.pwr_mgmt_1);
}

void Mpu6050::on_config_written() {
  const int cfg = dlpf_cfg();
  if (cfg == designed_cfg_) return;
  accel_filter_.set_design(dlpf_design(Sensor::accel, cfg));
  gyro_filter_.set_design(dlpf_design(Sensor::gyro, cfg));
  designed_cfg_ = cfg;
}

// ---------------------------------------------------------------- time

void Mpu6050::advance_to(double time_s, const ImuKinematics& truth) {
  if (!(time_s >= time_s_))
    throw std::invalid_argument("Mpu6050::advance_to: time went back from " + std::to_string(time_s_) + " s to " +
                                std::to_string(time_s) + " s");
  if (!have_truth_) {
    last_truth_ = truth;
    have_truth_ = true;
  }
  const double t0 = time_s_;
  const ImuKinematics from = last_truth_;
  // A tiny tolerance so that a call at k/8000 s, however it was computed, runs tick k.
  const auto last_tick = static_cast<std::int64_t>(std::floor(time_s * kBaseClock_hz + 1e-6));
  while (next_tick_ <= last_tick) {
    if (asleep()) {
      next_tick_ = last_tick + 1;
      break;
    }
    const int stride = gyro_ticks_per_step();  // accelerometer ticks (every 8) fall on these too
    if (next_tick_ % stride != 0) {
      next_tick_ += stride - next_tick_ % stride;
      continue;
    }
    run_tick(next_tick_, interpolate(from, t0, truth, time_s, next_tick_ / kBaseClock_hz));
    ++next_tick_;
  }
  time_s_ = time_s;
  last_truth_ = truth;
}

int Mpu6050::gyro_ticks_per_step() const {
  const int cfg = dlpf_cfg();
  return (cfg == 0 || cfg == 7) ? 1 : 8;
}

void Mpu6050::run_tick(std::int64_t tick, const ImuKinematics& truth) {
  if (!filters_settled_) {
    // Just woken: start both paths settled on the present (biased) input.
    std::array<double, 3> accel, gyro;
    for (int i = 0; i < 3; ++i) {
      accel[i] = truth.specific_force_m_s2[i] + params_.accel_bias_m_s2[i];
      gyro[i] = truth.angular_rate_rad_s[i] + params_.gyro_bias_rad_s[i] + faults_.extra_gyro_bias_rad_s[i];
    }
    accel_filter_.settle(accel);
    gyro_filter_.settle(gyro);
    filters_settled_ = true;
  }
  if (tick % 8 == 0) step_accel(truth);
  if (tick % gyro_ticks_per_step() == 0) {
    step_gyro(truth);
    if (++gyro_ticks_since_sample_ >= 1 + registers_[kSmplrtDiv]) {
      gyro_ticks_since_sample_ = 0;
      take_sample(tick / kBaseClock_hz, truth.die_temperature_C);
    }
  }
}

std::array<double, 3> Mpu6050::noise(double input_rms) {
  // Always three draws, so the noise sequence does not depend on the settings.
  std::array<double, 3> n;
  for (double& v : n) v = input_rms * normal_.next();
  return n;
}

// What a sensor's DLPF sees: the truth plus its bias, a fault's extra bias
// and the white noise of its density (scaled by the fault's multiplier), held
// to full scale.
std::array<double, 3> Mpu6050::filter_input(Sensor sensor, const std::array<double, 3>& truth,
                                            const std::array<double, 3>& bias, const std::array<double, 3>& extra,
                                            double noise_density, double full_scale) {
  const DlpfDesign& design = dlpf_design(sensor, designed_cfg_);
  const double output_rms = noise_density * faults_.noise_multiplier * std::sqrt(design.table_bandwidth_hz);
  const auto n = noise(output_rms / design.noise_gain);
  std::array<double, 3> input;
  for (int i = 0; i < 3; ++i) input[i] = std::clamp(truth[i] + bias[i] + extra[i] + n[i], -full_scale, full_scale);
  return input;
}

void Mpu6050::step_accel(const ImuKinematics& truth) {
  const double full_scale = 32768.0 / accel_lsb_per_g() * kStandardGravity_m_s2;
  accel_filter_.step(filter_input(Sensor::accel, truth.specific_force_m_s2, params_.accel_bias_m_s2, {0, 0, 0},
                                  params_.accel_noise_density_m_s2_per_sqrt_hz, full_scale));
}

void Mpu6050::step_gyro(const ImuKinematics& truth) {
  const double full_scale = 32768.0 / gyro_lsb_per_dps() * kRadPerDeg;
  gyro_filter_.step(filter_input(Sensor::gyro, truth.angular_rate_rad_s, params_.gyro_bias_rad_s,
                                 faults_.extra_gyro_bias_rad_s, params_.gyro_noise_density_rad_s_per_sqrt_hz,
                                 full_scale));
}

void Mpu6050::take_sample(double time_s, double die_temperature_C) {
  ++samples_taken_;
  if (!faults_.frozen) {
    const double accel_scale = accel_lsb_per_g() / kStandardGravity_m_s2;
    const double gyro_scale = gyro_lsb_per_dps() / kRadPerDeg;
    for (int i = 0; i < 3; ++i) {
      put_big_endian(internal_.image, 2 * i, to_counts(accel_filter_.output()[i] * accel_scale));
      put_big_endian(internal_.image, 8 + 2 * i, to_counts(gyro_filter_.output()[i] * gyro_scale));
    }
    put_big_endian(internal_.image, 6, to_counts((die_temperature_C - kTempOffsetDegC) * kTempLsbPerDegC));
    internal_.time_s = time_s;
    internal_.index = samples_taken_;
    internal_.gyro_lsb_per_dps = gyro_lsb_per_dps();
    internal_.accel_lsb_per_g = accel_lsb_per_g();
  }
  registers_[kIntStatus] |= kIntDataReady;
  publish_if_idle();
}

void Mpu6050::publish_if_idle() {
  if (transaction_open_) return;
  published_ = internal_;
  std::copy(published_.image.begin(), published_.image.end(), registers_.begin() + kAccelXoutH);
}

// ---------------------------------------------------------------- registers

std::uint8_t Mpu6050::peek_register(std::uint8_t address) const {
  if (address >= kRegisterCount) return 0;
  if (faults_.all_zeros && address >= kAccelXoutH && address <= kGyroZoutL) return 0;
  if (address == kWhoAmI && faults_.who_am_i) return *faults_.who_am_i;
  return registers_[address];
}

std::uint8_t Mpu6050::read_register(std::uint8_t address) {
  const std::uint8_t value = peek_register(address);
  if (address == kIntStatus || (registers_[kIntPinCfg] & kIntPinCfgIntRdClear)) registers_[kIntStatus] = 0;
  return value;
}

void Mpu6050::write_register(std::uint8_t address, std::uint8_t value) {
  if (address >= kRegisterCount || is_read_only(address)) return;
  if (address == kPwrMgmt1) {
    if (value & kPwrMgmt1DeviceReset) {
      reset();
      return;
    }
    const bool was_asleep = asleep();
    registers_[address] = value;
    if (was_asleep && !asleep()) {
      filters_settled_ = false;
      gyro_ticks_since_sample_ = registers_[kSmplrtDiv];  // the first gyro tick samples
    }
    return;
  }
  registers_[address] = value;
  if (address == kConfig) on_config_written();
}

void Mpu6050::read_burst(std::uint8_t first_address, std::uint8_t* out, std::size_t count) {
  const bool was_open = transaction_open_;
  transaction_open_ = true;
  pointer_ = first_address;
  for (std::size_t i = 0; i < count; ++i) out[i] = i2c_read();
  if (!was_open) i2c_stop();
}

// ---------------------------------------------------------------- I2C slave

bool Mpu6050::acknowledges(int address_7bit) const {
  return !faults_.absent && !faults_.sda_held_low && address_7bit == params_.i2c_address;
}

bool Mpu6050::i2c_start(int address_7bit, bool read) {
  if (!acknowledges(address_7bit)) return false;
  transaction_open_ = true;
  expecting_pointer_ = !read;
  return true;
}

bool Mpu6050::i2c_write(std::uint8_t byte) {
  if (!transaction_open_) return false;
  if (expecting_pointer_) {
    pointer_ = byte;
    expecting_pointer_ = false;
  } else {
    write_register(pointer_, byte);
    pointer_ = static_cast<std::uint8_t>((pointer_ + 1) % kRegisterCount);
  }
  return true;
}

std::uint8_t Mpu6050::i2c_read() {
  if (!transaction_open_) return 0xFF;  // nobody drives the bus: it reads high
  const std::uint8_t value = read_register(pointer_);
  pointer_ = static_cast<std::uint8_t>((pointer_ + 1) % kRegisterCount);
  return value;
}

void Mpu6050::i2c_stop() {
  transaction_open_ = false;
  expecting_pointer_ = false;
  publish_if_idle();
}

// ---------------------------------------------------------------- state

Mpu6050::Image Mpu6050::output_image() const {
  Image image;
  for (std::size_t i = 0; i < image.size(); ++i) image[i] = peek_register(static_cast<std::uint8_t>(kAccelXoutH + i));
  return image;
}

Mpu6050Sample Mpu6050::latest_sample() const {
  Mpu6050Sample s = decode_output_image(output_image(), published_.gyro_lsb_per_dps, published_.accel_lsb_per_g);
  s.time_s = published_.time_s;
  s.index = published_.index;
  return s;
}

bool Mpu6050::asleep() const { return (registers_[kPwrMgmt1] & kPwrMgmt1Sleep) != 0; }
int Mpu6050::dlpf_cfg() const { return registers_[kConfig] & 0x07; }
int Mpu6050::gyro_range_dps() const { return mpu6050::gyro_range_dps((registers_[kGyroConfig] >> 3) & 3); }
int Mpu6050::accel_range_g() const { return mpu6050::accel_range_g((registers_[kAccelConfig] >> 3) & 3); }
double Mpu6050::gyro_lsb_per_dps() const { return mpu6050::gyro_lsb_per_dps((registers_[kGyroConfig] >> 3) & 3); }
double Mpu6050::accel_lsb_per_g() const { return mpu6050::accel_lsb_per_g((registers_[kAccelConfig] >> 3) & 3); }

double Mpu6050::sample_rate_hz() const {
  return kBaseClock_hz / gyro_ticks_per_step() / (1 + registers_[kSmplrtDiv]);
}

bool Mpu6050::data_ready() const { return (registers_[kIntStatus] & kIntDataReady) != 0; }
bool Mpu6050::interrupt_asserted() const { return data_ready() && (registers_[kIntEnable] & kIntDataReady) != 0; }

}  // namespace upright
