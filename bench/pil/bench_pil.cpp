// Exact cycle figures from simavr for the seed robot: the generated
// fixed-point controller beside the same blocks in float on the AVR (same
// inputs), and the real firmware's whole loop, CPU load and step interrupt
// on the PIL board, with the PIL speed. Prints the goals beside them.
//
// The loop is measured twice: the firmware built from the spec as it is
// (500 Hz), and the same firmware and design built from a copy of the spec
// with control_rate_hz 1000 (the "whole loop at 1 kHz" goal). Both
// run on the stand (wheels free, so the speed loop drives them to the
// spec's step-rate limit: the step interrupts' worst case) with a ground
// station's traffic on the link (EZ-GUI: SET_RAW_RC and telemetry requests
// every 100 ms).
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

using namespace upright;

namespace {

std::vector<FunctionProfile> profiles(const RobotSpec& spec, const std::string& elf,
                                      const std::vector<std::string>& functions) {
  PilOptions o;
  o.seconds = 1.0;  // the program ends (sleeps with interrupts off) well before
  o.plant.mount = Mount::stand;
  o.profile_functions = functions;
  return run_pil(spec, elf, o).profiles;
}

FunctionProfile profile(const RobotSpec& spec, const std::string& elf, const std::string& function) {
  return profiles(spec, elf, {function}).at(0);
}

// Cycles per step that a profiled callee of the step takes.
double per_step(const FunctionProfile& callee, const FunctionProfile& step) {
  return callee.mean_cycles * static_cast<double>(callee.calls) / static_cast<double>(step.calls);
}

void print(const char* what, const FunctionProfile& p) {
  std::printf("  %-34s calls %6llu  min %6llu  mean %8.1f  max %6llu cycles\n", what, (unsigned long long)p.calls,
              (unsigned long long)p.min_cycles, p.mean_cycles, (unsigned long long)p.max_cycles);
}

// A profile's calls and cycles from one snapshot to a later one.
struct Window {
  double calls = 0, cycles = 0;
  double mean() const { return calls > 0 ? cycles / calls : 0; }
};
Window window(const FunctionProfile& before, const FunctionProfile& after) {
  return {double(after.calls) - double(before.calls),
          after.mean_cycles * after.calls - before.mean_cycles * before.calls};
}

struct LoopFigures {
  double rate_hz = 0;
  double clock_hz = 0;
  double steps = 0;             // control steps in the window
  double busy = 0;              // CPU cycles per step, everything but sleep
  double controller = 0;        // the generated controller inside the loop, per step
  double step_isr = 0;          // both step-pulse interrupts, per step
  double step_isr_each = 0;     // one interrupt (max)
  double twi_isr = 0;           // the sensor burst's interrupts, per step
  double step_rate_hz[2] = {0, 0};
  double load_pct() const { return 100 * busy * rate_hz / clock_hz; }
};

// The loop over [from_s, to_s) of a board already set up; prints its
// profiles over the whole run (profile_functions: the five below, then extra).
LoopFigures measure_window(const RobotSpec& spec, PilBoard& board, double from_s, double to_s) {
  board.run_until(from_s);
  const PilRun a = board.record();
  const std::uint64_t c0 = board.cycle(), s0 = board.sleep_cycles();
  board.run_until(to_s);
  const PilRun& b = board.record();

  LoopFigures f;
  f.rate_hz = spec.mcu.control_rate_hz;
  f.clock_hz = spec.mcu.clock_hz;
  f.steps = double(b.counters.debug_pin.pulses - a.counters.debug_pin.pulses);
  f.busy = double((board.cycle() - c0) - (board.sleep_cycles() - s0)) / f.steps;
  f.controller = window(a.profiles[0], b.profiles[0]).cycles / f.steps;
  f.step_isr = (window(a.profiles[2], b.profiles[2]).cycles + window(a.profiles[3], b.profiles[3]).cycles) / f.steps;
  f.step_isr_each = double(std::max(b.profiles[2].max_cycles, b.profiles[3].max_cycles));
  f.twi_isr = window(a.profiles[4], b.profiles[4]).cycles / f.steps;
  const double window_s = (board.cycle() - c0) / spec.mcu.clock_hz;
  for (int w = 0; w < 2; ++w)
    f.step_rate_hz[w] = double(b.counters.steps[w].rising_edges - a.counters.steps[w].rising_edges) / window_s;

  for (std::size_t i = 5; i < b.profiles.size(); ++i) print(b.profiles[i].name.c_str(), b.profiles[i]);
  print("generated controller in the loop", b.profiles[0]);
  print("whole control step (robot_step)", b.profiles[1]);
  print("left step-pulse interrupt", b.profiles[2]);
  print("right step-pulse interrupt", b.profiles[3]);
  print("TWI interrupt (sensor burst)", b.profiles[4]);
  std::printf("  (robot_step runs from the tick to its end, its sleep while the sensor's burst crosses the bus "
              "included; MSP replies sent: %zu; longest start-to-start of two steps since reset: %llu cycles, the "
              "period %.0f)\n",
              b.msp_replies.size(), (unsigned long long)b.counters.debug_pin.max_period_cycles,
              spec.mcu.clock_hz / spec.mcu.control_rate_hz);
  std::printf("  %.2f..%.2f s: %.0f steps, step pulses %.0f + %.0f /s; per control step: CPU busy %.0f cycles "
              "(everything but sleep), of which step-pulse interrupts %.0f, TWI interrupts %.0f, generated "
              "controller %.0f, the rest %.0f\n",
              from_s, to_s, f.steps, f.step_rate_hz[0], f.step_rate_hz[1], f.busy, f.step_isr, f.twi_isr,
              f.controller, f.busy - f.step_isr - f.twi_isr - f.controller);
  std::printf("  CPU load at %.0f Hz: %.1f %%\n", f.rate_hz, f.load_pct());
  return f;
}

PilOptions loop_options(const RobotSpec& spec, double seconds, const std::vector<std::string>& extra) {
  std::string ns = spec.name;
  for (char& c : ns) c = c == '-' ? '_' : c;
  PilOptions o;
  o.seconds = seconds;
  o.uart = ground_station_traffic(o.seconds);
  o.profile_functions = {ns + "::step", "upright::fw::robot_step", "__vector_11", "__vector_12", "__vector_24"};
  o.profile_functions.insert(o.profile_functions.end(), extra.begin(), extra.end());
  return o;
}

// On the stand from 1.5 s (calibrated, armed, wheels at the step-rate limit) to 3 s.
LoopFigures measure_stand(const RobotSpec& spec, const std::string& elf, const std::vector<std::string>& extra) {
  PilOptions o = loop_options(spec, 3.0, extra);
  o.plant.mount = Mount::stand;
  PilBoard board(spec, elf, o);
  return measure_window(spec, board, 1.5, 3.0);
}

// Balancing on the floor: held at 10 degrees until the firmware arms, then
// released; measured from 1 s after the release (recovered, balancing with
// the rates changing every step) for 2 s.
LoopFigures measure_balancing(const RobotSpec& spec, const std::string& elf, const std::vector<std::string>& extra) {
  PilOptions o = loop_options(spec, 8.0, extra);
  o.initial_tilt_rad = radians_from_degrees(10);
  o.hand.hold = true;
  PilBoard board(spec, elf, o);
  while (board.record().released_at_s <= 0 && board.run_until(board.time_s() + 0.01)) {
  }
  const double released = board.record().released_at_s;
  if (released <= 0) throw std::runtime_error("bench/pil: the robot was never released");
  std::printf("  released at %.3f s\n", released);
  const LoopFigures f = measure_window(spec, board, released + 1.0, released + 3.0);
  if (board.record().fallen) throw std::runtime_error("bench/pil: the robot fell while balancing");
  return f;
}

}  // namespace

// Arguments: more firmware functions to time in the loop runs (demangled
// names without arguments, e.g. upright::fw::control_timer_sleep_while).
int main(int argc, char** argv) {
  const RobotSpec spec = load_spec(UPRIGHT_SEED_SPEC);
  const RobotSpec spec_1khz = load_spec(UPRIGHT_SEED_1KHZ_SPEC);
  std::string ns = spec.name;
  for (char& c : ns) c = c == '-' ? '_' : c;
  const std::vector<std::string> extra(argv + 1, argv + argc);

  std::printf("bench/pil (%s, ATmega328P at %.0f MHz, avr-g++ -Os; cycles exact from simavr)\n", spec.name.c_str(),
              spec.mcu.clock_hz / 1e6);
  std::printf("filter + controller alone, same inputs:\n");
  // The step, and inside it the arithmetic the error budgets ask for: the
  // gain products (their out-of-line routines) and the atan2.
  const std::vector<FunctionProfile> fixed_parts = profiles(
      spec, UPRIGHT_FIXED_BENCH_ELF,
      {ns + "::step", "upright_mul_hi", "upright_mul16_hi", ns + "::(anonymous namespace)::accel_tilt"});
  const FunctionProfile& fixed = fixed_parts.at(0);
  const FunctionProfile floating = profile(spec, UPRIGHT_FLOAT_BENCH_ELF, "float_step");
  print("generated fixed point", fixed);
  print("float with atan2f", floating);
  std::printf("  float / fixed (mean): %.2f  (goal: fixed <= 1000 cycles: %s; >= 10x fewer than float: %s)\n",
              floating.mean_cycles / fixed.mean_cycles, fixed.max_cycles <= 1000 ? "met" : "MISSED",
              floating.mean_cycles >= 10 * fixed.mean_cycles ? "met" : "MISSED");
  const double products = per_step(fixed_parts.at(1), fixed) + per_step(fixed_parts.at(2), fixed);
  const double atan = per_step(fixed_parts.at(3), fixed);
  std::printf("  inside the fixed-point step, per step: gain products %.1f cycles (mul_hi x %.1f, mul16_hi x %.1f), "
              "atan2 %.1f; together %.1f, the 10x goal's whole step %.1f\n",
              products, static_cast<double>(fixed_parts.at(1).calls) / fixed.calls,
              static_cast<double>(fixed_parts.at(2).calls) / fixed.calls, atan, products + atan,
              floating.mean_cycles / 10);

  std::printf("the firmware on the PIL board (stand, 3 s, ground-station traffic), as specified (%.0f Hz):\n",
              spec.mcu.control_rate_hz);
  const LoopFigures spec_rate = measure_stand(spec, UPRIGHT_SEED_FIRMWARE, extra);
  std::printf("the same firmware and design built at 1 kHz (spec copy with control_rate_hz 1000):\n");
  const LoopFigures khz = measure_stand(spec_1khz, UPRIGHT_SEED_1KHZ_FIRMWARE, extra);
  const double budget = spec.mcu.clock_hz / 1000 / 2;
  std::printf("  whole loop at 1 kHz: %.0f cycles per 1 ms step, %.1f %% CPU (goal < 50 %%, i.e. < %.0f cycles: %s); "
              "at %.0f Hz: %.1f %%\n",
              khz.busy, khz.load_pct(), budget, khz.busy < budget ? "met" : "MISSED", spec_rate.rate_hz,
              spec_rate.load_pct());
  // The generated controller has its own goal (<= 1,000 cycles, above); what
  // the rest of the loop leaves for it at 1 kHz, and the load once it meets it.
  const double rest = khz.busy - khz.controller;
  std::printf("  at 1 kHz without the generated controller: %.0f cycles; with it at its 1000-cycle goal: %.1f %% "
              "CPU (projection, not a measurement)\n",
              rest, 100 * (rest + 1000) / (spec.mcu.clock_hz / 1000));
  std::printf("  step interrupts at the spec's %.0f steps/s on both wheels: %.1f %% CPU (%.0f cycles each)\n",
              spec.actuator.stepper_driver.max_step_rate_hz,
              100 * 2 * spec.actuator.stepper_driver.max_step_rate_hz * khz.step_isr_each / spec.mcu.clock_hz,
              khz.step_isr_each);
  // The stand is the step interrupts' worst case, but its rates hardly
  // change; balancing changes them every step (the step-rate conversions).
  std::printf("the 1 kHz firmware balancing on the floor (held at 10 deg until it arms, released; ground-station "
              "traffic):\n");
  const LoopFigures balancing = measure_balancing(spec_1khz, UPRIGHT_SEED_1KHZ_FIRMWARE, extra);
  std::printf("  whole loop at 1 kHz, balancing: %.0f cycles per 1 ms step, %.1f %% CPU (goal < 50 %%: %s); "
              "without the generated controller: %.0f cycles\n",
              balancing.busy, balancing.load_pct(), balancing.busy < budget ? "met" : "MISSED",
              balancing.busy - balancing.controller);

  PilOptions plain;  // the PIL speed without the per-instruction profiler
  plain.seconds = 3.0;
  plain.plant.mount = Mount::stand;
  const PilRun timed = run_pil(spec, UPRIGHT_SEED_FIRMWARE, plain);
  std::printf("PIL speed: %.2f simulated s per wall s, %.2f per CPU s (goal >= 1: %s)\n", timed.speed_ratio,
              timed.simulated_s / timed.cpu_s, timed.speed_ratio >= 1 ? "met" : "MISSED");
  return 0;
}
