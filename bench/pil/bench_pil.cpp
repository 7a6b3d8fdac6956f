// Exact cycle figures from simavr for the seed robot: the generated
// fixed-point controller beside the same blocks in float on the AVR (same
// inputs), and the real firmware's whole loop, CPU load and step interrupt
// on the PIL board, with the PIL speed. Prints the goals beside them.
#include <fmt/format.h>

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

int main() {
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
  const PilRun run = run_pil(spec, UPRIGHT_SEED_FIRMWARE, o);
  print("generated controller in the loop", run.profiles[0]);
  print("whole control step (robot_step)", run.profiles[1]);
  print("left step-pulse interrupt", run.profiles[2]);
  print("right step-pulse interrupt", run.profiles[3]);
  const DebugPinStats& d = run.counters.debug_pin;
  std::printf("  debug pin (D7) high: mean %.0f max %llu cycles over %llu steps\n", d.mean_high_cycles,
              (unsigned long long)d.max_high_cycles, (unsigned long long)d.pulses);
  const double isr_share = (run.profiles[2].mean_cycles * run.profiles[2].calls +
                            run.profiles[3].mean_cycles * run.profiles[3].calls) /
                           static_cast<double>(run.counters.cycles);
  std::printf("  CPU load at %.0f Hz: loop %.1f %% mean, %.1f %% worst; step interrupts %.2f %% at this run's rates\n",
              spec.mcu.control_rate_hz, 100 * run.profiles[1].mean_cycles / period,
              100.0 * run.profiles[1].max_cycles / period, 100 * isr_share);
  std::printf("  at 1 kHz the same loop would be %.1f %% (goal < 50 %%: %s); step interrupts at the spec's "
              "%.0f steps/s on both wheels: %.1f %%\n",
              100 * run.profiles[1].mean_cycles / (spec.mcu.clock_hz / 1000),
              run.profiles[1].max_cycles < spec.mcu.clock_hz / 1000 / 2 ? "met" : "MISSED",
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
