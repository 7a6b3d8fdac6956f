// Datasheet tables of the MPU6050 and the DLPF designs derived from them.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "upright/mpu6050.hpp"

namespace upright::mpu6050 {

namespace {

struct TableRow {
  double bandwidth_hz;
  double delay_ms;
};

// Register map rev. 4.2, CONFIG: DLPF_CFG 0..6 (7 is reserved and runs as 0).
constexpr TableRow kAccelTable[7] = {{260, 0.0}, {184, 2.0}, {94, 3.0}, {44, 4.9},
                                     {21, 8.5},  {10, 13.8}, {5, 19.0}};
constexpr TableRow kGyroTable[7] = {{256, 0.98}, {188, 1.9}, {98, 2.8}, {42, 4.8},
                                    {20, 8.3},   {10, 13.4}, {5, 18.6}};

// |H(e^jw)|^2 of y[n] = (1-a) y[n-1] + a (c u[n] + (1-c) u[n-1]); the pure
// delay does not change the magnitude.
double magnitude_squared(double a, double c, double omega) {
  const std::complex<double> z_inv = std::polar(1.0, -omega);
  const std::complex<double> h = a * (c + (1 - c) * z_inv) / (1.0 - (1 - a) * z_inv);
  return std::norm(h);
}

// -3 dB frequency; both stages are monotonic low-passes, so bisection works.
double bandwidth_hz(double a, double c, double rate_hz) {
  if (magnitude_squared(a, c, pi) >= 0.5) return 0.5 * rate_hz;
  double lo = 0, hi = pi;
  for (int i = 0; i < 52; ++i) {
    const double mid = 0.5 * (lo + hi);
    (magnitude_squared(a, c, mid) > 0.5 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * rate_hz / (2 * pi);
}

// For a given pure delay D and weight c, the alpha that makes the DC group
// delay D + (1-c) + (1-a)/a equal to the target (in ticks).
double alpha_for(double target_ticks, int delay_ticks, double c) {
  const double lag_ticks = target_ticks - delay_ticks - (1 - c);
  return 1.0 / (1.0 + std::max(0.0, lag_ticks));
}

double noise_gain(double a, double c) {
  // h[0] = a c, h[n>=1] = a (1-a)^(n-1) (c (1-a) + 1 - c).
  const double b = 1 - a;
  const double tail = a * (c * b + 1 - c);
  return std::sqrt(a * a * c * c + tail * tail / (1 - b * b));
}

DlpfDesign design(Sensor sensor, int cfg) {
  const int row = (cfg == 7) ? 0 : cfg;
  const TableRow& t = (sensor == Sensor::accel) ? kAccelTable[row] : kGyroTable[row];
  DlpfDesign d;
  d.dlpf_cfg = cfg;
  d.rate_hz = (sensor == Sensor::gyro && row == 0) ? 8000 : 1000;
  d.table_bandwidth_hz = t.bandwidth_hz;
  d.table_delay_s = t.delay_ms * 1e-3;
  const double target_ticks = d.table_delay_s * d.rate_hz;

  // Search every pure delay D, and for each the weight c in its feasible
  // range, for the bandwidth closest to the table's (in ratio).
  double best_error = std::numeric_limits<double>::infinity();
  const int max_delay = static_cast<int>(std::floor(target_ticks + 1e-9));
  auto consider = [&](int delay_ticks, double c) {
    const double a = alpha_for(target_ticks, delay_ticks, c);
    const double bw = bandwidth_hz(a, c, d.rate_hz);
    const double error = std::abs(std::log(bw / t.bandwidth_hz));
    if (error < best_error - 1e-12) {
      best_error = error;
      d.delay_ticks = delay_ticks;
      d.newest_weight = c;
      d.alpha = a;
      d.bandwidth_hz = bw;
    }
  };
  constexpr int kGrid = 40;  // bandwidth is smooth in c: a coarse scan finds the crossing
  for (int delay_ticks = 0; delay_ticks <= max_delay; ++delay_ticks) {
    const double c_min = std::max(0.0, 1.0 - (target_ticks - delay_ticks));
    double previous_c = c_min;
    double previous_sign = 0;
    for (int i = 0; i <= kGrid; ++i) {
      const double c = c_min + (1 - c_min) * i / kGrid;
      const double bw = bandwidth_hz(alpha_for(target_ticks, delay_ticks, c), c, d.rate_hz);
      const double sign = (bw > t.bandwidth_hz) ? 1 : -1;
      consider(delay_ticks, c);
      if (i > 0 && sign != previous_sign) {
        // Refine the crossing to an exact match.
        double lo = previous_c, hi = c;
        for (int k = 0; k < 60; ++k) {
          const double mid = 0.5 * (lo + hi);
          const double bw_mid = bandwidth_hz(alpha_for(target_ticks, delay_ticks, mid), mid, d.rate_hz);
          (((bw_mid > t.bandwidth_hz) ? 1 : -1) == previous_sign ? lo : hi) = mid;
        }
        consider(delay_ticks, 0.5 * (lo + hi));
      }
      previous_c = c;
      previous_sign = sign;
    }
  }
  d.delay_s = (d.delay_ticks + (1 - d.newest_weight) + (1 - d.alpha) / d.alpha) / d.rate_hz;
  d.noise_gain = noise_gain(d.alpha, d.newest_weight);
  return d;
}


void require_code(int code, const char* what) {
  if (code < 0 || code > 3) throw std::invalid_argument(std::string(what) + " must be 0..3, got " + std::to_string(code));
}

}  // namespace

double gyro_lsb_per_dps(int fs_sel) {
  require_code(fs_sel, "FS_SEL");
  constexpr double kSensitivity[4] = {131.0, 65.5, 32.8, 16.4};
  return kSensitivity[fs_sel];
}

double accel_lsb_per_g(int afs_sel) {
  require_code(afs_sel, "AFS_SEL");
  return 16384.0 / (1 << afs_sel);
}

int gyro_range_dps(int fs_sel) {
  require_code(fs_sel, "FS_SEL");
  return 250 << fs_sel;
}

int accel_range_g(int afs_sel) {
  require_code(afs_sel, "AFS_SEL");
  return 2 << afs_sel;
}

int gyro_fs_sel_for_range(int range_dps) {
  for (int code = 0; code < 4; ++code)
    if (gyro_range_dps(code) == range_dps) return code;
  throw std::invalid_argument("MPU6050 gyro range must be 250, 500, 1000 or 2000 deg/s, got " +
                              std::to_string(range_dps));
}

int accel_afs_sel_for_range(int range_g) {
  for (int code = 0; code < 4; ++code)
    if (accel_range_g(code) == range_g) return code;
  throw std::invalid_argument("MPU6050 accelerometer range must be 2, 4, 8 or 16 g, got " +
                              std::to_string(range_g));
}

const DlpfDesign& dlpf_design(Sensor sensor, int dlpf_cfg) {
  if (dlpf_cfg < 0 || dlpf_cfg > 7)
    throw std::invalid_argument("DLPF_CFG must be 0..7, got " + std::to_string(dlpf_cfg));
  // Designed on first use, each setting once.
  static std::mutex mutex;
  static std::array<std::optional<DlpfDesign>, 16> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  std::optional<DlpfDesign>& entry = cache[(sensor == Sensor::accel ? 0 : 8) + dlpf_cfg];
  if (!entry) entry = design(sensor, dlpf_cfg);
  return *entry;
}

RegisterSettings register_settings_for(const ImuSpec& imu) {
  if (imu.dlpf_cfg < 0 || imu.dlpf_cfg > 6)
    throw std::invalid_argument("MPU6050 dlpf_cfg must be 0..6, got " + std::to_string(imu.dlpf_cfg));
  RegisterSettings s;
  s.config = static_cast<std::uint8_t>(imu.dlpf_cfg);
  s.gyro_config = static_cast<std::uint8_t>(gyro_fs_sel_for_range(imu.gyro_range_dps) << 3);
  s.accel_config = static_cast<std::uint8_t>(accel_afs_sel_for_range(imu.accel_range_g) << 3);
  const double gyro_rate_hz = (imu.dlpf_cfg == 0) ? 8000 : 1000;
  if (!(imu.sample_rate_hz > 0))
    throw std::invalid_argument("MPU6050 sample_rate_hz must be positive");
  const double divider = gyro_rate_hz / imu.sample_rate_hz;
  const long rounded = std::lround(divider);
  if (std::abs(divider - rounded) > 1e-9 * divider || rounded < 1 || rounded > 256)
    throw std::invalid_argument("MPU6050 sample rate " + std::to_string(imu.sample_rate_hz) +
                                " Hz is not " + std::to_string(static_cast<int>(gyro_rate_hz)) +
                                " Hz divided by an integer 1..256");
  s.smplrt_div = static_cast<std::uint8_t>(rounded - 1);
  return s;
}

}  // namespace upright::mpu6050
