#include "storage/blackbox.hpp"

#include "common/byte_order.hpp"

namespace upright { namespace fw {

namespace {

// x >> shift, saturated to +-limit (the commands are within the spec's
// limits, so saturation only guards against a wrong scaling).
int16_t scaled(int16_t x, uint8_t shift, int16_t limit) {
  const int16_t v = static_cast<int16_t>(x >> shift);
  if (v > limit) return limit;
  if (v < -limit - 1) return static_cast<int16_t>(-limit - 1);
  return v;
}

// Two 12-bit two's-complement fields in three bytes: a's low byte, a's high
// nibble with b's low nibble, b's high byte.
void put_12_12(uint8_t* out, int16_t a, int16_t b) {
  out[0] = static_cast<uint8_t>(a);
  out[1] = static_cast<uint8_t>(((a >> 8) & 0x0F) | ((b & 0x0F) << 4));
  out[2] = static_cast<uint8_t>(b >> 4);
}

// A 7-bit two's-complement field (the bit above it is a flag's).
uint8_t low7(int16_t v) { return static_cast<uint8_t>(v & 0x7F); }

}  // namespace

void blackbox_pack(const BlackboxSample& s, const BlackboxScaling& scaling, uint8_t* out) {
  const uint16_t tilt = static_cast<uint16_t>(scaled(s.tilt_decideg, 0, kBlackboxInt11Max) & 0x7FF);
  put_u16(out, static_cast<uint16_t>(tilt | ((s.flags & kBlackboxFreshSample) ? 0x800 : 0) |
                                     (static_cast<uint16_t>(s.fault_code & 0x0F) << 12)));
  put_i16(out + 2, s.gyro_pitch);
  // The arithmetic shift of a negative value rounds toward minus infinity:
  // the host's decoding multiplies back, so the error is within one step
  // below the true value.
  put_12_12(out + 4, static_cast<int16_t>(s.accel_x >> kBlackboxAccelShift),
            static_cast<int16_t>(s.accel_z >> kBlackboxAccelShift));
  out[7] = static_cast<uint8_t>(low7(scaled(s.speed_mm_s, scaling.speed_shift, kBlackboxInt7Max)) |
                                ((s.flags & kBlackboxArmed) ? 0x80 : 0));
  out[8] = static_cast<uint8_t>(low7(scaled(s.turn_dps, scaling.turn_shift, kBlackboxInt7Max)) |
                                ((s.flags & kBlackboxMotorsOn) ? 0x80 : 0));
  put_12_12(out + 9, scaled(s.motor_left, scaling.motor_shift, kBlackboxInt12Max),
            scaled(s.motor_right, scaling.motor_shift, kBlackboxInt12Max));
}

Blackbox::Blackbox(const BlackboxConfig& config, uint8_t* ring)
    : config_(config),
      ring_(ring),
      state_(kBlackboxRecording),
      stored_(false),
      clear_pending_(false),
      event_pending_(false),
      event_code_(0),
      event_age_(0),
      countdown_(0),
      head_(0),
      count_(0),
      stored_event_code_(0),
      stored_samples_(0),
      phase_(kInvalidate),
      record_(0),
      ring_at_(0),
      written_(0),
      stream_() {}

void Blackbox::note_event(uint8_t fault_code) {
  if (state_ != kBlackboxRecording || event_pending_) return;
  event_pending_ = true;
  event_code_ = fault_code;
  event_age_ = 0;
}

bool Blackbox::step_due() {
  if (state_ != kBlackboxRecording) return false;
  if (countdown_ == 0) {
    countdown_ = static_cast<uint8_t>(config_.steps_per_sample - 1);
    return true;
  }
  --countdown_;
  if (event_pending_) ++event_age_;
  return false;
}

void Blackbox::keep(const BlackboxSample& sample) {
  blackbox_pack(sample, config_.scaling, ring_ + head_ * kBlackboxSampleBytes);
  if (++head_ == config_.capacity) head_ = 0;
  if (count_ < config_.capacity) ++count_;
  if (event_pending_) {
    state_ = kBlackboxFrozen;
    stored_event_code_ = event_code_;
    stored_samples_ = count_;
  }
}

uint8_t Blackbox::info_byte(uint8_t i) const {
  switch (i) {
    case kBlackboxInfoEventCode: return stored_event_code_;
    case kBlackboxInfoSamples: return stored_samples_;
    case kBlackboxInfoCapacity: return config_.capacity;
    case kBlackboxInfoSampleBytes: return kBlackboxSampleBytes;
    case kBlackboxInfoStepsPerSample: return config_.steps_per_sample;
    case kBlackboxInfoControlRateHz: return static_cast<uint8_t>(config_.control_rate_hz);
    case kBlackboxInfoControlRateHz + 1: return static_cast<uint8_t>(config_.control_rate_hz >> 8);
    case kBlackboxInfoEventAge: return event_age_;
    case kBlackboxInfoSpeedShift: return config_.scaling.speed_shift;
    case kBlackboxInfoTurnShift: return config_.scaling.turn_shift;
    case kBlackboxInfoAccelShift: return kBlackboxAccelShift;
    case kBlackboxInfoMotorShift: return config_.scaling.motor_shift;
    case kBlackboxInfoActuator: return config_.actuator;
    case kBlackboxInfoDataRecords: return blackbox_data_records(config_.capacity);
    case kBlackboxInfoMotorFullScale: return static_cast<uint8_t>(config_.motor_full_scale);
    default: return static_cast<uint8_t>(config_.motor_full_scale >> 8);
  }
}

void Blackbox::start_data_record() {
  const uint16_t before = static_cast<uint16_t>(record_ * kBlackboxDataRecordBytes);
  const uint16_t left = static_cast<uint16_t>(blackbox_data_bytes(config_.capacity) - before);
  const RecordKey key = {kBlackboxDataLayoutVersion, config_.config_id};
  stream_.start(key, left < kBlackboxDataRecordBytes ? static_cast<uint8_t>(left) : kBlackboxDataRecordBytes);
}

uint16_t Blackbox::data_record_address() const {
  return static_cast<uint16_t>(record_size(kBlackboxInfoBytes) +
                               record_ * record_size(kBlackboxDataRecordBytes));
}

}}  // namespace upright::fw
