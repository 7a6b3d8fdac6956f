// MSP v1 framing, message layouts, the robot's request handling, and the
// receive ring.
#include <gtest/gtest.h>

#include <cstring>

#include "msp_test_support.hpp"
#include "protocol/msp_encoder.hpp"
#include "protocol/msp_messages.hpp"
#include "protocol/msp_service.hpp"
#include "protocol/ring_buffer.hpp"

namespace upright::fw {
namespace {

using test::FrameCollector;
using test::hand_frame;
using test::ReceivedFrame;

std::vector<uint8_t> concat(std::initializer_list<std::vector<uint8_t>> parts) {
  std::vector<uint8_t> all;
  for (const auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

TEST(MspParser, AcceptsGoodFramesOfEveryLength) {
  FrameCollector c;
  std::vector<ReceivedFrame> expected;
  for (unsigned length = 0; length <= kMspMaxPayload; ++length) {
    std::vector<uint8_t> payload;
    for (unsigned i = 0; i < length; ++i) payload.push_back(static_cast<uint8_t>(37 * i + length));
    c.feed(hand_frame('<', static_cast<uint8_t>(length + 1), payload));
    expected.push_back({'<', static_cast<uint8_t>(length + 1), payload});
  }
  EXPECT_EQ(c.frames, expected);
  EXPECT_EQ(c.parser.stats().frames_ok, kMspMaxPayload + 1);
  EXPECT_EQ(c.parser.dropped_frames(), 0);
  EXPECT_EQ(c.parser.pending(), 0);
}

TEST(MspParser, KnownIdentRequestBytes) {
  // "$M<" 0 100 checksum 100: the request EZ-GUI sends first.
  FrameCollector c;
  c.feed({'$', 'M', '<', 0x00, 0x64, 0x64});
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].command, kMspIdent);
  EXPECT_TRUE(c.frames[0].payload.empty());
}

TEST(MspParser, DropsAndCountsBadChecksum) {
  FrameCollector c;
  auto bad = hand_frame('<', kMspSetRawRc, std::vector<uint8_t>(16, 0x55));
  bad.back() ^= 0x01;
  c.feed(bad);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(c.parser.stats().bad_checksum, 1);
  // The next good frame is unaffected.
  c.feed(hand_frame('<', kMspStatus, {}));
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].command, kMspStatus);
}

TEST(MspParser, RejectsOversizeLengthAtTheLengthByte) {
  FrameCollector c;
  c.feed({'$', 'M', '<', static_cast<uint8_t>(kMspMaxPayload + 1)});
  EXPECT_EQ(c.parser.stats().oversize, 1);
  EXPECT_EQ(c.parser.pending(), 0);  // nothing held: the parser is idle again
  c.feed({'$', 'M', '<', 255});
  EXPECT_EQ(c.parser.stats().oversize, 2);
  c.feed(hand_frame('<', kMspAttitude, {}));
  EXPECT_EQ(c.frames.size(), 1u);
}

TEST(MspParser, TruncatedFrameDoesNotCostTheFramesBehindIt) {
  FrameCollector c;
  auto cut = hand_frame('<', kMspSetPid, std::vector<uint8_t>(30, 7));
  cut.resize(12);  // the sender stopped mid-payload, then polled on
  const auto good = hand_frame('<', kMspRc, {});
  c.feed(cut);
  for (int k = 0; k < 8; ++k) c.feed(good);
  // The frames swallowed as "payload" are replayed once the truncated frame's
  // checksum fails (24 bytes later), so all eight arrive, the first late.
  ASSERT_EQ(c.frames.size(), 8u);
  for (const auto& f : c.frames) EXPECT_EQ(f.command, kMspRc);
  EXPECT_EQ(c.parser.stats().bad_checksum, 1);
  EXPECT_EQ(c.parser.pending(), 0);
}

TEST(MspParser, ResetDropsAPartialFrameAtOnce) {
  // The firmware may call reset() after a gap in the byte stream, so that a
  // truncated frame does not delay the next one.
  FrameCollector c;
  auto cut = hand_frame('<', kMspSetPid, std::vector<uint8_t>(30, 7));
  cut.resize(12);
  c.feed(cut);
  EXPECT_EQ(c.parser.pending(), 12);
  c.parser.reset();
  c.feed(hand_frame('<', kMspRc, {}));
  ASSERT_EQ(c.frames.size(), 1u);
}

TEST(MspParser, GarbageBetweenFramesIsSkipped) {
  FrameCollector c;
  const auto a = hand_frame('<', kMspIdent, {});
  const auto b = hand_frame('<', kMspSetRawRc, std::vector<uint8_t>(16, 0xDC));
  // Noise including a stray '$', "$M", "$M<" and '>' replies from an echo.
  c.feed(concat({{0x00, 0xFF, 'M', '<'}, a, {'$'}, b, {'$', 'M'}, a, {'$', 'M', '<'}, b,
                 hand_frame('>', kMspIdent, {1, 2, 3}), a}));
  ASSERT_EQ(c.frames.size(), 5u);
  EXPECT_EQ(c.frames[0].command, kMspIdent);
  EXPECT_EQ(c.frames[1].command, kMspSetRawRc);
  EXPECT_EQ(c.frames[2].command, kMspIdent);
  EXPECT_EQ(c.frames[3].command, kMspSetRawRc);
  EXPECT_EQ(c.frames[4].command, kMspIdent);
  EXPECT_GT(c.parser.stats().garbage_bytes, 0);
  EXPECT_GT(c.parser.stats().bad_header, 0);
}

TEST(MspParser, FalseHeaderWithLengthSwallowingAFrameIsResolved) {
  // "$M<" 20 in the noise would eat the following 8-byte frame as payload; the
  // parser replays from the real '$' once the false candidate fails.
  FrameCollector c;
  const auto good = hand_frame('<', kMspMotor, {9, 8});
  c.feed(concat({{'$', 'M', '<', 20, 0x11}, good, std::vector<uint8_t>(16, 0xAA)}));
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0], (ReceivedFrame{'<', kMspMotor, {9, 8}}));
}

TEST(MspParser, RolesAcceptOnlyTheirDirection) {
  FrameCollector robot(MspParser::kAcceptRequests);
  FrameCollector station(MspParser::kAcceptReplies);
  const auto bytes = concat({hand_frame('<', 1, {}), hand_frame('>', 2, {5}), hand_frame('!', 3, {})});
  robot.feed(bytes);
  station.feed(bytes);
  ASSERT_EQ(robot.frames.size(), 1u);
  EXPECT_EQ(robot.frames[0].command, 1);
  ASSERT_EQ(station.frames.size(), 2u);
  EXPECT_EQ(station.frames[0], (ReceivedFrame{'>', 2, {5}}));
  EXPECT_EQ(station.frames[1], (ReceivedFrame{'!', 3, {}}));
}

TEST(MspEncoder, MatchesHandBuiltFramesAndRefusesWhatDoesNotFit) {
  const uint8_t payload[3] = {0x10, 0x20, 0x30};
  uint8_t out[kMspMaxFrame];
  ASSERT_EQ(msp_encode('>', 77, payload, 3, out, sizeof(out)), 9);
  EXPECT_EQ(std::vector<uint8_t>(out, out + 9), hand_frame('>', 77, {0x10, 0x20, 0x30}));
  EXPECT_EQ(msp_encode('>', 77, payload, 3, out, 8), 0);
  uint8_t big[kMspMaxPayload + 1] = {};
  EXPECT_EQ(msp_encode('>', 77, big, kMspMaxPayload + 1, out, sizeof(out)), 0);
}

TEST(MspEncoder, WritesWholeFramesOrNothingToARing) {
  ByteRing<16> ring;
  const uint8_t payload[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_TRUE(msp_write(ring, '>', 5, payload, 8));   // 14 bytes
  EXPECT_FALSE(msp_write(ring, '>', 5, payload, 0));  // 6 more do not fit in 2
  EXPECT_EQ(ring.size(), 14);
  std::vector<uint8_t> got;
  uint8_t b;
  while (ring.pop(b)) got.push_back(b);
  EXPECT_EQ(got, hand_frame('>', 5, {1, 2, 3, 4, 5, 6, 7, 8}));
}

// One round trip per message: serialise, frame, parse the frame, decode.
template <class Message>
Message round_trip(const Message& sent, uint8_t command, uint8_t expected_size) {
  uint8_t payload[kMspMaxPayload];
  const uint8_t n = msp_serialize(sent, payload);
  EXPECT_EQ(n, expected_size);
  uint8_t frame[kMspMaxFrame];
  const uint8_t size = msp_encode('>', command, payload, n, frame, sizeof(frame));
  FrameCollector station(MspParser::kAcceptReplies);
  station.feed(std::vector<uint8_t>(frame, frame + size));
  Message received{};
  EXPECT_EQ(station.frames.size(), 1u);
  if (station.frames.size() == 1) {
    EXPECT_EQ(station.frames[0].command, command);
    EXPECT_TRUE(msp_parse(station.frames[0].payload.data(),
                          static_cast<uint8_t>(station.frames[0].payload.size()), received));
    EXPECT_FALSE(msp_parse(station.frames[0].payload.data(), static_cast<uint8_t>(n - 1), received));
  }
  return received;
}

TEST(MspMessages, IdentRoundTripAndLayout) {
  const MspIdent m = {230, 3, 0, 0x04030201u};
  const MspIdent r = round_trip(m, kMspIdent, 7);
  EXPECT_EQ(r.version, 230);
  EXPECT_EQ(r.multitype, 3);
  EXPECT_EQ(r.msp_version, 0);
  EXPECT_EQ(r.capability, 0x04030201u);
  uint8_t p[7];
  msp_serialize(m, p);
  EXPECT_EQ(std::vector<uint8_t>(p, p + 7), (std::vector<uint8_t>{230, 3, 0, 1, 2, 3, 4}));
}

TEST(MspMessages, StatusRoundTripAndLayout) {
  const MspStatus m = {2000, 0x0102, kMspSensorAcc, kMspFlagArmed | kMspFlagAngleMode, 0, 4};
  const MspStatus r = round_trip(m, kMspStatus, 12);
  EXPECT_EQ(r.cycle_time_us, 2000);
  EXPECT_EQ(r.i2c_errors, 0x0102);
  EXPECT_EQ(r.sensors, kMspSensorAcc);
  EXPECT_EQ(r.flags, kMspFlagArmed | kMspFlagAngleMode);
  EXPECT_EQ(r.fault_code, 4);
  uint8_t p[12];
  msp_serialize(m, p);
  // MultiWii 2.3 order: cycleTime, i2c_errors_count, sensor, flag (u32), set.
  EXPECT_EQ(std::vector<uint8_t>(p, p + 12),
            (std::vector<uint8_t>{0xD0, 0x07, 0x02, 0x01, 0x01, 0x00, 0x03, 0, 0, 0, 0, 4}));
}

TEST(MspMessages, RawImuRoundTrip) {
  const MspRawImu m = {{-1, 2, -32768}, {32767, -5, 6}, {7, 8, 9}};
  const MspRawImu r = round_trip(m, kMspRawImu, 18);
  EXPECT_EQ(0, std::memcmp(&m, &r, sizeof(m)));
}

TEST(MspMessages, MotorAndRcRoundTrip) {
  MspChannels m;
  for (uint8_t i = 0; i < kMspChannels; ++i) m.value[i] = static_cast<uint16_t>(1000 + 111 * i);
  const MspChannels motor = round_trip(m, kMspMotor, 16);
  const MspChannels rc = round_trip(m, kMspRc, 16);
  for (uint8_t i = 0; i < kMspChannels; ++i) {
    EXPECT_EQ(motor.value[i], m.value[i]);
    EXPECT_EQ(rc.value[i], m.value[i]);
  }
}

TEST(MspMessages, AttitudeRoundTripInDecidegrees) {
  const MspAttitude m = {-123, 1800, 359};
  const MspAttitude r = round_trip(m, kMspAttitude, 6);
  EXPECT_EQ(r.roll_decideg, -123);
  EXPECT_EQ(r.pitch_decideg, 1800);
  EXPECT_EQ(r.heading_deg, 359);
}

TEST(MspMessages, PidRoundTripAsTriples) {
  MspPid m;
  for (uint8_t row = 0; row < kMspPidRows; ++row) {
    m.row[row] = {static_cast<uint8_t>(10 + row), static_cast<uint8_t>(100 + row),
                  static_cast<uint8_t>(200 + row)};
  }
  const MspPid r = round_trip(m, kMspPid, 30);
  EXPECT_EQ(0, std::memcmp(&m, &r, sizeof(m)));
  uint8_t p[30];
  msp_serialize(m, p);
  EXPECT_EQ(p[3], 11);  // row 1 P follows row 0's (P, I, D)
  EXPECT_EQ(p[5], 201);
}

TEST(MspMessages, AnalogInMultiWiiOrder) {
  const MspAnalog m = {111, 0x0201, 0x0403, 0x0605};
  const MspAnalog r = round_trip(m, kMspAnalog, 7);
  EXPECT_EQ(r.vbat_decivolts, 111);
  EXPECT_EQ(r.amperage_centiamps, 0x0605);
  uint8_t p[7];
  msp_serialize(m, p);
  // MultiWii 2.3: vbat (u8), intPowerMeterSum, rssi, amperage (u16 each).
  EXPECT_EQ(std::vector<uint8_t>(p, p + 7), (std::vector<uint8_t>{111, 1, 2, 3, 4, 5, 6}));
}

TEST(MspMessages, UprightVersionLayout) {
  const MspUprightVersion m = {1, 2, 3, 0xBEEF, 0xBEEF1234u};
  const MspUprightVersion r = round_trip(m, kMspUprightVersion, 9);
  EXPECT_EQ(r.patch, 3);
  EXPECT_EQ(r.config_id, 0xBEEF);
  EXPECT_EQ(r.spec_sha32, 0xBEEF1234u);
  uint8_t p[9];
  msp_serialize(m, p);
  EXPECT_EQ(std::vector<uint8_t>(p, p + 9), (std::vector<uint8_t>{1, 2, 3, 0xEF, 0xBE, 0x34, 0x12, 0xEF, 0xBE}));
}

// The robot's side: requests in, replies out, through both parsers.
class MspServiceTest : public ::testing::Test {
 protected:
  MspServiceTest() {
    std::memset(&telemetry, 0, sizeof(telemetry));
    std::memset(&requests, 0, sizeof(requests));
    telemetry.ident = {230, 3, 0, 0};
    telemetry.status = {2000, 17, kMspSensorAcc, kMspFlagArmed, 0, 0};
    telemetry.attitude = {0, -52, 0};
    telemetry.analog = {111, 0, 0, 0};
    telemetry.upright_version = {0, 1, 0, 0x1234, 0x12345678u};
  }

  std::vector<ReceivedFrame> exchange(const std::vector<uint8_t>& request_bytes) {
    FrameCollector robot;
    robot.feed(request_bytes);
    FrameCollector station(MspParser::kAcceptReplies);
    for (const auto& f : robot.frames) {
      const MspFrame frame = {f.direction, f.command, static_cast<uint8_t>(f.payload.size()),
                              f.payload.data()};
      uint8_t reply[kMspMaxFrame];
      const uint8_t n = msp_respond(frame, telemetry, requests, reply, sizeof(reply));
      station.feed(std::vector<uint8_t>(reply, reply + n));
    }
    return station.frames;
  }

  MspTelemetry telemetry{};
  MspRequests requests{};
};

TEST_F(MspServiceTest, AnswersQueries) {
  const auto replies = exchange(concat({hand_frame('<', kMspStatus, {}), hand_frame('<', kMspAttitude, {})}));
  ASSERT_EQ(replies.size(), 2u);
  MspStatus status;
  ASSERT_TRUE(msp_parse(replies[0].payload.data(), static_cast<uint8_t>(replies[0].payload.size()), status));
  EXPECT_EQ(status.i2c_errors, 17);
  MspAttitude attitude;
  ASSERT_TRUE(msp_parse(replies[1].payload.data(), static_cast<uint8_t>(replies[1].payload.size()), attitude));
  EXPECT_EQ(attitude.pitch_decideg, -52);
}

TEST_F(MspServiceTest, AnswersAnalogAndUprightVersion) {
  const auto replies =
      exchange(concat({hand_frame('<', kMspAnalog, {}), hand_frame('<', kMspUprightVersion, {})}));
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0].direction, '>');
  MspAnalog analog;
  ASSERT_TRUE(msp_parse(replies[0].payload.data(), static_cast<uint8_t>(replies[0].payload.size()), analog));
  EXPECT_EQ(analog.vbat_decivolts, 111);
  EXPECT_EQ(replies[1].command, 60);
  MspUprightVersion version;
  ASSERT_TRUE(msp_parse(replies[1].payload.data(), static_cast<uint8_t>(replies[1].payload.size()), version));
  EXPECT_EQ(version.config_id, 0x1234);
  EXPECT_EQ(version.spec_sha32, 0x12345678u);
}

TEST_F(MspServiceTest, RecordsCommandsAndAcknowledges) {
  std::vector<uint8_t> rc;
  for (int i = 0; i < 8; ++i) {
    rc.push_back(static_cast<uint8_t>((1600 + i) & 0xFF));
    rc.push_back(static_cast<uint8_t>((1600 + i) >> 8));
  }
  const auto replies = exchange(concat({hand_frame('<', kMspSetRawRc, rc),
                                        hand_frame('<', kMspSetPid, std::vector<uint8_t>(30, 42)),
                                        hand_frame('<', kMspAccCalibration, {}),
                                        hand_frame('<', kMspEepromWrite, {})}));
  ASSERT_EQ(replies.size(), 4u);
  for (const auto& r : replies) {
    EXPECT_EQ(r.direction, '>');
    EXPECT_TRUE(r.payload.empty());
  }
  EXPECT_TRUE(requests.rc_received);
  EXPECT_EQ(requests.rc.value[kRcPitch], 1601);
  EXPECT_TRUE(requests.pid_received);
  EXPECT_EQ(requests.pid.row[9].d, 42);
  EXPECT_TRUE(requests.acc_calibration);
  EXPECT_TRUE(requests.eeprom_write);
}

TEST_F(MspServiceTest, WrongLengthAndUnknownCommandsGetErrors) {
  const auto replies = exchange(concat({hand_frame('<', kMspSetRawRc, std::vector<uint8_t>(15, 0)),
                                        hand_frame('<', 199, {})}));
  ASSERT_EQ(replies.size(), 2u);
  EXPECT_EQ(replies[0], (ReceivedFrame{'!', kMspSetRawRc, {}}));
  EXPECT_EQ(replies[1], (ReceivedFrame{'!', 199, {}}));
  EXPECT_FALSE(requests.rc_received);
}

TEST_F(MspServiceTest, ASetPidTheCheckRefusesGetsAnErrorAndLeavesThePidAsItWas) {
  std::vector<uint8_t> inside(30, 100), outside(30, 100);
  inside[3] = 150;  // row 1 (pitch), P
  outside[3] = 151;
  auto replies = exchange(hand_frame('<', kMspSetPid, inside));
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0], (ReceivedFrame{'>', kMspSetPid, {}}));
  ASSERT_TRUE(requests.pid_received);
  EXPECT_EQ(requests.pid.row[1].p, 150);
  requests.pid_received = false;
  replies = exchange(hand_frame('<', kMspSetPid, outside));
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0], (ReceivedFrame{'!', kMspSetPid, {}}));
  EXPECT_FALSE(requests.pid_received);
  EXPECT_EQ(requests.pid.row[1].p, 150);
}

TEST(ByteRing, FifoOrderAcrossIndexWrapAndFullDetection) {
  ByteRing<8> ring;
  uint8_t next_in = 0, next_out = 0, b = 0;
  for (int round = 0; round < 300; ++round) {  // indices wrap past 255 several times
    while (ring.push(next_in)) ++next_in;
    EXPECT_EQ(ring.size(), 8);
    EXPECT_EQ(ring.free_space(), 0);
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(ring.pop(b));
      EXPECT_EQ(b, next_out++);
    }
  }
  EXPECT_EQ(ring.overflows(), 255);  // one refused push per round, saturated
  while (ring.pop(b)) EXPECT_EQ(b, next_out++);
  EXPECT_TRUE(ring.empty());
  EXPECT_EQ(next_in, next_out);
}

TEST(ByteRing, PushAllQueuesWholeBlocksAcrossTheWrapOrNothing) {
  ByteRing<8> ring;
  uint8_t b = 0;
  const uint8_t block[5] = {10, 11, 12, 13, 14};
  for (int round = 0; round < 120; ++round) {  // 600 bytes: the indices wrap past 255
    ASSERT_TRUE(ring.push_all(block, 5));
    EXPECT_FALSE(ring.push_all(block, 4));  // 3 free: refused whole
    EXPECT_EQ(ring.size(), 5);
    for (int k = 0; k < 5; ++k) {
      ASSERT_TRUE(ring.pop(b));
      EXPECT_EQ(b, block[k]);
    }
  }
  EXPECT_EQ(ring.overflows(), 0);  // a refused block is the caller's choice, not a loss
  EXPECT_TRUE(ring.push_all(block, 0));
  ASSERT_TRUE(ring.push_all(block, 5));
  ASSERT_TRUE(ring.push_all(block, 3));  // exactly full
  EXPECT_EQ(ring.free_space(), 0);
}

}  // namespace

// The program's band check (the firmware's is controller_pid_in_band): here
// a SET_PID whose pitch P byte is above 150 is refused.
bool msp_accepts_pid(const MspPid& pid) { return pid.row[1].p <= 150; }

}  // namespace upright::fw
