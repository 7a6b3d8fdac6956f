// A versioned, CRC-protected record in a byte store (the AVR's EEPROM, an
// array in the host tests).
//
// Layout at `address`, multi-byte fields little-endian:
//   0  'u' 'p'            magic: the area was written by this firmware
//   2  layout version     bumped whenever the payload layout changes
//   3  config id (2)      identifies the generated defaults (e.g. from the
//                         spec's hash): a firmware built for another tuning
//                         does not inherit stale gains
//   5  payload length
//   6  payload
//   6+n CRC-16/CCITT-FALSE over bytes 0 .. 5+n
//
// Store is any type with `uint8_t read(uint16_t address) const` and
// `void write(uint16_t address, uint8_t value)`; a template rather than a
// virtual interface because avr-gcc keeps vtables in RAM.
#pragma once

#include <stdint.h>

#include "storage/crc16.hpp"

namespace upright { namespace fw {

const uint8_t kRecordMagic0 = 'u';
const uint8_t kRecordMagic1 = 'p';
const uint8_t kRecordHeaderBytes = 6;
const uint8_t kRecordCrcBytes = 2;

constexpr uint16_t record_size(uint8_t payload_length) {
  return static_cast<uint16_t>(kRecordHeaderBytes + payload_length + kRecordCrcBytes);
}

enum RecordStatus : uint8_t {
  kRecordOk = 0,
  kRecordNoMagic,       // never written (erased EEPROM reads 0xFF)
  kRecordWrongVersion,
  kRecordWrongConfig,
  kRecordWrongLength,
  kRecordBadCrc,
};

struct RecordKey {
  uint8_t layout_version;
  uint16_t config_id;
};

// One record, byte by byte in address order: save_record's writer, and the
// blackbox's, which writes one byte per control step (an EEPROM byte takes
// 3.3 ms, longer than a step) while the control loop runs.
class RecordStream {
 public:
  void start(const RecordKey& key, uint8_t length) {
    header_[0] = kRecordMagic0;
    header_[1] = kRecordMagic1;
    header_[2] = key.layout_version;
    header_[3] = static_cast<uint8_t>(key.config_id);
    header_[4] = static_cast<uint8_t>(key.config_id >> 8);
    header_[5] = length;
    length_ = length;
    at_ = 0;
    crc_ = kCrc16Initial;
  }
  bool done() const { return at_ >= record_size(length_); }
  // Where the next byte goes, from the record's start.
  uint16_t offset() const { return at_; }
  // Whether the next byte is a payload byte (next() then needs it).
  bool wants_payload() const { return at_ >= kRecordHeaderBytes && at_ < payload_end(); }
  // The next byte of the record; payload_byte is used only when wants_payload().
  uint8_t next(uint8_t payload_byte) {
    const uint16_t at = at_++;
    if (at < kRecordHeaderBytes) return crc_byte(header_[at]);
    if (at < payload_end()) return crc_byte(payload_byte);
    return at == payload_end() ? static_cast<uint8_t>(crc_) : static_cast<uint8_t>(crc_ >> 8);
  }

 private:
  uint16_t payload_end() const { return static_cast<uint16_t>(kRecordHeaderBytes + length_); }
  uint8_t crc_byte(uint8_t b) {
    crc_ = crc16_update(crc_, b);
    return b;
  }
  uint8_t header_[kRecordHeaderBytes];
  uint8_t length_;
  uint16_t at_;
  uint16_t crc_;
};

template <class Store>
void save_record(Store& store, uint16_t address, const RecordKey& key, const uint8_t* payload,
                 uint8_t length) {
  RecordStream stream;
  stream.start(key, length);
  while (!stream.done()) {
    const uint16_t at = stream.offset();
    const uint8_t payload_byte = stream.wants_payload() ? payload[at - kRecordHeaderBytes] : 0;
    store.write(static_cast<uint16_t>(address + at), stream.next(payload_byte));
  }
}

// Reads the record into payload (length bytes) and checks it. On any status
// but kRecordOk the contents of payload are unspecified; callers fall back
// to their defaults.
template <class Store>
RecordStatus load_record(const Store& store, uint16_t address, const RecordKey& key,
                         uint8_t* payload, uint8_t length) {
  uint8_t header[kRecordHeaderBytes];
  uint16_t at = address;
  for (uint8_t i = 0; i < kRecordHeaderBytes; ++i) header[i] = store.read(at++);
  if (header[0] != kRecordMagic0 || header[1] != kRecordMagic1) return kRecordNoMagic;
  if (header[2] != key.layout_version) return kRecordWrongVersion;
  if ((header[3] | (static_cast<uint16_t>(header[4]) << 8)) != key.config_id) {
    return kRecordWrongConfig;
  }
  if (header[5] != length) return kRecordWrongLength;
  uint16_t crc = crc16(header, kRecordHeaderBytes);
  for (uint8_t i = 0; i < length; ++i) {
    payload[i] = store.read(at++);
    crc = crc16_update(crc, payload[i]);
  }
  const uint16_t stored = static_cast<uint16_t>(store.read(at) | (store.read(at + 1) << 8));
  return stored == crc ? kRecordOk : kRecordBadCrc;
}

}}  // namespace upright::fw
