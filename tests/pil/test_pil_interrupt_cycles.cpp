// The cycle figures the spec loader's interrupt-load check holds a DC
// robot's top speed against (upright/firmware_cycles.hpp), measured exactly
// in simavr on the DC robot's firmware (models/dc-encoder-robot.yaml, the
// committed generated/dc-encoder-robot) with its wheels turning: on the
// stand (body clamped upright, wheels free) the speed loop drives them up
// once the firmware has armed, while a ground station talks to it. Each
// figure must cover what is measured and keep within 25 % of it, so it can
// neither be exceeded by a firmware change unnoticed nor drift into a guess.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "upright/firmware_cycles.hpp"
#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

namespace upright::test {
namespace {

// What an interrupt costs before the ISR's first instruction, where the
// profiler starts (it stops after the RETI): the AVR's response, 4 cycles
// (the PC pushed, I cleared; simavr 1.6 counts none), and the vector
// table's JMP, 3. As for the STEP pulse's figure (43 + 7 = 50).
constexpr double kInterruptEntryCycles = 4 + 3;
// How far above the measurement a figure may be and still be a measurement.
constexpr double kMaxMargin = 1.25;

RobotSpec dc_spec() { return load_spec(UPRIGHT_DC_SPEC); }


// On the stand for `seconds` with the ground station talking, `functions` timed.
PilOptions turning_wheels(double seconds, const std::vector<std::string>& functions) {
  PilOptions o;
  o.seconds = seconds;
  o.plant.mount = Mount::stand;
  o.uart = ground_station_traffic(seconds);
  o.profile_functions = functions;
  return o;
}

void print(const char* what, const FunctionProfile& p) {
  std::printf("%-34s calls %6llu  min %6llu  mean %8.1f  max %6llu cycles\n", what, (unsigned long long)p.calls,
              (unsigned long long)p.min_cycles, p.mean_cycles, (unsigned long long)p.max_cycles);
}

double total_cycles(const FunctionProfile& p) { return p.mean_cycles * static_cast<double>(p.calls); }

// Every edge's interrupt, timed from __vector_5's first instruction through
// its RETI, over the first 3.5 s: armed at 1.60 s, the wheels run up past
// the spec's top speed (about 6,300 edges/s a wheel by 3.5 s; the ISR decodes
// both wheels on every edge of either, so its path does not depend on which
// wheel moved). The ISR's paths differ only in its four pin tests (4 or 5
// cycles each) and in count()'s impossible-jump branch, which is shorter than
// the add it replaces: the wheels turning cover its longest path.
TEST(PilInterruptCycles, EncoderEdgeCostsAtMostTheFigureTheSpecCheckUses) {
  const RobotSpec spec = dc_spec();
  const PilRun run = run_pil(spec, UPRIGHT_DC_FIRMWARE, turning_wheels(3.5, {"__vector_5"}));
  ASSERT_EQ(run.stop_reason, "time");
  const FunctionProfile& isr = run.profiles.at(0);
  print("encoder-edge interrupt (__vector_5)", isr);
  const double with_entry = static_cast<double>(isr.max_cycles) + kInterruptEntryCycles;
  std::printf("longest %llu cycles + %.0f entry = %.0f; firmware_cycles::encoder_edge_interrupt %.0f (%.1f %% above); "
              "edges put out %ld + %ld\n",
              (unsigned long long)isr.max_cycles, kInterruptEntryCycles, with_entry,
              firmware_cycles::encoder_edge_interrupt, 100 * (firmware_cycles::encoder_edge_interrupt / with_entry - 1),
              run.trajectory.back().encoder_counts[0], run.trajectory.back().encoder_counts[1]);
  // The wheels turned: thousands of edges on each, thousands of interrupts.
  for (long counts : run.trajectory.back().encoder_counts) EXPECT_GT(std::labs(counts), 5000);
  EXPECT_GT(isr.calls, 5000u);
  EXPECT_GT(isr.min_cycles, 0u);
  EXPECT_LE(with_entry, firmware_cycles::encoder_edge_interrupt);
  EXPECT_LE(firmware_cycles::encoder_edge_interrupt, kMaxMargin * with_entry);
}

// The loop's CPU cycles per control step, as the check counts it: everything
// but sleep, less the encoder interrupts (the check adds those at the spec's
// top speed; simavr counts each as its body and the vector's JMP, 3 cycles,
// and nothing for the response), over 100 ms windows (one ground-station
// round each) from the first whole window after arming to 3.5 s. The worst
// window is the figure's measurement. robot_step's own time is printed: it
// runs from the tick to the step's end, its sleep while the sensor's burst
// crosses the bus and the interrupts taken meanwhile included, so it is the
// step's latency, not its load.
TEST(PilInterruptCycles, DcControlStepCostsAtMostTheFigureTheSpecCheckUses) {
  const RobotSpec spec = dc_spec();
  PilBoard board(spec, UPRIGHT_DC_FIRMWARE, turning_wheels(3.5, {"__vector_5", "upright::fw::robot_step"}));
  const double window_s = 0.1;
  double t = 0;
  while (board.run_until(t += window_s) && !board.record().trajectory.back().drivers_enabled) {
  }
  ASSERT_TRUE(board.record().trajectory.back().drivers_enabled) << "the firmware never armed";
  const double armed_by_s = t;
  double min_loop = 1e9, max_loop = 0, sum_loop = 0, steps = 0, isr_calls = 0;
  int windows = 0;
  while (t + window_s < 3.5 + 1e-9) {
    const std::uint64_t c0 = board.cycle(), s0 = board.sleep_cycles();
    const FunctionProfile isr0 = board.record().profiles.at(0), step0 = board.record().profiles.at(1);
    ASSERT_TRUE(board.run_until(t += window_s));
    const FunctionProfile& isr = board.record().profiles.at(0);
    const FunctionProfile& step = board.record().profiles.at(1);
    const double busy = static_cast<double>((board.cycle() - c0) - (board.sleep_cycles() - s0));
    const double edges = static_cast<double>(isr.calls - isr0.calls);
    const double in_isr = total_cycles(isr) - total_cycles(isr0) + 3 * edges;
    const double window_steps = static_cast<double>(step.calls - step0.calls);
    ASSERT_GT(window_steps, 0);
    const double loop = (busy - in_isr) / window_steps;
    min_loop = std::min(min_loop, loop);
    max_loop = std::max(max_loop, loop);
    sum_loop += busy - in_isr;
    steps += window_steps;
    isr_calls += edges;
    ++windows;
  }
  const PilRun run = board.finish();
  print("encoder-edge interrupt (__vector_5)", run.profiles.at(0));
  print("robot_step (latency, whole run)", run.profiles.at(1));
  std::printf("armed by %.1f s; %d windows of %.0f ms to %.1f s, %.0f steps, %.0f encoder interrupts, %zu MSP "
              "replies in the run; the loop per step, encoder interrupts out: min %.0f mean %.0f max %.0f cycles; "
              "firmware_cycles::control_step %.0f (%.1f %% above the max)\n",
              armed_by_s, windows, 1e3 * window_s, t, steps, isr_calls, run.msp_replies.size(), min_loop,
              sum_loop / steps, max_loop, firmware_cycles::control_step,
              100 * (firmware_cycles::control_step / max_loop - 1));
  // Long enough, the wheels turning, the ground station answered.
  EXPECT_GE(windows, 15);
  EXPECT_GT(steps, 700);
  EXPECT_GT(isr_calls, 5000);
  EXPECT_GT(run.msp_replies.size(), 100u);
  EXPECT_LE(max_loop, firmware_cycles::control_step);
  EXPECT_LE(firmware_cycles::control_step, kMaxMargin * max_loop);
}

}  // namespace
}  // namespace upright::test
