// The blackbox: the last samples before a fault or a fall, kept in RAM at
// about 100 Hz, frozen at the event and written to EEPROM once the motors
// are off, one byte per control step (an EEPROM byte takes 3.3 ms), so that
// it survives a power cycle. The packing, each field's quantisation and the
// EEPROM layout are in firmware/README.md ("Blackbox").
//
// EEPROM area (addresses from its start), each part a record of
// storage/record.hpp (magic, layout version, config id, length, CRC-16):
//   info record (kBlackboxInfoBytes): what the samples are and the event
//   data records 0..n-1 (at most kBlackboxDataRecordBytes each): the ring
//     unrolled, oldest slot first; the last `samples` slots are valid.
// A write first spoils the info record's magic, writes the data records,
// then the info record: a write cut short by a power loss leaves no record
// that looks complete.
#pragma once

#include <stdint.h>

#include "storage/record.hpp"

namespace upright { namespace fw {

// One sample as the control step has it (raw sensor counts, the command in
// the controller's units, the motors' commands in steps/s or PWM counts).
struct BlackboxSample {
  int16_t tilt_decideg;
  int16_t gyro_pitch;     // raw MPU6050 counts (GYRO_YOUT)
  int16_t accel_x;        // raw counts (ACCEL_XOUT), before the stored zero
  int16_t accel_z;
  int16_t speed_mm_s;     // the drive command in force
  int16_t turn_dps;
  int16_t motor_left;     // steps/s (stepper) or signed PWM counts (DC)
  int16_t motor_right;
  uint8_t fault_code;     // safety/fault_code.hpp, < 16
  uint8_t flags;          // BlackboxFlag bits
};

enum BlackboxFlag : uint8_t {
  kBlackboxArmed = 0x01,
  kBlackboxMotorsOn = 0x02,
  kBlackboxFreshSample = 0x04,  // this step's sensor read succeeded
};

enum BlackboxActuator : uint8_t { kBlackboxStepper = 0, kBlackboxDcMotor = 1 };

// Right shifts of the fields that do not fit their bits at full resolution;
// chosen at build time from the spec's limits (blackbox_shift_to_fit).
struct BlackboxScaling {
  uint8_t speed_shift;  // speed_mm_s >> s into 7 bits
  uint8_t turn_shift;   // turn_dps >> s into 7 bits
  uint8_t motor_shift;  // motor >> s into 12 bits
};

// The packing (README "Blackbox"): tilt 11 bits, fresh-sample flag, fault
// code 4 bits; gyro 16; accel x and z 12 each; speed and turn 7 each, each
// with a flag bit (armed, motors on); the motors 12 each.
const uint8_t kBlackboxSampleBytes = 12;
const uint8_t kBlackboxAccelShift = 4;  // accel >> 4 into 12 bits: the full int16 range
const int16_t kBlackboxInt7Max = 63;
const int16_t kBlackboxInt11Max = 1023;  // tilt: +-102.3 deg in 0.1 deg
const int16_t kBlackboxInt12Max = 2047;
const uint8_t kBlackboxInfoBytes = 16;
const uint8_t kBlackboxDataRecordBytes = 240;
const uint8_t kBlackboxInfoLayoutVersion = 1;
// Not the info record's version: a data record can never pass for it.
const uint8_t kBlackboxDataLayoutVersion = 0x81;

// Offsets in the info record's payload.
enum BlackboxInfoField : uint8_t {
  kBlackboxInfoEventCode = 0,
  kBlackboxInfoSamples = 1,        // valid samples (the last ones of the ring)
  kBlackboxInfoCapacity = 2,       // slots in the data records
  kBlackboxInfoSampleBytes = 3,
  kBlackboxInfoStepsPerSample = 4,
  kBlackboxInfoControlRateHz = 5,  // 2 bytes
  kBlackboxInfoEventAge = 7,       // control steps from the event to the last sample
  kBlackboxInfoSpeedShift = 8,
  kBlackboxInfoTurnShift = 9,
  kBlackboxInfoAccelShift = 10,
  kBlackboxInfoMotorShift = 11,
  kBlackboxInfoActuator = 12,
  kBlackboxInfoDataRecords = 13,
  kBlackboxInfoMotorFullScale = 14,  // 2 bytes: the step-rate limit (steps/s) or the PWM counts of duty 1
};

// The smallest right shift that brings magnitude within field_max.
constexpr uint8_t blackbox_shift_to_fit(int32_t magnitude, int32_t field_max, uint8_t shift = 0) {
  return (magnitude >> shift) <= field_max ? shift : blackbox_shift_to_fit(magnitude, field_max, shift + 1);
}
// A sample every control_rate_hz / 100 steps (at least 100 Hz), 0.5 s of them.
constexpr uint8_t blackbox_steps_per_sample(uint16_t control_rate_hz) {
  return static_cast<uint8_t>(control_rate_hz >= 200 ? control_rate_hz / 100 : 1);
}
constexpr uint8_t blackbox_capacity(uint16_t control_rate_hz) {
  return static_cast<uint8_t>((control_rate_hz + 2 * blackbox_steps_per_sample(control_rate_hz) - 1) /
                              (2 * blackbox_steps_per_sample(control_rate_hz)));
}
constexpr uint16_t blackbox_data_bytes(uint8_t capacity) {
  return static_cast<uint16_t>(capacity * kBlackboxSampleBytes);
}
constexpr uint8_t blackbox_data_records(uint8_t capacity) {
  return static_cast<uint8_t>((blackbox_data_bytes(capacity) + kBlackboxDataRecordBytes - 1) /
                              kBlackboxDataRecordBytes);
}
constexpr uint16_t blackbox_area_bytes(uint8_t capacity) {
  return static_cast<uint16_t>(kRecordHeaderBytes + kBlackboxInfoBytes + kRecordCrcBytes +
                               blackbox_data_bytes(capacity) +
                               blackbox_data_records(capacity) * (kRecordHeaderBytes + kRecordCrcBytes));
}

// Packs a sample into kBlackboxSampleBytes bytes (README "Blackbox").
void blackbox_pack(const BlackboxSample& sample, const BlackboxScaling& scaling, uint8_t* out);

struct BlackboxConfig {
  uint8_t capacity;          // samples kept
  uint8_t steps_per_sample;  // control steps from one sample to the next
  uint16_t control_rate_hz;
  BlackboxScaling scaling;
  uint8_t actuator;          // BlackboxActuator
  uint16_t motor_full_scale; // steps/s or PWM counts of duty 1
  uint16_t config_id;        // the records' key, as the tuned parameters'
};

enum BlackboxState : uint8_t {
  kBlackboxRecording = 0,
  kBlackboxFrozen = 1,   // an event froze the ring; waiting for the motors to be off
  kBlackboxWriting = 2,  // into EEPROM, a byte per step; recording resumes after
};

class Blackbox {
 public:
  // ring: capacity * kBlackboxSampleBytes bytes; both owned by the caller
  // (kept by reference: RAM is the scarce resource).
  Blackbox(const BlackboxConfig& config, uint8_t* ring);

  // The stored record's info at start-up (the INFO reply reports it).
  template <class Store>
  void load(const Store& store, uint16_t area_address) {
    const RecordKey key = {kBlackboxInfoLayoutVersion, config_.config_id};
    uint8_t info[kBlackboxInfoBytes];
    stored_ = load_record(store, area_address, key, info, kBlackboxInfoBytes) == kRecordOk;
    stored_event_code_ = info[kBlackboxInfoEventCode];
    stored_samples_ = info[kBlackboxInfoSamples];
  }

  // The step disarmed the robot on a fault or a fall: the ring freezes at
  // the next sample (the step's own when it is due).
  void note_event(uint8_t fault_code);
  // Once per control step: whether this step's sample is to be kept.
  bool step_due();
  void keep(const BlackboxSample& sample);
  // An MSP BLACKBOX_CLEAR: the stored record is spoilt at the next write_next.
  void request_clear() { clear_pending_ = true; }

  // Whether write_next has a byte to write.
  bool wants_write() const { return clear_pending_ || state_ != kBlackboxRecording; }
  // Writes one byte (call only when the store is ready, the motors off).
  template <class Store>
  void write_next(Store& store, uint16_t area_address);

  BlackboxState state() const { return state_; }
  bool stored() const { return stored_; }
  uint8_t stored_event_code() const { return stored_ ? stored_event_code_ : 0; }
  uint8_t stored_samples() const { return stored_ ? stored_samples_ : 0; }
  uint16_t bytes_written() const { return written_; }
  uint16_t area_bytes() const { return blackbox_area_bytes(config_.capacity); }

 private:
  enum Phase : uint8_t { kInvalidate, kData, kInfo };
  // Byte i of the info record's payload, from the frozen record's state
  // (not kept as bytes: RAM is the scarce resource).
  uint8_t info_byte(uint8_t i) const;
  void start_data_record();
  uint16_t data_record_address() const;

  const BlackboxConfig& config_;
  uint8_t* ring_;
  BlackboxState state_;
  bool stored_;
  bool clear_pending_;
  bool event_pending_;
  uint8_t event_code_;
  uint8_t event_age_;
  uint8_t countdown_;
  uint8_t head_;   // the next slot to fill (the oldest once the ring is full)
  uint8_t count_;
  // The stored record's (after load or a write) or the frozen one's.
  uint8_t stored_event_code_;
  uint8_t stored_samples_;
  // The write in progress.
  Phase phase_;
  uint8_t record_;
  uint16_t ring_at_;  // byte of the ring the data stream reads next
  uint16_t written_;
  RecordStream stream_;
};

template <class Store>
void Blackbox::write_next(Store& store, uint16_t area_address) {
  if (clear_pending_) {
    store.write(area_address, 0xFF);  // the info record's magic: no record
    clear_pending_ = false;
    stored_ = false;
    return;
  }
  if (state_ == kBlackboxRecording) return;
  if (state_ == kBlackboxFrozen) {
    state_ = kBlackboxWriting;
    phase_ = kInvalidate;
    written_ = 0;
  }
  ++written_;
  if (phase_ == kInvalidate) {
    store.write(area_address, 0xFF);
    stored_ = false;
    phase_ = kData;
    record_ = 0;
    ring_at_ = static_cast<uint16_t>(head_ * kBlackboxSampleBytes);
    start_data_record();
    return;
  }
  if (phase_ == kData) {
    const uint16_t at = static_cast<uint16_t>(area_address + data_record_address() + stream_.offset());
    uint8_t payload_byte = 0;
    if (stream_.wants_payload()) {
      payload_byte = ring_[ring_at_];
      if (++ring_at_ == blackbox_data_bytes(config_.capacity)) ring_at_ = 0;
    }
    store.write(at, stream_.next(payload_byte));
    if (stream_.done()) {
      if (++record_ < blackbox_data_records(config_.capacity)) {
        start_data_record();
      } else {
        phase_ = kInfo;
        const RecordKey key = {kBlackboxInfoLayoutVersion, config_.config_id};
        stream_.start(key, kBlackboxInfoBytes);
      }
    }
    return;
  }
  const uint16_t offset = stream_.offset();
  const uint8_t payload_byte =
      stream_.wants_payload() ? info_byte(static_cast<uint8_t>(offset - kRecordHeaderBytes)) : 0;
  store.write(static_cast<uint16_t>(area_address + offset), stream_.next(payload_byte));
  if (stream_.done()) {
    stored_ = true;
    state_ = kBlackboxRecording;  // afresh: the next event's record replaces this one
    count_ = 0;
    countdown_ = 0;
    event_pending_ = false;
  }
}

}}  // namespace upright::fw
