// EEPROM record: CRC-16 check value, every single-bit error detected, and
// the fall-back to the generated defaults on any mismatch.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "storage/crc16.hpp"
#include "storage/tuned_params.hpp"

namespace upright::fw {
namespace {

// The host stand-in for eeprom_read_byte / eeprom_update_byte; erased
// EEPROM reads 0xFF.
struct ArrayStore {
  ArrayStore() { bytes.fill(0xFF); }
  uint8_t read(uint16_t address) const { return bytes.at(address); }
  void write(uint16_t address, uint8_t value) { bytes.at(address) = value; }
  std::array<uint8_t, 1024> bytes;  // the ATmega328P's EEPROM
};

const uint16_t kConfigId = 0xBEEF;

TunedParams sample_params() {
  TunedParams p;
  for (uint8_t row = 0; row < kMspPidRows; ++row) {
    p.pid.row[row] = {static_cast<uint8_t>(row * 3 + 1), static_cast<uint8_t>(row * 5 + 2),
                      static_cast<uint8_t>(row * 7 + 3)};
  }
  p.accel_zero[0] = -120;
  p.accel_zero[1] = 35;
  p.accel_zero[2] = 2047;
  return p;
}

TunedParams default_params() {
  TunedParams p;
  std::memset(&p, 0, sizeof(p));
  p.pid.row[0].p = 99;
  return p;
}

bool same(const TunedParams& a, const TunedParams& b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

TEST(Crc16, CcittFalseCheckValue) {
  const char* check = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(check), 9), 0x29B1);
  EXPECT_EQ(crc16(nullptr, 0), kCrc16Initial);
}

TEST(TunedParams, RoundTripThroughTheStore) {
  ArrayStore store;
  store_tuned_params(store, kConfigId, sample_params());
  TunedParams loaded;
  EXPECT_EQ(load_tuned_params(store, kConfigId, default_params(), loaded), kRecordOk);
  EXPECT_TRUE(same(loaded, sample_params()));
  EXPECT_EQ(record_size(kTunedParamsBytes), 44);  // of the 1024 bytes
}

TEST(TunedParams, ErasedEepromLoadsDefaults) {
  ArrayStore store;
  TunedParams loaded;
  EXPECT_EQ(load_tuned_params(store, kConfigId, default_params(), loaded), kRecordNoMagic);
  EXPECT_TRUE(same(loaded, default_params()));
}

TEST(TunedParams, OtherLayoutOrOtherGeneratedDefaultsLoadDefaults) {
  ArrayStore store;
  store_tuned_params(store, kConfigId, sample_params());
  TunedParams loaded;
  EXPECT_EQ(load_tuned_params(store, kConfigId + 1, default_params(), loaded), kRecordWrongConfig);
  EXPECT_TRUE(same(loaded, default_params()));

  const uint8_t payload[4] = {1, 2, 3, 4};
  save_record(store, kTunedParamsAddress, RecordKey{kTunedParamsLayoutVersion + 1, kConfigId}, payload, 4);
  EXPECT_EQ(load_tuned_params(store, kConfigId, default_params(), loaded), kRecordWrongVersion);
  EXPECT_TRUE(same(loaded, default_params()));
  save_record(store, kTunedParamsAddress, RecordKey{kTunedParamsLayoutVersion, kConfigId}, payload, 4);
  EXPECT_EQ(load_tuned_params(store, kConfigId, default_params(), loaded), kRecordWrongLength);
  EXPECT_TRUE(same(loaded, default_params()));
}

TEST(TunedParams, EverySingleBitErrorIsDetected) {
  ArrayStore clean;
  store_tuned_params(clean, kConfigId, sample_params());
  const uint16_t size = record_size(kTunedParamsBytes);
  int detected = 0;
  for (uint16_t byte = 0; byte < size; ++byte) {
    for (uint8_t bit = 0; bit < 8; ++bit) {
      ArrayStore damaged = clean;
      damaged.bytes[kTunedParamsAddress + byte] ^= static_cast<uint8_t>(1u << bit);
      TunedParams loaded = sample_params();
      const RecordStatus status = load_tuned_params(damaged, kConfigId, default_params(), loaded);
      EXPECT_NE(status, kRecordOk) << "byte " << byte << " bit " << int(bit);
      EXPECT_TRUE(same(loaded, default_params()));
      detected += status != kRecordOk;
    }
  }
  EXPECT_EQ(detected, size * 8);
}

TEST(TunedParams, EveryDoubleBitErrorInThePayloadIsDetectedByTheCrc) {
  // CRC-16/CCITT has Hamming distance 4 at this length: all 2-bit errors too.
  ArrayStore clean;
  store_tuned_params(clean, kConfigId, sample_params());
  const int first = kRecordHeaderBytes * 8;
  const int bits = (kTunedParamsBytes + kRecordCrcBytes) * 8;
  for (int a = first; a < first + bits; ++a) {
    for (int b = a + 1; b < first + bits; ++b) {
      ArrayStore damaged = clean;
      damaged.bytes[a / 8] ^= static_cast<uint8_t>(1u << (a % 8));
      damaged.bytes[b / 8] ^= static_cast<uint8_t>(1u << (b % 8));
      TunedParams loaded;
      ASSERT_EQ(load_tuned_params(damaged, kConfigId, default_params(), loaded), kRecordBadCrc)
          << a << " " << b;
    }
  }
}

}  // namespace
}  // namespace upright::fw
