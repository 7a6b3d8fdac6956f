// The HC-05 side: bytes in at the spec's baud, bytes out, MSP framing.
#include <gtest/gtest.h>

#include <random>

#include "board_test_support.hpp"

namespace upright::test {
namespace {

TEST(PilBoardLink, BytesRoundTripAtTheSpecsBaud) {
  const RobotSpec spec = seed_spec();
  const auto board = started_board(spec);
  std::mt19937 engine(7);
  Bytes payload(32);
  for (auto& b : payload) b = static_cast<std::uint8_t>(engine());
  Bytes request{'e', static_cast<std::uint8_t>(payload.size())};
  request.insert(request.end(), payload.begin(), payload.end());
  EXPECT_EQ(exchange(*board, request, payload.size()), payload);

  // Back to back on the wire: one 8N1 frame (10 bits) apart.
  const auto& rx = board->record().uart_rx;
  ASSERT_EQ(rx.size(), request.size());
  const double frame_cycles = 10.0 * spec.mcu.clock_hz / spec.link.baud;
  for (std::size_t i = 1; i < rx.size(); ++i)
    EXPECT_NEAR((rx[i].time_s - rx[i - 1].time_s) * spec.mcu.clock_hz, frame_cycles, 0.5) << i;
  // The firmware's UBRR gives a baud within the 2 % an HC-05 tolerates.
  EXPECT_NEAR(board->record().counters.firmware_baud / spec.link.baud, 1.0, 0.025);
  EXPECT_EQ(board->record().counters.uart_rx_fifo_full, 0u);
}

TEST(PilBoardLink, MspFramesAreEncodedAndDecoded) {
  const Bytes rc = msp_set_raw_rc({1000, 1100, 1200, 1300, 1400, 1500, 1600, 2000});
  ASSERT_EQ(rc.size(), 6u + 16u);
  EXPECT_EQ(Bytes(rc.begin(), rc.begin() + 5), (Bytes{'$', 'M', '<', 16, 200}));
  EXPECT_EQ(rc[5], 1000 & 0xFF);
  EXPECT_EQ(rc[6], 1000 >> 8);
  std::uint8_t checksum = 0;
  for (std::size_t i = 3; i + 1 < rc.size(); ++i) checksum ^= rc[i];
  EXPECT_EQ(rc.back(), checksum);

  // A reply frame, with line noise before it and a corrupted copy after.
  Bytes reply = msp_request(101, {1, 2, 3});
  reply[2] = '>';
  Bytes corrupted = reply;
  corrupted[5] ^= 0x40;
  Bytes stream{'x', '$', 'M'};
  for (const Bytes* part : {&reply, &corrupted})
    for (std::uint8_t b : *part) stream.push_back(b);
  MspReplyDecoder decoder;
  std::vector<MspReply> frames;
  for (std::uint8_t b : stream)
    if (decoder.feed(b, 0)) frames.push_back(decoder.frame());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].command, 101);
  EXPECT_EQ(frames[0].payload, (Bytes{1, 2, 3}));
  EXPECT_FALSE(frames[0].error);
  EXPECT_EQ(decoder.checksum_errors(), 1u);
}

TEST(PilBoardLink, RepliesFromTheFirmwareAreDecoded) {
  const auto board = started_board(seed_spec());
  Bytes frame = msp_request(108, {0x10, 0x00, 0xF0, 0xFF, 0x5A, 0x00});
  frame[2] = '>';  // the echo firmware sends it back as if it were its reply
  Bytes request{'e', static_cast<std::uint8_t>(frame.size())};
  request.insert(request.end(), frame.begin(), frame.end());
  exchange(*board, request, frame.size());
  const auto& replies = board->record().msp_replies;
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].command, 108);
  EXPECT_EQ(replies[0].payload, (Bytes{0x10, 0x00, 0xF0, 0xFF, 0x5A, 0x00}));
}

TEST(PilBoardLink, BytesDueDuringLinkLossNeverArrive) {
  PilOptions options = bench_options();
  options.seconds = 0.040;
  options.link_lost.push_back({0.010, 0.020});
  options.uart.push_back({0.002, {'e', 4, 'a', 'b'}});
  options.uart.push_back({0.015, {'c', 'd'}});  // lost
  options.uart.push_back({0.030, {'e', 'f'}});
  const PilRun run = run_pil(seed_spec(), test_firmware(), options);
  Bytes echoed;
  for (const UartByte& b : run.uart_tx) echoed.push_back(b.value);
  EXPECT_EQ(echoed, (Bytes{'a', 'b', 'e', 'f'}));
  EXPECT_EQ(run.counters.uart_rx_lost_link, 2u);
  EXPECT_EQ(run.counters.uart_rx_delivered, 6u);
}

}  // namespace
}  // namespace upright::test
