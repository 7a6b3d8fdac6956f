// Cycles per block of the generated controller: the seed robot's fixed-point
// bench program built with its blocks kept out of line
// (-fno-inline-functions-called-once -fno-inline-small-functions), each block
// timed exactly by simavr over the same inputs as bench_pil. The blocks'
// sum is a little above the inlined step (call and argument moves); it says
// where the cycles go, bench_pil says what the step costs.
//
// Arguments: ELF [function ...] (demangled names without arguments); without
// functions, the generated blocks of the seed robot.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "upright/pil_board.hpp"
#include "upright/spec_loader.hpp"

using namespace upright;

int main(int argc, char** argv) {
  const RobotSpec spec = load_spec(UPRIGHT_SEED_SPEC);
  const std::string elf = argc > 1 ? argv[1] : UPRIGHT_BLOCKS_BENCH_ELF;
  std::vector<std::string> functions(argv + std::min(argc, 2), argv + argc);
  if (functions.empty()) {
    const std::string ns = "seed_robot::";
    const std::string anon = ns + "blocks::";  // the anonymous namespace, named in the copy
    const std::string arith = "upright::fixed::(anonymous namespace)::";  // templates/static/fixed_arith.hpp
    functions = {ns + "step",          anon + "accel_tilt",           arith + "ratio_q31",
                 arith + "atan_excess", anon + "update_tilt_estimate", anon + "update_command",
                 anon + "speed_loop",  anon + "angle_loop",           anon + "motor_outputs"};
  }
  PilOptions o;
  o.seconds = 1.0;  // the program sleeps with interrupts off well before
  o.plant.mount = Mount::stand;
  o.profile_functions = functions;
  const PilRun run = run_pil(spec, elf, o);
  std::printf("cycles per call (out of line; callees included):\n");
  for (const FunctionProfile& p : run.profiles)
    std::printf("  %-52s calls %5llu  min %5llu  mean %7.1f  max %5llu  (%u bytes)\n", p.name.c_str(),
                (unsigned long long)p.calls, (unsigned long long)p.min_cycles, p.mean_cycles,
                (unsigned long long)p.max_cycles, p.size);
  return 0;
}
