#include "upright/blackbox_record.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "storage/blackbox.hpp"
#include "storage/crc16.hpp"
#include "upright/step_failure.hpp"

namespace upright::groundstation {

namespace fw = upright::fw;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180;

[[noreturn]] void fail(const std::string& source, std::size_t offset, const std::string& what) {
  throw StepFailure(FailureKind::bad_input, fmt::format("{}: byte {} of the blackbox area: {}", source, offset, what));
}

int u16_at(const std::uint8_t* p) { return p[0] | (p[1] << 8); }
int s16_at(const std::uint8_t* p) { return static_cast<std::int16_t>(u16_at(p)); }

struct CheckedRecord {
  std::uint16_t config_id;
  std::vector<std::uint8_t> payload;
  std::size_t end;  // offset of the byte after the record
};

// The record of storage/record.hpp at `at`, with its layout version.
CheckedRecord checked_record(const std::vector<std::uint8_t>& area, std::size_t at, int layout_version,
                             const std::string& what, const std::string& source) {
  if (area.size() < at + fw::kRecordHeaderBytes)
    fail(source, area.size(), fmt::format("cut short in the {}'s header (the area has {} bytes)", what, area.size()));
  const std::uint8_t* h = area.data() + at;
  if (h[0] != fw::kRecordMagic0 || h[1] != fw::kRecordMagic1)
    fail(source, at, fmt::format("the {} has no record magic ('up'): no record stored, or cleared", what));
  if (h[2] != layout_version)
    fail(source, at + 2, fmt::format("the {}'s layout version is {}, not {}", what, h[2], layout_version));
  const std::size_t length = h[5];
  const std::size_t end = at + fw::record_size(static_cast<std::uint8_t>(length));
  if (area.size() < end)
    fail(source, area.size(),
         fmt::format("cut short in the {} ({} bytes from byte {}; the area has {})", what, end - at, at, area.size()));
  const std::uint16_t crc = fw::crc16(h, fw::kRecordHeaderBytes + length);
  const int stored = u16_at(h + fw::kRecordHeaderBytes + length);
  if (stored != crc)
    fail(source, at + fw::kRecordHeaderBytes + length,
         fmt::format("the {}'s CRC-16 is 0x{:04X}, its bytes {}..{} give 0x{:04X}: the record is corrupt", what, stored,
                     at, at + fw::kRecordHeaderBytes + length - 1, crc));
  return {static_cast<std::uint16_t>(u16_at(h + 3)),
          std::vector<std::uint8_t>(h + fw::kRecordHeaderBytes, h + fw::kRecordHeaderBytes + length), end};
}

int sign_extend(int v, int bits) { return (v & (1 << (bits - 1))) ? v - (1 << bits) : v; }

// The inverse of firmware/storage/blackbox.cpp's blackbox_pack.
BlackboxSample unpack(const std::uint8_t* p, const BlackboxRecord& r) {
  BlackboxSample s;
  const int word = u16_at(p);
  s.tilt_decideg = sign_extend(word & 0x7FF, 11);
  s.fresh_sample = (word & 0x800) != 0;
  s.fault_code = word >> 12;
  s.gyro_pitch_lsb = s16_at(p + 2);
  s.accel_x_lsb = sign_extend(p[4] | ((p[5] & 0x0F) << 8), 12) * (1 << r.accel_shift);
  s.accel_z_lsb = sign_extend((p[5] >> 4) | (p[6] << 4), 12) * (1 << r.accel_shift);
  s.speed_command_mm_s = sign_extend(p[7] & 0x7F, 7) * (1 << r.speed_shift);
  s.armed = (p[7] & 0x80) != 0;
  s.turn_command_dps = sign_extend(p[8] & 0x7F, 7) * (1 << r.turn_shift);
  s.motors_on = (p[8] & 0x80) != 0;
  s.motor_left = sign_extend(p[9] | ((p[10] & 0x0F) << 8), 12) * (1 << r.motor_shift);
  s.motor_right = sign_extend((p[10] >> 4) | (p[11] << 4), 12) * (1 << r.motor_shift);
  return s;
}

}  // namespace

double BlackboxRecord::time_s(std::size_t i) const {
  const double from_last = static_cast<double>(samples.size() - 1 - i);
  return (event_age_steps - from_last * steps_per_sample) / static_cast<double>(control_rate_hz);
}

BlackboxRecord parse_blackbox(const std::vector<std::uint8_t>& area, const std::string& source) {
  const CheckedRecord info = checked_record(area, 0, fw::kBlackboxInfoLayoutVersion, "info record", source);
  if (info.payload.size() != fw::kBlackboxInfoBytes)
    fail(source, 5, fmt::format("the info record has {} bytes, not {}", info.payload.size(), fw::kBlackboxInfoBytes));
  const std::uint8_t* in = info.payload.data();
  BlackboxRecord r;
  r.config_id = info.config_id;
  r.event_code = in[fw::kBlackboxInfoEventCode];
  const int valid = in[fw::kBlackboxInfoSamples];
  r.capacity = in[fw::kBlackboxInfoCapacity];
  r.steps_per_sample = in[fw::kBlackboxInfoStepsPerSample];
  r.control_rate_hz = u16_at(in + fw::kBlackboxInfoControlRateHz);
  r.event_age_steps = in[fw::kBlackboxInfoEventAge];
  r.speed_shift = in[fw::kBlackboxInfoSpeedShift];
  r.turn_shift = in[fw::kBlackboxInfoTurnShift];
  r.accel_shift = in[fw::kBlackboxInfoAccelShift];
  r.motor_shift = in[fw::kBlackboxInfoMotorShift];
  r.dc_motor = in[fw::kBlackboxInfoActuator] == fw::kBlackboxDcMotor;
  r.motor_full_scale = u16_at(in + fw::kBlackboxInfoMotorFullScale);
  const std::size_t info_at = fw::kRecordHeaderBytes;
  if (in[fw::kBlackboxInfoSampleBytes] != fw::kBlackboxSampleBytes)
    fail(source, info_at + fw::kBlackboxInfoSampleBytes,
         fmt::format("{} bytes a sample, not this decoder's {}", in[fw::kBlackboxInfoSampleBytes],
                     fw::kBlackboxSampleBytes));
  if (valid > r.capacity || r.steps_per_sample == 0 || r.control_rate_hz == 0 || r.motor_full_scale == 0)
    fail(source, info_at, fmt::format("an info record that cannot be: {} of {} samples, {} steps a sample at {} Hz",
                                      valid, r.capacity, r.steps_per_sample, r.control_rate_hz));
  std::vector<std::uint8_t> ring;
  std::size_t at = info.end;
  const int records = in[fw::kBlackboxInfoDataRecords];
  for (int i = 0; i < records; ++i) {
    const CheckedRecord data =
        checked_record(area, at, fw::kBlackboxDataLayoutVersion, fmt::format("data record {}", i), source);
    if (data.config_id != r.config_id)
      fail(source, at + 3, fmt::format("data record {} has config id 0x{:04X}, the info record 0x{:04X}", i,
                                       data.config_id, r.config_id));
    ring.insert(ring.end(), data.payload.begin(), data.payload.end());
    at = data.end;
  }
  if (ring.size() != static_cast<std::size_t>(r.capacity) * fw::kBlackboxSampleBytes)
    fail(source, at, fmt::format("the data records hold {} bytes, {} samples need {}", ring.size(), r.capacity,
                                 r.capacity * fw::kBlackboxSampleBytes));
  for (int slot = r.capacity - valid; slot < r.capacity; ++slot)
    r.samples.push_back(unpack(ring.data() + slot * fw::kBlackboxSampleBytes, r));
  return r;
}

ImuScales ImuScales::of(const RobotSpec& spec) { return {spec.imu.gyro_lsb_rad_s(), spec.imu.accel_lsb_m_s2()}; }

std::string blackbox_csv(const BlackboxRecord& r, const ImuScales& scales) {
  std::ostringstream out;
  const char* motor = r.dc_motor ? "duty" : "step_rate_hz";
  out << fmt::format(
      "time_s,tilt_rad,gyro_pitch_rad_s,accel_x_m_s2,accel_z_m_s2,speed_command_m_s,turn_command_rad_s,"
      "left_{0},right_{0},fault_code,armed,motors_on,fresh_sample\n",
      motor);
  const double motor_scale = r.dc_motor ? 1.0 / r.motor_full_scale : 1.0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const BlackboxSample& s = r.samples[i];
    out << fmt::format("{:.4f},{:.5f},{:.5f},{:.4f},{:.4f},{:.3f},{:.4f},{:.6g},{:.6g},{},{},{},{}\n", r.time_s(i),
                       s.tilt_decideg * 0.1 * kRadPerDeg, s.gyro_pitch_lsb * scales.gyro_rad_s_per_lsb,
                       s.accel_x_lsb * scales.accel_m_s2_per_lsb, s.accel_z_lsb * scales.accel_m_s2_per_lsb,
                       s.speed_command_mm_s * 1e-3, s.turn_command_dps * kRadPerDeg, s.motor_left * motor_scale,
                       s.motor_right * motor_scale, s.fault_code, s.armed ? 1 : 0, s.motors_on ? 1 : 0,
                       s.fresh_sample ? 1 : 0);
  }
  return out.str();
}

}  // namespace upright::groundstation
