// The plant and the AVR in one clock, the trace, the speed figure, the
// wall-clock pacing and the stop request.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "board_test_support.hpp"

namespace upright::test {
namespace {

TEST(PilBoardLockstep, PlantAdvancesWithTheAvrClock) {
  const RobotSpec spec = seed_spec();
  PilOptions options;
  options.seconds = 0.3;
  options.initial_tilt_rad = radians_from_degrees(5);
  options.stop_when_fallen = false;
  const PilRun run = run_pil(spec, test_firmware(), options);

  ASSERT_EQ(run.trajectory.size(), 300u);
  for (std::size_t k = 0; k < run.trajectory.size(); ++k) {
    const PilSample& s = run.trajectory[k];
    EXPECT_NEAR(s.plant_time_s, (k + 1) * 1e-3, 1e-12);
    EXPECT_NEAR(s.avr_time_s, s.plant_time_s, 1e-3);
    EXPECT_GE(s.avr_time_s, s.plant_time_s);
  }
  EXPECT_GE(run.counters.cycles, static_cast<std::uint64_t>(0.3 * spec.mcu.clock_hz));
  EXPECT_LT(run.counters.cycles, static_cast<std::uint64_t>(0.3 * spec.mcu.clock_hz) + 16);
  // Nobody balances it: held by motors that do not step, the robot topples forward.
  EXPECT_GT(run.trajectory.back().tilt_rad, options.initial_tilt_rad + 0.05);
  EXPECT_EQ(run.stop_reason, "time");
}

TEST(PilBoardLockstep, SensorClockFollowsThePlant) {
  PilOptions options;
  options.initial_tilt_rad = radians_from_degrees(3);
  PilBoard board(seed_spec(), test_firmware(), options);
  run_windows_to(board, 0.050);
  EXPECT_DOUBLE_EQ(board.sensor().time_s(), board.plant().time_s());
  EXPECT_DOUBLE_EQ(board.plant().time_s(), 0.050);
}

TEST(PilBoardLockstep, StopsWhenTheRobotHasFallen) {
  PilOptions options;
  options.seconds = 3;
  options.initial_tilt_rad = radians_from_degrees(20);
  const PilRun run = run_pil(seed_spec(), test_firmware(), options);
  EXPECT_TRUE(run.fallen);
  EXPECT_EQ(run.stop_reason, "fallen");
  EXPECT_LT(run.fallen_at_s, 1.5);
  EXPECT_NEAR(run.simulated_s, run.fallen_at_s, 1e-3);
}

// Pacing::wall_clock: the AVR never runs ahead of the wall clock (the stand
// board alone runs several times faster), and a long way behind only on a
// host too slow for it.
TEST(PilBoardLockstep, WallClockPacingKeepsTheAvrToRealTime) {
  PilOptions options = bench_options();
  options.pacing = Pacing::wall_clock;
  PilBoard board(seed_spec(), test_firmware(), options);
  const auto started = std::chrono::steady_clock::now();
  board.run_until(0.5);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_NEAR(board.time_s(), 0.5, 1e-3);
  EXPECT_GE(wall_s, 0.5 - 2e-3);  // the first window runs before the pacing's clock starts
  EXPECT_LT(wall_s, 1.0);
}

// A stop request (what a SIGINT handler sets) ends the run at the next window.
TEST(PilBoardLockstep, AStopRequestEndsTheRunInterrupted) {
  std::atomic<bool> stop{false};
  PilOptions options = bench_options();
  options.stop_request = &stop;
  PilBoard board(seed_spec(), test_firmware(), options);
  EXPECT_TRUE(board.run_until(0.05));
  stop.store(true);
  EXPECT_FALSE(board.run_until(1.0));
  EXPECT_NEAR(board.time_s(), 0.05, 1e-3);
  EXPECT_EQ(board.finish().stop_reason, "interrupted");
}

// A long session's record (ByteLogs::dropped, take_samples): the UART bytes
// and I2C transactions are counted but not kept, and the samples are handed
// over as they come, so nothing grows with the run's length.
TEST(PilBoardLockstep, DroppedByteLogsAndTakenSamplesKeepALongRunSmall) {
  PilOptions options = bench_options();
  options.byte_logs = ByteLogs::dropped;
  for (int i = 0; i < 10; ++i) options.uart.push_back({0.01 + 0.02 * i, {'b'}});  // a burst read each, 16 bytes back
  PilBoard board(seed_spec(), test_firmware(), options);
  board.run_until(0.15);
  const std::vector<PilSample> first = board.take_samples();
  board.run_until(0.25);
  const std::vector<PilSample> second = board.take_samples();
  ASSERT_EQ(first.size(), 150u);
  ASSERT_EQ(second.size(), 100u);
  EXPECT_NEAR(second.front().avr_time_s, 0.151, 1e-6);
  EXPECT_TRUE(board.record().trajectory.empty());
  const PilRun run = board.finish();
  EXPECT_EQ(run.counters.uart_rx_delivered, 10u);
  EXPECT_EQ(run.counters.uart_tx_bytes, 160u);
  EXPECT_GE(run.counters.twi_starts, 20u);  // address write, repeated START to read, per request
  EXPECT_TRUE(run.uart_rx.empty());
  EXPECT_TRUE(run.uart_tx.empty());
  EXPECT_LE(run.twi.size(), 1u);
}

TEST(PilBoardLockstep, SpeedRatioIsReported) {
  PilOptions options;
  options.seconds = 1.0;
  options.plant.mount = Mount::stand;
  options.uart.push_back({0.01, {'s', 0x01, 0xD0, 0x07}});  // 2000 pulses: a second of stepping
  const PilRun run = run_pil(seed_spec(), test_firmware(), options);
  EXPECT_NEAR(run.simulated_s, 1.0, 1e-3);
  EXPECT_GT(run.wall_s, 0);
  EXPECT_GT(run.speed_ratio, 0);
  // The 2000 pulses would end after the run: every one so far was counted.
  const StepCounter& left = run.counters.steps[0];
  EXPECT_GT(left.rising_edges, 1900u);
  EXPECT_LT(left.rising_edges, 2000u);
  EXPECT_EQ(left.position, static_cast<long>(left.rising_edges));
  // 8000 cycles apart, up to the few cycles of interrupt latency jitter.
  EXPECT_NEAR(static_cast<double>(left.last_edge_cycle - left.first_edge_cycle),
              static_cast<double>((left.rising_edges - 1) * 8000u), 4.0);
  std::ostringstream figure;
  figure << run.speed_ratio;
  RecordProperty("speed_ratio_sim_s_per_wall_s", figure.str());
  std::cout << "PIL speed: " << run.speed_ratio << " simulated s per wall s, "
            << run.simulated_s / run.cpu_s << " per CPU s (stand, stepping at 2 kHz)\n";
}

TEST(PilBoardLockstep, WritesAVcdTraceOfThePins) {
  const auto path = std::filesystem::temp_directory_path() / "upright_pil_board_test.vcd";
  std::filesystem::remove(path);
  PilOptions options = bench_options();
  options.seconds = 0.02;
  options.vcd_path = path.string();
  options.uart.push_back({0.001, {'s', 0x01, 10, 0}});
  const PilRun run = run_pil(seed_spec(), test_firmware(), options);
  EXPECT_EQ(run.counters.steps[0].rising_edges, 10u);
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("step_left"), std::string::npos);
  EXPECT_NE(text.str().find("$enddefinitions"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace upright::test
