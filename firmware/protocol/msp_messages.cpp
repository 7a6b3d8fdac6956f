#include "protocol/msp_messages.hpp"

#include "common/byte_order.hpp"

namespace upright { namespace fw {

uint8_t msp_serialize(const MspIdent& m, uint8_t* out) {
  out[0] = m.version;
  out[1] = m.multitype;
  out[2] = m.msp_version;
  put_u32(out + 3, m.capability);
  return kMspIdentSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspIdent& m) {
  if (length != kMspIdentSize) return false;
  m.version = in[0];
  m.multitype = in[1];
  m.msp_version = in[2];
  m.capability = get_u32(in + 3);
  return true;
}

uint8_t msp_serialize(const MspStatus& m, uint8_t* out) {
  put_u16(out, m.cycle_time_us);
  put_u16(out + 2, m.i2c_errors);
  put_u16(out + 4, m.sensors);
  put_u32(out + 6, m.flags);
  out[10] = m.current_set;
  out[11] = m.fault_code;
  return kMspStatusSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspStatus& m) {
  if (length != kMspStatusSize) return false;
  m.cycle_time_us = get_u16(in);
  m.i2c_errors = get_u16(in + 2);
  m.sensors = get_u16(in + 4);
  m.flags = get_u32(in + 6);
  m.current_set = in[10];
  m.fault_code = in[11];
  return true;
}

uint8_t msp_serialize(const MspRawImu& m, uint8_t* out) {
  for (uint8_t axis = 0; axis < 3; ++axis) {
    put_i16(out + 2 * axis, m.acc[axis]);
    put_i16(out + 6 + 2 * axis, m.gyro[axis]);
    put_i16(out + 12 + 2 * axis, m.mag[axis]);
  }
  return kMspRawImuSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspRawImu& m) {
  if (length != kMspRawImuSize) return false;
  for (uint8_t axis = 0; axis < 3; ++axis) {
    m.acc[axis] = get_i16(in + 2 * axis);
    m.gyro[axis] = get_i16(in + 6 + 2 * axis);
    m.mag[axis] = get_i16(in + 12 + 2 * axis);
  }
  return true;
}

uint8_t msp_serialize(const MspChannels& m, uint8_t* out) {
  for (uint8_t i = 0; i < kMspChannels; ++i) put_u16(out + 2 * i, m.value[i]);
  return kMspChannelsSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspChannels& m) {
  if (length != kMspChannelsSize) return false;
  for (uint8_t i = 0; i < kMspChannels; ++i) m.value[i] = get_u16(in + 2 * i);
  return true;
}

uint8_t msp_serialize(const MspAttitude& m, uint8_t* out) {
  put_i16(out, m.roll_decideg);
  put_i16(out + 2, m.pitch_decideg);
  put_i16(out + 4, m.heading_deg);
  return kMspAttitudeSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspAttitude& m) {
  if (length != kMspAttitudeSize) return false;
  m.roll_decideg = get_i16(in);
  m.pitch_decideg = get_i16(in + 2);
  m.heading_deg = get_i16(in + 4);
  return true;
}

// MultiWii sends the rows as consecutive (P, I, D) triples, the order of
// MspPidRow, so the bytes map one to one.
uint8_t msp_serialize(const MspPid& m, uint8_t* out) {
  for (uint8_t r = 0; r < kMspPidRows; ++r) {
    out[3 * r] = m.row[r].p;
    out[3 * r + 1] = m.row[r].i;
    out[3 * r + 2] = m.row[r].d;
  }
  return kMspPidSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspPid& m) {
  if (length != kMspPidSize) return false;
  for (uint8_t r = 0; r < kMspPidRows; ++r) {
    m.row[r].p = in[3 * r];
    m.row[r].i = in[3 * r + 1];
    m.row[r].d = in[3 * r + 2];
  }
  return true;
}

uint8_t msp_serialize(const MspBlackboxInfo& m, uint8_t* out) {
  out[0] = m.state;
  out[1] = m.stored;
  out[2] = m.event_code;
  out[3] = m.samples;
  put_u16(out + 4, m.area_bytes);
  put_u16(out + 6, m.sample_rate_hz);
  put_u16(out + 8, m.bytes_written);
  return kMspBlackboxInfoSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspBlackboxInfo& m) {
  if (length != kMspBlackboxInfoSize) return false;
  m.state = in[0];
  m.stored = in[1];
  m.event_code = in[2];
  m.samples = in[3];
  m.area_bytes = get_u16(in + 4);
  m.sample_rate_hz = get_u16(in + 6);
  m.bytes_written = get_u16(in + 8);
  return true;
}

uint8_t msp_serialize(const MspBlackboxRead& m, uint8_t* out) {
  put_u16(out, m.offset);
  out[2] = m.length;
  return kMspBlackboxReadSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspBlackboxRead& m) {
  if (length != kMspBlackboxReadSize) return false;
  m.offset = get_u16(in);
  m.length = in[2];
  return true;
}

uint8_t msp_serialize(const MspAnalog& m, uint8_t* out) {
  out[0] = m.vbat_decivolts;
  put_u16(out + 1, m.power_meter_sum_mah);
  put_u16(out + 3, m.rssi);
  put_u16(out + 5, m.amperage_centiamps);
  return kMspAnalogSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspAnalog& m) {
  if (length != kMspAnalogSize) return false;
  m.vbat_decivolts = in[0];
  m.power_meter_sum_mah = get_u16(in + 1);
  m.rssi = get_u16(in + 3);
  m.amperage_centiamps = get_u16(in + 5);
  return true;
}

uint8_t msp_serialize(const MspUprightVersion& m, uint8_t* out) {
  out[0] = m.major;
  out[1] = m.minor;
  out[2] = m.patch;
  put_u16(out + 3, m.config_id);
  put_u32(out + 5, m.spec_sha32);
  return kMspUprightVersionSize;
}

bool msp_parse(const uint8_t* in, uint8_t length, MspUprightVersion& m) {
  if (length != kMspUprightVersionSize) return false;
  m.major = in[0];
  m.minor = in[1];
  m.patch = in[2];
  m.config_id = get_u16(in + 3);
  m.spec_sha32 = get_u32(in + 5);
  return true;
}

}}  // namespace upright::fw
