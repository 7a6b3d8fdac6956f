// Exact cycle figures from simavr for the seed robot: the generated
// fixed-point controller beside the same blocks in float on the AVR (same
// inputs), and the real firmware's whole loop, CPU load and step interrupt
// on the PIL board, with the PIL speed. Prints the goals beside them.
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>

#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

using namespace upright;

namespace {

FunctionProfile profile(const RobotSpec& spec, const std::string& elf, const std::string& function) {
  PilOptions o;
  o.seconds = 1.0;  // the program ends (sleeps with interrupts off) well before
  o.plant.mount = Mount::stand;
  o.profile_functions = {function};
  const PilRun run = run_pil(spec, elf, o);
  return run.profiles.at(0);
}

void print(const char* what, const FunctionProfile& p) {
  std::printf("  %-34s calls %6llu  min %6llu  mean %8.1f  max %6llu cycles\n", what, (unsigned long long)p.calls,
              (unsigned long long)p.min_cycles, p.mean_cycles, (unsigned long long)p.max_cycles);
}

}  // namespace

// Arguments: more firmware functions to time in the loop run (demangled
// names without arguments, e.g. upright::fw::control_timer_sleep_until).
int main(int argc, char** argv) {
  const RobotSpec spec = load_spec(UPRIGHT_SEED_SPEC);
  std::string ns = spec.name;
  for (char& c : ns) c = c == '-' ? '_' : c;
  const double period = spec.mcu.clock_hz / spec.mcu.control_rate_hz;

  std::printf("bench/pil (%s, ATmega328P at %.0f MHz, avr-g++ -Os; cycles exact from simavr)\n", spec.name.c_str(),
              spec.mcu.clock_hz / 1e6);
  std::printf("filter + controller alone, same inputs:\n");
  const FunctionProfile fixed = profile(spec, UPRIGHT_FIXED_BENCH_ELF, ns + "::step");
  const FunctionProfile floating = profile(spec, UPRIGHT_FLOAT_BENCH_ELF, "float_step");
  print("generated fixed point", fixed);
  print("float with atan2f", floating);
  std::printf("  float / fixed (mean): %.2f  (goal: fixed <= 1000 cycles: %s; >= 10x fewer than float: %s)\n",
              floating.mean_cycles / fixed.mean_cycles, fixed.max_cycles <= 1000 ? "met" : "MISSED",
              floating.mean_cycles >= 10 * fixed.mean_cycles ? "met" : "MISSED");

  std::printf("the firmware on the PIL board (stand, 3 s):\n");
  PilOptions o;
  o.seconds = 3.0;
  o.plant.mount = Mount::stand;
  o.profile_functions = {ns + "::step", "upright::fw::robot_step", "__vector_11", "__vector_12"};
  for (int i = 1; i < argc; ++i) o.profile_functions.push_back(argv[i]);
  const PilRun run = run_pil(spec, UPRIGHT_SEED_FIRMWARE, o);
  for (std::size_t i = 4; i < run.profiles.size(); ++i) print(run.profiles[i].name.c_str(), run.profiles[i]);
  print("generated controller in the loop", run.profiles[0]);
  print("whole control step (robot_step)", run.profiles[1]);
  print("left step-pulse interrupt", run.profiles[2]);
  print("right step-pulse interrupt", run.profiles[3]);
  const DebugPinStats& d = run.counters.debug_pin;
  std::printf("  debug pin (D7) high: mean %.0f max %llu cycles over %llu steps\n", d.mean_high_cycles,
              (unsigned long long)d.max_high_cycles, (unsigned long long)d.pulses);
  std::printf("  (robot_step runs from the tick to its end, its sleep while the sensor's burst crosses the bus "
              "included)\n");

  // The CPU's busy time from the core's own sleep: the step and every
  // interrupt (TWI bytes, UART, timers, step pulses), after boot and
  // calibration. simavr's TWI takes 9 us per byte whatever the bit rate (at
  // 400 kHz a byte takes 22.5 us): the burst's length is not realistic, but
  // the CPU cycles spent on it are, as the bytes are moved by interrupt.
  PilBoard board(spec, UPRIGHT_SEED_FIRMWARE, [] {
    PilOptions b;
    b.plant.mount = Mount::stand;
    return b;
  }());
  board.run_until(1.5);
  const std::uint64_t c0 = board.cycle(), s0 = board.sleep_cycles(), p0 = board.record().counters.debug_pin.pulses;
  board.run_until(3.0);
  const double steps = static_cast<double>(board.record().counters.debug_pin.pulses - p0);
  const double busy = static_cast<double>((board.cycle() - c0) - (board.sleep_cycles() - s0)) / steps;
  const double isr_per_step = (run.profiles[2].mean_cycles * run.profiles[2].calls +
                               run.profiles[3].mean_cycles * run.profiles[3].calls) /
                              static_cast<double>(run.profiles[1].calls);
  std::printf("  CPU busy per control step (1.5..3 s, everything but sleep): %.0f cycles; load at %.0f Hz %.1f %%\n",
              busy, spec.mcu.control_rate_hz, 100 * busy / period);
  std::printf("  whole loop at 1 kHz: %.1f %% CPU (goal < 50 %%, i.e. < %.0f cycles per step: %s); step-pulse "
              "interrupts in this run %.0f cycles per step\n",
              100 * busy / (spec.mcu.clock_hz / 1000), spec.mcu.clock_hz / 1000 / 2,
              busy < spec.mcu.clock_hz / 1000 / 2 ? "met" : "MISSED", isr_per_step);
  std::printf("  step interrupts at the spec's %.0f steps/s on both wheels: %.1f %%\n",
              spec.actuator.stepper_driver.max_step_rate_hz,
              100 * 2 * spec.actuator.stepper_driver.max_step_rate_hz * run.profiles[2].max_cycles / spec.mcu.clock_hz);

  PilOptions plain;  // the PIL speed without the per-instruction profiler
  plain.seconds = 3.0;
  plain.plant.mount = Mount::stand;
  const PilRun timed = run_pil(spec, UPRIGHT_SEED_FIRMWARE, plain);
  std::printf("PIL speed: %.2f simulated s per wall s, %.2f per CPU s (goal >= 1: %s)\n", timed.speed_ratio,
              timed.simulated_s / timed.cpu_s, timed.speed_ratio >= 1 ? "met" : "MISSED");
  return 0;
}
