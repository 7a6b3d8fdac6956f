// A long deterministic random run of the MSP parser, built with
// AddressSanitizer and UBSan (this executable compiles the firmware logic
// itself, instrumented): no crash or undefined behaviour on 10^6 random
// bytes, valid frames interleaved with garbage all recovered, and bounded
// work per call.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "msp_test_support.hpp"
#include "protocol/msp_parser.hpp"
#include "protocol/msp_service.hpp"
#include "protocol/ring_buffer.hpp"

namespace upright::fw {
namespace {

using test::FrameCollector;
using test::hand_frame;
using test::ReceivedFrame;

const uint32_t kSeed = 20240611;
const size_t kRandomBytes = 1000000;

// Noise rich in '$', 'M' and '<' so every parser state and every resync
// path is exercised, not just the idle state.
uint8_t header_biased_byte(std::mt19937& rng) {
  const uint32_t r = rng();
  switch (r & 7) {
    case 0: return '$';
    case 1: return 'M';
    case 2: return '<';
    case 3: return static_cast<uint8_t>((r >> 8) % (kMspMaxPayload + 4));  // plausible lengths
    default: return static_cast<uint8_t>(r >> 8);
  }
}

TEST(MspFuzz, MillionHeaderBiasedBytesKeepEveryInvariant) {
  std::mt19937 rng(kSeed);
  FrameCollector c;
  unsigned most_frames_per_byte = 0;
  for (size_t i = 0; i < kRandomBytes; ++i) {
    const unsigned n = c.feed({header_biased_byte(rng)});
    if (n > most_frames_per_byte) most_frames_per_byte = n;
    ASSERT_LE(c.parser.pending(), kMspMaxFrame);
  }
  for (const auto& f : c.frames) {
    ASSERT_LE(f.payload.size(), kMspMaxPayload);
    ASSERT_EQ(f.direction, '<');
  }
  // Each delivered frame occupies at least kMspOverhead held bytes.
  EXPECT_LE(most_frames_per_byte, kMspMaxFrame / kMspOverhead);
  EXPECT_LE(c.parser.stats().replay_max, kMspReplayBound);
  // The noise reached every state and every way out of it.
  const MspParserStats& s = c.parser.stats();
  EXPECT_GT(s.bad_checksum, 100);
  EXPECT_GT(s.oversize, 100);
  EXPECT_GT(s.bad_header, 100);
  EXPECT_GT(c.frames.size(), 0u);
  std::printf("frames %u, bad checksum %u, oversize %u, bad header %u, garbage %u, replay max %u\n",
              s.frames_ok, s.bad_checksum, s.oversize, s.bad_header, s.garbage_bytes, s.replay_max);
}

struct Interleaved {
  std::vector<uint8_t> bytes;
  std::vector<ReceivedFrame> frames;
};

Interleaved interleave(std::mt19937& rng, size_t garbage_total, bool header_biased) {
  Interleaved out;
  size_t garbage = 0;
  while (garbage < garbage_total) {
    const size_t gap = rng() % 65;
    for (size_t k = 0; k < gap; ++k) {
      out.bytes.push_back(header_biased ? header_biased_byte(rng) : static_cast<uint8_t>(rng()));
    }
    garbage += gap;
    std::vector<uint8_t> payload(rng() % (kMspMaxPayload + 1));
    for (auto& b : payload) b = static_cast<uint8_t>(rng());
    const uint8_t command = static_cast<uint8_t>(rng());
    const auto frame = hand_frame('<', command, payload);
    out.bytes.insert(out.bytes.end(), frame.begin(), frame.end());
    out.frames.push_back({'<', command, payload});
  }
  return out;
}

// How many of the sent frames appear, in order, among the received ones.
size_t recovered_in_order(const std::vector<ReceivedFrame>& sent,
                          const std::vector<ReceivedFrame>& received) {
  size_t matched = 0;
  size_t r = 0;
  for (const auto& s : sent) {
    size_t probe = r;
    while (probe < received.size() && !(received[probe] == s)) ++probe;
    if (probe < received.size()) {
      ++matched;
      r = probe + 1;
    }
  }
  return matched;
}

TEST(MspFuzz, EveryFrameBetweenUniformGarbageIsRecovered) {
  std::mt19937 rng(kSeed + 1);
  const Interleaved stream = interleave(rng, kRandomBytes, false);
  FrameCollector c;
  c.feed(stream.bytes);
  ASSERT_GT(stream.frames.size(), 25000u);
  EXPECT_EQ(recovered_in_order(stream.frames, c.frames), stream.frames.size());
  EXPECT_EQ(c.frames.size(), stream.frames.size());  // and no frame conjured from noise
}

TEST(MspFuzz, FramesBetweenHeaderBiasedGarbageAreRecoveredUnlessNoiseForgesAChecksum) {
  // Here the noise itself contains thousands of "$M<" headers; a frame is
  // lost only when such a false header's checksum happens to match (1 in
  // 256) over bytes that include the real frame.
  std::mt19937 rng(kSeed + 2);
  const Interleaved stream = interleave(rng, kRandomBytes, true);
  FrameCollector c;
  c.feed(stream.bytes);
  const size_t recovered = recovered_in_order(stream.frames, c.frames);
  EXPECT_GE(recovered, stream.frames.size() * 995 / 1000);
  std::printf("recovered %zu of %zu frames\n", recovered, stream.frames.size());
}

TEST(MspFuzz, PollingConsumesAtMostTheBudgetPerCall) {
  std::mt19937 rng(kSeed + 3);
  const Interleaved stream = interleave(rng, 200000, false);
  ByteRing<64> ring;
  FrameCollector c;
  auto handler = [](void* context, const MspFrame& frame) {
    static_cast<std::vector<ReceivedFrame>*>(context)->push_back(
        {frame.direction, frame.command,
         std::vector<uint8_t>(frame.payload, frame.payload + frame.length)});
  };
  const uint8_t kBudget = 16;
  size_t next = 0;
  size_t calls = 0;
  while (next < stream.bytes.size() || !ring.empty()) {
    // The "interrupt" delivers up to 20 bytes between two polls (more than
    // the budget, so the ring sometimes fills and the budget is what limits).
    for (int k = 0; k < 20 && next < stream.bytes.size() && ring.free_space() > 0; ++k) {
      ring.push(stream.bytes[next++]);
    }
    const uint8_t consumed = msp_poll(ring, c.parser, kBudget, handler, &c.frames);
    ASSERT_LE(consumed, kBudget);
    ++calls;
  }
  EXPECT_EQ(ring.overflows(), 0);
  EXPECT_GE(calls, stream.bytes.size() / kBudget);
  EXPECT_EQ(c.frames.size(), stream.frames.size());
}

}  // namespace

// The program's band check: the fuzz run takes both answers.
bool msp_accepts_pid(const MspPid& pid) { return pid.row[1].p <= 150; }

}  // namespace upright::fw
