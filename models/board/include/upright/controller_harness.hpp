// The generated controller on simavr's ATmega328P, one step per request:
// the host side of firmware/pil_harness/controller_harness.cpp. Requests go
// through a mailbox in the AVR's RAM that simavr exposes (no TWI, no UART),
// so the check is of the arithmetic alone. The integers are the generated
// code's raw formats (generated/<robot>/controller.hpp).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace upright {

struct HarnessInputs {
  std::int16_t accel_x = 0, accel_z = 0, gyro_y = 0;
  std::int32_t wheel_counts_left = 0, wheel_counts_right = 0;
  std::int16_t speed_command_mm_s = 0, turn_command_dps = 0;
  bool command_received = false;
};

struct HarnessOutputs {
  std::int32_t left = 0, right = 0;   // step rate (stepper) or duty (dc_motor), raw
  std::int32_t tilt = 0, tilt_setpoint = 0;
  bool motors_enabled = false;
  bool operator==(const HarnessOutputs& o) const {
    return left == o.left && right == o.right && tilt == o.tilt && tilt_setpoint == o.tilt_setpoint &&
           motors_enabled == o.motors_enabled;
  }
  bool operator!=(const HarnessOutputs& o) const { return !(*this == o); }
};

// The generated controller's calls in a PIL run of the whole firmware
// (PilOptions::trace_controller_namespace): from one reset, its gyro bias
// and every step's inputs and outputs as the firmware passed and got them.
struct TracedRun {
  std::int32_t gyro_bias_q8 = 0;
  std::vector<double> time_s;          // AVR time at each step's return
  std::vector<HarnessInputs> inputs;
  std::vector<HarnessOutputs> outputs;
};

class ControllerHarness {
 public:
  // Throws std::runtime_error when the ELF has no mailbox or cannot be loaded.
  ControllerHarness(const std::string& elf_path, double clock_hz);
  ~ControllerHarness();
  ControllerHarness(const ControllerHarness&) = delete;
  ControllerHarness& operator=(const ControllerHarness&) = delete;

  void reset(std::int32_t gyro_bias_q8);
  HarnessOutputs step(const HarnessInputs& in);
  // Cycles of the last request, from the command write to its completion
  // (the mailbox copy and the harness's polling loop included).
  std::uint64_t last_request_cycles() const { return last_cycles_; }

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t last_cycles_ = 0;
};

// ------------------------------------------------ the bit-exact comparison

struct HarnessRun {        // one run from reset, as the SIL vectors come
  std::string kind;        // "balancing", "full_scale_random", "extremes", "recorded", ...
  std::int32_t gyro_bias_q8 = 0;
  std::vector<HarnessInputs> steps;
};

// The same generated code built for the host.
struct HostController {
  std::function<void(std::int32_t gyro_bias_q8)> reset;
  std::function<HarnessOutputs(const HarnessInputs&)> step;
};

struct HarnessMismatch {
  std::size_t sample = 0;  // index over all samples compared, runs in order
  std::string kind;        // of its run
  std::size_t step = 0;    // within its run
  HarnessOutputs avr, host;
};

struct HarnessComparison {
  std::size_t samples = 0;
  std::size_t mismatched = 0;
  std::vector<HarnessMismatch> first;  // the first few, with their indices
  double mean_request_cycles = 0;      // a step request on the AVR (mailbox copies included)
  std::uint64_t max_request_cycles = 0;
  bool bit_exact() const { return samples > 0 && mismatched == 0; }
  std::string text() const;
};

// Runs every request on the AVR and on the host; every output compared.
HarnessComparison compare_on_avr(ControllerHarness& avr, const HostController& host,
                                 const std::vector<HarnessRun>& runs, std::size_t keep_mismatches = 10);

}  // namespace upright
