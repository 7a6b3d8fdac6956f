#include "upright/controller_harness.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "avr_machine.hpp"
#include "function_profiler.hpp"

namespace upright {

namespace {

constexpr std::uint8_t kReset = 1, kStep = 2;
// A request far beyond any controller step: the harness hung or crashed.
constexpr std::uint64_t kRequestLimitCycles = 2000000;
// AVR data addresses appear in the ELF offset by 0x800000.
constexpr std::uint32_t kDataSpace = 0x800000;

}  // namespace

class ControllerHarness::Impl {
 public:
  Impl(const std::string& elf_path, double clock_hz) : machine_(elf_path, clock_hz, 5.0) {
    request_ = data_address(elf_path, "upright_harness_request");
    result_ = data_address(elf_path, "upright_harness_result");
    const std::uint16_t ready = data_address(elf_path, "upright_harness_ready");
    avr_t* avr = machine_.avr();
    while (avr->data[ready] == 0) {
      if (!machine_.running() || avr->cycle > kRequestLimitCycles)
        throw std::runtime_error("controller harness: the AVR never reached main (" + machine_.state_name() + ")");
      avr_run(avr);
    }
  }

  void put(std::size_t at, std::uint32_t value, int bytes) {
    for (int i = 0; i < bytes; ++i) machine_.avr()->data[request_ + at + i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
  std::int32_t result(std::size_t at) const {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(machine_.data(static_cast<std::uint16_t>(result_ + at + i))) << (8 * i);
    return static_cast<std::int32_t>(v);
  }
  bool result_byte(std::size_t at) const { return machine_.data(static_cast<std::uint16_t>(result_ + at)) != 0; }

  // Writes the command byte last, then runs the AVR until it clears it.
  std::uint64_t run(std::uint8_t command) {
    avr_t* avr = machine_.avr();
    avr->data[request_] = command;
    const std::uint64_t start = avr->cycle;
    while (avr->data[request_] != 0) {
      if (!machine_.running() || avr->cycle - start > kRequestLimitCycles)
        throw std::runtime_error("controller harness: the AVR did not complete a request (" + machine_.state_name() + ")");
      avr_run(avr);
    }
    return avr->cycle - start;
  }

 private:
  static std::uint16_t data_address(const std::string& elf_path, const std::string& name) {
    for (const board::ElfSymbol& s : board::read_elf_objects(elf_path))
      if (s.name == name && s.address >= kDataSpace) return static_cast<std::uint16_t>(s.address - kDataSpace);
    throw std::runtime_error("controller harness: no '" + name + "' in " + elf_path);
  }

  board::AvrMachine machine_;
  std::uint16_t request_ = 0, result_ = 0;
};

ControllerHarness::ControllerHarness(const std::string& elf_path, double clock_hz)
    : impl_(std::make_unique<Impl>(elf_path, clock_hz)) {}
ControllerHarness::~ControllerHarness() = default;

void ControllerHarness::reset(std::int32_t gyro_bias_q8) {
  impl_->put(1, static_cast<std::uint32_t>(gyro_bias_q8), 4);
  last_cycles_ = impl_->run(kReset);
}

HarnessOutputs ControllerHarness::step(const HarnessInputs& in) {
  std::size_t at = 1;
  auto field = [&](std::uint32_t v, int bytes) {
    impl_->put(at, v, bytes);
    at += bytes;
  };
  field(static_cast<std::uint16_t>(in.accel_x), 2);
  field(static_cast<std::uint16_t>(in.accel_z), 2);
  field(static_cast<std::uint16_t>(in.gyro_y), 2);
  field(static_cast<std::uint32_t>(in.wheel_counts_left), 4);
  field(static_cast<std::uint32_t>(in.wheel_counts_right), 4);
  field(static_cast<std::uint16_t>(in.speed_command_mm_s), 2);
  field(static_cast<std::uint16_t>(in.turn_command_dps), 2);
  field(in.command_received ? 1 : 0, 1);
  last_cycles_ = impl_->run(kStep);
  HarnessOutputs out;
  out.left = impl_->result(0);
  out.right = impl_->result(4);
  out.tilt = impl_->result(8);
  out.tilt_setpoint = impl_->result(12);
  out.motors_enabled = impl_->result_byte(16);
  return out;
}

namespace {

std::string outputs_text(const HarnessOutputs& o) {
  std::ostringstream s;
  s << "left " << o.left << " right " << o.right << " tilt " << o.tilt << " tilt_setpoint " << o.tilt_setpoint
    << " enabled " << o.motors_enabled;
  return s.str();
}

}  // namespace

HarnessComparison compare_on_avr(ControllerHarness& avr, const HostController& host,
                                 const std::vector<HarnessRun>& runs, std::size_t keep_mismatches) {
  HarnessComparison c;
  double cycle_sum = 0;
  for (const HarnessRun& run : runs) {
    avr.reset(run.gyro_bias_q8);
    host.reset(run.gyro_bias_q8);
    for (std::size_t k = 0; k < run.steps.size(); ++k, ++c.samples) {
      const HarnessOutputs on_avr = avr.step(run.steps[k]);
      const HarnessOutputs on_host = host.step(run.steps[k]);
      cycle_sum += static_cast<double>(avr.last_request_cycles());
      c.max_request_cycles = std::max(c.max_request_cycles, avr.last_request_cycles());
      if (on_avr == on_host) continue;
      ++c.mismatched;
      if (c.first.size() < keep_mismatches) c.first.push_back({c.samples, run.kind, k, on_avr, on_host});
    }
  }
  c.mean_request_cycles = c.samples ? cycle_sum / static_cast<double>(c.samples) : 0;
  return c;
}

std::string HarnessComparison::text() const {
  std::ostringstream s;
  s << "PIL: " << samples << " samples on the AVR against the host build: " << mismatched << " mismatched"
    << (bit_exact() ? " (bit-exact)" : "") << "; a step request takes " << static_cast<long>(mean_request_cycles + 0.5)
    << " cycles mean, " << max_request_cycles << " max\n";
  for (const HarnessMismatch& m : first)
    s << "  sample " << m.sample << " (" << m.kind << " step " << m.step << "): AVR " << outputs_text(m.avr)
      << " | host " << outputs_text(m.host) << "\n";
  return s.str();
}

}  // namespace upright
