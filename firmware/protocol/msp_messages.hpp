// Payloads of the MSP messages the robot speaks, laid out as MultiWii 2.3
// sends them (what EZ-GUI and MultiWiiConf parse). Each message has a
// serialiser writing its payload (returns the byte count) and a parser
// checking the exact length (returns false on any other length); the robot
// uses one direction, ground-station code (tests, the PIL board) the other.
#pragma once

#include <stdint.h>

#include "protocol/msp.hpp"

namespace upright { namespace fw {

// 100 IDENT: 7 bytes.
struct MspIdent {
  uint8_t version;      // firmware version, MultiWii style (230 = 2.3)
  uint8_t multitype;    // airframe type number
  uint8_t msp_version;  // 0
  uint32_t capability;  // bit flags
};
const uint8_t kMspIdentSize = 7;

// STATUS flag bits (MultiWii box bits; BOXARM is always bit 0).
const uint32_t kMspFlagArmed = 1ul << 0;
const uint32_t kMspFlagAngleMode = 1ul << 1;
// Sensor-present bits (MultiWii: ACC | BARO << 1 | MAG << 2 | GPS << 3 | SONAR << 4).
const uint16_t kMspSensorAcc = 1u << 0;

// 101 STATUS: the MultiWii 2.3 fields (11 bytes) followed by one byte with
// the robot's fault code. GUIs read the fields they know in order and ignore
// the trailing byte.
struct MspStatus {
  uint16_t cycle_time_us;
  uint16_t i2c_errors;
  uint16_t sensors;
  uint32_t flags;
  uint8_t current_set;
  uint8_t fault_code;
};
const uint8_t kMspStatusSize = 12;

// 102 RAW_IMU: 18 bytes, accelerometer, gyro, magnetometer in raw counts.
struct MspRawImu {
  int16_t acc[3];
  int16_t gyro[3];
  int16_t mag[3];
};
const uint8_t kMspRawImuSize = 18;

// 104 MOTOR and 105 RC / 200 SET_RAW_RC: eight 16-bit values (16 bytes).
// RC channel order: roll, pitch, yaw, throttle, aux1..aux4; 1000..2000 us,
// 1500 centred.
const uint8_t kMspChannels = 8;
struct MspChannels {
  uint16_t value[kMspChannels];
};
const uint8_t kMspChannelsSize = 16;
enum MspRcChannel : uint8_t { kRcRoll, kRcPitch, kRcYaw, kRcThrottle, kRcAux1, kRcAux2, kRcAux3, kRcAux4 };
const uint16_t kMspRcCentre = 1500;

// 108 ATTITUDE: 6 bytes; roll and pitch in 0.1 degree, heading in degrees.
struct MspAttitude {
  int16_t roll_decideg;
  int16_t pitch_decideg;
  int16_t heading_deg;
};
const uint8_t kMspAttitudeSize = 6;

// 112 PID / 202 SET_PID: ten (P, I, D) byte triples (30 bytes). MultiWii's
// rows: roll, pitch, yaw, alt, pos, posr, navr, level, mag, vel; what each
// row means on the robot is the firmware's mapping.
const uint8_t kMspPidRows = 10;
struct MspPidRow {
  uint8_t p;
  uint8_t i;
  uint8_t d;
};
struct MspPid {
  MspPidRow row[kMspPidRows];
};
const uint8_t kMspPidSize = 30;

// 70 BLACKBOX_INFO: 10 bytes.
struct MspBlackboxInfo {
  uint8_t state;           // BlackboxState: 0 recording, 1 frozen, 2 writing to EEPROM
  uint8_t stored;          // 1: a complete record is in EEPROM
  uint8_t event_code;      // the stored record's fault code (0: none stored)
  uint8_t samples;         // the stored record's valid samples
  uint16_t area_bytes;     // BLACKBOX_READ's offsets run from 0 to this
  uint16_t sample_rate_hz;
  uint16_t bytes_written;  // of the write in progress (or the last one)
};
const uint8_t kMspBlackboxInfoSize = 10;

// 71 BLACKBOX_READ: the request is the offset (2 bytes) and a length (1
// byte, at most kMspBlackboxChunkBytes); the reply is the offset and the
// bytes of the EEPROM area from there (fewer at its end). An error reply
// while an EEPROM byte is being written: ask again.
struct MspBlackboxRead {
  uint16_t offset;
  uint8_t length;
};
const uint8_t kMspBlackboxReadSize = 3;
const uint8_t kMspBlackboxChunkBytes = kMspMaxPayload - 2;

uint8_t msp_serialize(const MspBlackboxInfo& m, uint8_t* out);
uint8_t msp_serialize(const MspBlackboxRead& m, uint8_t* out);
bool msp_parse(const uint8_t* payload, uint8_t length, MspBlackboxInfo& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspBlackboxRead& m);

// 110 ANALOG: 7 bytes, as MultiWii 2.3 sends them. The robot measures only
// the pack voltage; it has no current sensor and no RSSI input, so those
// fields are 0.
struct MspAnalog {
  uint8_t vbat_decivolts;        // 0.1 V
  uint16_t power_meter_sum_mah;  // consumed charge
  uint16_t rssi;                 // 0..1023
  uint16_t amperage_centiamps;   // 0.01 A
};
const uint8_t kMspAnalogSize = 7;

// 60 UPRIGHT_VERSION (upright's own; firmware/README.md): which firmware
// for which spec, so `upright flash` can check what it wrote. 9 bytes.
struct MspUprightVersion {
  uint8_t major, minor, patch;  // the upright version the firmware was built by
  uint16_t config_id;           // the spec's config id (first 16 bits of its sha256)
  uint32_t spec_sha32;          // the first 32 bits of the spec's sha256
};
const uint8_t kMspUprightVersionSize = 9;

uint8_t msp_serialize(const MspIdent& m, uint8_t* out);
uint8_t msp_serialize(const MspStatus& m, uint8_t* out);
uint8_t msp_serialize(const MspRawImu& m, uint8_t* out);
uint8_t msp_serialize(const MspChannels& m, uint8_t* out);
uint8_t msp_serialize(const MspAttitude& m, uint8_t* out);
uint8_t msp_serialize(const MspPid& m, uint8_t* out);
uint8_t msp_serialize(const MspAnalog& m, uint8_t* out);
uint8_t msp_serialize(const MspUprightVersion& m, uint8_t* out);

bool msp_parse(const uint8_t* payload, uint8_t length, MspIdent& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspStatus& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspRawImu& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspChannels& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspAttitude& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspPid& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspAnalog& m);
bool msp_parse(const uint8_t* payload, uint8_t length, MspUprightVersion& m);

}}  // namespace upright::fw
