// The blackbox's logic on the host: the packing's bytes, the ring keeping
// the last samples at its rate, the freeze at an event, the EEPROM write a
// byte per call into records of storage/record.hpp, a write cut short, and
// BLACKBOX_CLEAR.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "protocol/msp_blackbox.hpp"
#include "storage/blackbox.hpp"

namespace upright::fw {
namespace {

struct ArrayStore {
  ArrayStore() { bytes.fill(0xFF); }
  uint8_t read(uint16_t address) const { return bytes.at(address); }
  void write(uint16_t address, uint8_t value) {
    bytes.at(address) = value;
    ++writes;
  }
  std::array<uint8_t, 1024> bytes;
  int writes = 0;
};

const uint8_t kCapacity = 50;
const BlackboxConfig kConfig = {kCapacity, 5, 500, {2, 1, 4}, kBlackboxStepper, 20000, 0xBEEF};

BlackboxSample sample_number(int n) {
  BlackboxSample s = BlackboxSample();
  s.tilt_decideg = static_cast<int16_t>(n);
  s.gyro_pitch = static_cast<int16_t>(-3 * n);
  s.accel_x = static_cast<int16_t>(16 * n);
  s.accel_z = 8192;
  s.motor_left = static_cast<int16_t>(160 * n);
  s.flags = kBlackboxArmed | kBlackboxMotorsOn;
  return s;
}

TEST(BlackboxPack, FieldsLandWhereTheReadmeSays) {
  BlackboxSample s;
  s.tilt_decideg = -451;       // 11 bits: 0x63D
  s.gyro_pitch = 0x1234;
  s.accel_x = -32768;          // >> 4: -2048 = 0x800
  s.accel_z = 8192 + 15;       // >> 4: 512 = 0x200 (the 15 LSB below a step are dropped)
  s.speed_mm_s = 200;          // >> 2: 50
  s.turn_dps = -90;            // >> 1: -45
  s.motor_left = 20000;        // >> 4: 1250 = 0x4E2
  s.motor_right = -20000;      // >> 4: -1250 = 0xB1E
  s.fault_code = 7;
  s.flags = kBlackboxFreshSample | kBlackboxMotorsOn;
  uint8_t out[kBlackboxSampleBytes];
  blackbox_pack(s, {2, 1, 4}, out);
  // tilt | fresh << 11 | fault << 12 = 0x7E3D; speed 50 (armed clear); turn
  // -45 in 7 bits (0x53) with motors on (0x80).
  const std::vector<uint8_t> expected = {0x3D, 0x7E, 0x34, 0x12, 0x00, 0x08, 0x20, 0x32, 0xD3, 0xE2, 0xE4, 0xB1};
  EXPECT_EQ(std::vector<uint8_t>(out, out + kBlackboxSampleBytes), expected);
}

TEST(BlackboxPack, CommandsBeyondTheirFieldSaturate) {
  BlackboxSample s = BlackboxSample();
  s.speed_mm_s = 30000;
  s.tilt_decideg = -1800;
  s.motor_left = -32768;
  uint8_t out[kBlackboxSampleBytes];
  blackbox_pack(s, {0, 0, 0}, out);
  EXPECT_EQ(out[7], 63);
  EXPECT_EQ(out[0] | ((out[1] & 0x07) << 8), 0x400);  // -1024: -102.4 deg
  EXPECT_EQ(out[9], 0x00);          // -2048: 0x800
  EXPECT_EQ(out[10] & 0x0F, 0x08);
}

// Runs `steps` control steps, sample n at step n; the event at event_step.
void run(Blackbox& box, int steps, int event_step) {
  for (int step = 0; step < steps; ++step) {
    if (step == event_step) box.note_event(7);
    if (box.step_due()) box.keep(sample_number(step));
  }
}

// The whole write of a frozen record.
void write_all(Blackbox& box, ArrayStore& store) {
  while (box.wants_write()) box.write_next(store, 0);
}

TEST(Blackbox, FreezesAtTheFirstSampleAfterTheEventAndWritesAByteACall) {
  std::vector<uint8_t> ring(blackbox_data_bytes(kCapacity));
  Blackbox box(kConfig, ring.data());
  run(box, 1000, 802);  // samples every 5 steps: 800, then 805 freezes (3 steps after the event)
  EXPECT_EQ(box.state(), kBlackboxFrozen);
  ArrayStore store;
  const uint16_t area = blackbox_area_bytes(kCapacity);
  EXPECT_EQ(area, 24 + 600 + 3 * 8);
  int calls = 0;
  while (box.wants_write()) {
    const int before = store.writes;
    box.write_next(store, 100);
    EXPECT_EQ(store.writes, before + 1) << "one EEPROM byte a step";
    ++calls;
    ASSERT_LT(calls, 2000);
  }
  EXPECT_EQ(calls, area + 1);  // the info record's magic spoilt first
  EXPECT_EQ(box.state(), kBlackboxRecording);
  EXPECT_TRUE(box.stored());
  EXPECT_EQ(box.stored_event_code(), 7);
  EXPECT_EQ(box.stored_samples(), kCapacity);
  // Every record checks; the data hold samples 560 .. 805, oldest first.
  const RecordKey info_key = {kBlackboxInfoLayoutVersion, 0xBEEF};
  uint8_t info[kBlackboxInfoBytes];
  ASSERT_EQ(load_record(store, 100, info_key, info, kBlackboxInfoBytes), kRecordOk);
  EXPECT_EQ(info[kBlackboxInfoEventAge], 3);
  EXPECT_EQ(info[kBlackboxInfoStepsPerSample], 5);
  EXPECT_EQ(info[kBlackboxInfoDataRecords], 3);
  std::vector<uint8_t> data;
  uint16_t at = static_cast<uint16_t>(100 + record_size(kBlackboxInfoBytes));
  const RecordKey data_key = {kBlackboxDataLayoutVersion, 0xBEEF};
  for (uint8_t length : {240, 240, 120}) {
    std::vector<uint8_t> payload(length);
    ASSERT_EQ(load_record(store, at, data_key, payload.data(), length), kRecordOk);
    data.insert(data.end(), payload.begin(), payload.end());
    at = static_cast<uint16_t>(at + record_size(length));
  }
  EXPECT_EQ(at, 100 + area);
  for (int i = 0; i < kCapacity; ++i) {
    const int step = 805 - 5 * (kCapacity - 1 - i);
    EXPECT_EQ((data[i * kBlackboxSampleBytes] | (data[i * kBlackboxSampleBytes + 1] << 8)) & 0x7FF, step);
  }
}

// A blackbox and its EEPROM, and the same EEPROM after a power cycle.
class BlackboxStore : public ::testing::Test {
 protected:
  Blackbox powered_again() {
    Blackbox b(kConfig, ring.data());
    b.load(store, 0);
    return b;
  }
  std::vector<uint8_t> ring = std::vector<uint8_t>(blackbox_data_bytes(kCapacity));
  Blackbox box{kConfig, ring.data()};
  ArrayStore store;
};

TEST_F(BlackboxStore, AWriteCutShortLeavesNoRecordThatLoads) {
  run(box, 400, 300);
  write_all(box, store);
  EXPECT_TRUE(powered_again().stored());
  // A second event, its write cut after 100 bytes (a power loss).
  run(box, 400, 100);
  for (int i = 0; i < 100; ++i) box.write_next(store, 0);
  EXPECT_FALSE(powered_again().stored());
}

TEST_F(BlackboxStore, ClearSpoilsTheStoredRecordAndRecordingGoesOn) {
  run(box, 300, 250);
  write_all(box, store);
  Blackbox reloaded = powered_again();
  EXPECT_TRUE(reloaded.stored());
  EXPECT_EQ(reloaded.stored_event_code(), 7);
  reloaded.request_clear();
  ASSERT_TRUE(reloaded.wants_write());
  reloaded.write_next(store, 0);
  EXPECT_FALSE(reloaded.wants_write());
  EXPECT_FALSE(reloaded.stored());
  EXPECT_EQ(reloaded.state(), kBlackboxRecording);
  EXPECT_FALSE(powered_again().stored());
}

TEST_F(BlackboxStore, FewerSamplesThanItsCapacityBeforeTheEvent) {
  run(box, 60, 40);  // samples at 0, 5, .. 40: nine
  EXPECT_EQ(box.state(), kBlackboxFrozen);
  write_all(box, store);
  EXPECT_EQ(box.stored_samples(), 9);
  EXPECT_EQ(powered_again().stored_samples(), 9);
}

}  // namespace
}  // namespace upright::fw

namespace upright::fw {
namespace {

MspFrame request(uint8_t command, const std::vector<uint8_t>& payload) {
  return MspFrame{kMspRequest, command, static_cast<uint8_t>(payload.size()), payload.data()};
}

// The bytes of a frame the service wrote: direction, length, command, payload.
struct Written {
  uint8_t direction, length, command;
  std::vector<uint8_t> payload;
};
Written written(const uint8_t* frame, uint8_t n) {
  return {frame[2], frame[3], frame[4], std::vector<uint8_t>(frame + 5, frame + n - 1)};
}

// An EEPROM area of 648 bytes (byte i holds i mod 256), busy on demand.
struct FakeArea {
  uint8_t read(uint16_t offset, uint8_t length, uint8_t* out) const {
    if (busy || offset >= 648) return 0;
    if (length > 648 - offset) length = static_cast<uint8_t>(648 - offset);
    for (uint8_t i = 0; i < length; ++i) out[i] = static_cast<uint8_t>(offset + i);
    return length;
  }
  bool busy = false;
};

TEST(BlackboxMsp, InfoReadAndClearAreAnsweredOthersLeftToTheService) {
  const MspBlackboxInfo info = {2, 1, 7, 50, 648, 100, 321};
  FakeArea area;
  bool clear = false;
  uint8_t reply[kMspMaxFrame];
  const std::vector<uint8_t> none;
  const Written answer =
      written(reply, msp_respond_blackbox(request(kMspBlackboxInfo, none), info, area, clear, reply, sizeof(reply)));
  EXPECT_EQ(answer.direction, kMspReply);
  EXPECT_EQ(answer.payload, (std::vector<uint8_t>{2, 1, 7, 50, 0x88, 0x02, 100, 0, 0x41, 0x01}));
  EXPECT_FALSE(clear);

  const Written chunk = written(
      reply, msp_respond_blackbox(request(kMspBlackboxRead, {0x2C, 0x01, 30}), info, area, clear, reply, sizeof(reply)));
  EXPECT_EQ(chunk.direction, kMspReply);
  EXPECT_EQ(chunk.command, kMspBlackboxRead);
  ASSERT_EQ(chunk.payload.size(), 32u);  // kMspMaxPayload: the offset and 30 bytes
  EXPECT_EQ(chunk.payload[0], 0x2C);     // offset 300
  EXPECT_EQ(chunk.payload[1], 0x01);
  EXPECT_EQ(chunk.payload[2], 300 % 256);
  EXPECT_EQ(chunk.payload[31], (300 + 29) % 256);
  const Written tail = written(
      reply, msp_respond_blackbox(request(kMspBlackboxRead, {0x80, 0x02, 30}), info, area, clear, reply, sizeof(reply)));
  EXPECT_EQ(tail.payload.size(), 2u + 8u);  // 640 .. 647

  // Errors: a wrong length, more than 30 bytes, past the end, busy.
  for (const std::vector<uint8_t>& bad :
       {std::vector<uint8_t>{0, 1}, std::vector<uint8_t>{0, 1, 31}, std::vector<uint8_t>{0x88, 0x02, 1}}) {
    EXPECT_EQ(written(reply, msp_respond_blackbox(request(kMspBlackboxRead, bad), info, area, clear, reply,
                                                  sizeof(reply)))
                  .direction,
              kMspError);
  }
  area.busy = true;
  EXPECT_EQ(written(reply, msp_respond_blackbox(request(kMspBlackboxRead, {0, 0, 4}), info, area, clear, reply,
                                                sizeof(reply)))
                .direction,
            kMspError);

  msp_respond_blackbox(request(kMspBlackboxClear, none), info, area, clear, reply, sizeof(reply));
  EXPECT_TRUE(clear);
  EXPECT_EQ(msp_respond_blackbox(request(kMspStatus, none), info, area, clear, reply, sizeof(reply)), 0);
}

}  // namespace
}  // namespace upright::fw
