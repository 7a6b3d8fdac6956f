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

inline uint16_t record_size(uint8_t payload_length) {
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

template <class Store>
void save_record(Store& store, uint16_t address, const RecordKey& key, const uint8_t* payload,
                 uint8_t length) {
  uint8_t header[kRecordHeaderBytes] = {
      kRecordMagic0, kRecordMagic1, key.layout_version, static_cast<uint8_t>(key.config_id),
      static_cast<uint8_t>(key.config_id >> 8), length};
  uint16_t crc = crc16(header, kRecordHeaderBytes);
  crc = crc16(payload, length, crc);
  uint16_t at = address;
  for (uint8_t i = 0; i < kRecordHeaderBytes; ++i) store.write(at++, header[i]);
  for (uint8_t i = 0; i < length; ++i) store.write(at++, payload[i]);
  store.write(at++, static_cast<uint8_t>(crc));
  store.write(at, static_cast<uint8_t>(crc >> 8));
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
