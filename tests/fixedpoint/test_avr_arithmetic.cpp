// The static arithmetic's inline-assembly helpers (residual_q23,
// mul_u8_hi, gyro_to_rate, add_40, mul_hi, mul16_hi) and clamp's fast paths
// on the simulated ATmega328P against their exact C model, over every input
// or a dense set (avr_arithmetic.cpp). The PIL equivalence runs cover them only at the
// inputs a run happens to reach.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

using namespace upright;

TEST(AvrArithmetic, InlineAssemblyHelpersMatchTheirExactModel) {
  const RobotSpec spec = load_spec(UPRIGHT_SEED_SPEC);
  PilOptions o;
  o.seconds = 6.0;  // the program ends (sleeps with interrupts off) well before
  o.plant.mount = Mount::stand;
  const PilRun run = run_pil(spec, UPRIGHT_AVR_ARITHMETIC_ELF, o);
  EXPECT_EQ(run.stop_reason.rfind("avr done", 0), 0u) << run.stop_reason;
  std::vector<uint8_t> bytes;
  for (const UartByte& b : run.uart_tx) bytes.push_back(b.value);
  ASSERT_EQ(bytes.size(), 26u);
  EXPECT_EQ(bytes.front(), 'A');
  EXPECT_EQ(bytes.back(), 'Z');
  auto count = [&](int i) {
    uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = v << 8 | bytes[1 + 4 * i + k];
    return v;
  };
  EXPECT_EQ(count(0), 0u) << "residual_q23 mismatches over 65536 (d, r)";
  EXPECT_EQ(count(1), 0u) << "mul_u8_hi mismatches over 525312 (a, b)";
  EXPECT_EQ(count(2), 0u) << "gyro_to_rate mismatches over every int16";
  EXPECT_EQ(count(3), 0u) << "clamp fast-path mismatches at eight limits";
  EXPECT_EQ(count(4), 0u) << "add_40 mismatches over 172032 (tilt, low, step)";
  EXPECT_EQ(count(5), 0u) << "mul_hi / mul16_hi mismatches over 4000 (x, k)";
}
