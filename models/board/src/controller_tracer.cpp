#include "controller_tracer.hpp"

#include <stdexcept>

#include "function_profiler.hpp"

namespace upright::board {

namespace {

std::uint16_t register_pair(const avr_t* avr, int low) {
  return static_cast<std::uint16_t>(avr->data[low] | (avr->data[low + 1] << 8));
}

template <typename T>
T little_endian(const avr_t* avr, std::uint16_t address) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint32_t>(avr->data[address + i]) << (8 * i);
  return static_cast<T>(v);
}

// generated/<robot>/controller.hpp's Inputs on the AVR.
HarnessInputs read_inputs(const avr_t* avr, std::uint16_t at) {
  HarnessInputs in;
  in.accel_x = little_endian<std::int16_t>(avr, at + 0);
  in.accel_z = little_endian<std::int16_t>(avr, at + 2);
  in.gyro_y = little_endian<std::int16_t>(avr, at + 4);
  in.wheel_counts_left = little_endian<std::int32_t>(avr, at + 6);
  in.wheel_counts_right = little_endian<std::int32_t>(avr, at + 10);
  in.speed_command_mm_s = little_endian<std::int16_t>(avr, at + 14);
  in.turn_command_dps = little_endian<std::int16_t>(avr, at + 16);
  in.command_received = avr->data[at + 18] != 0;
  return in;
}

// Its Outputs: the two motor commands, the tilt, the tilt set-point, the
// motors' enable.
HarnessOutputs read_outputs(const avr_t* avr, std::uint16_t at) {
  HarnessOutputs out;
  out.left = little_endian<std::int32_t>(avr, at + 0);
  out.right = little_endian<std::int32_t>(avr, at + 4);
  out.tilt = little_endian<std::int32_t>(avr, at + 8);
  out.tilt_setpoint = little_endian<std::int32_t>(avr, at + 12);
  out.motors_enabled = avr->data[at + 16] != 0;
  return out;
}

std::uint32_t address_of(const std::vector<ElfFunction>& functions, const std::string& name, const std::string& elf) {
  for (const ElfFunction& f : functions)
    if (f.name == name) return f.address;
  throw std::invalid_argument("PIL board: no function '" + name + "' in " + elf);
}

}  // namespace

ControllerTracer::ControllerTracer(const std::string& elf_path, const std::string& controller_namespace,
                                   std::vector<TracedRun>& runs, std::function<double()> now_s)
    : runs_(runs), now_s_(std::move(now_s)) {
  const std::vector<ElfFunction> functions = read_elf_functions(elf_path);
  step_address_ = address_of(functions, controller_namespace + "::step", elf_path);
  reset_address_ = address_of(functions, controller_namespace + "::reset", elf_path);
}

void ControllerTracer::after_instruction(const avr_t* avr) {
  if (in_step_) {
    if (stack_pointer(avr) <= entry_sp_) return;
    in_step_ = false;
    if (runs_.empty()) return;  // a step before any reset: nothing to replay it from
    runs_.back().time_s.push_back(now_s_());
    runs_.back().outputs.push_back(read_outputs(avr, return_slot_));
    return;
  }
  if (avr->pc == reset_address_) {
    TracedRun run;
    run.gyro_bias_q8 = static_cast<std::int32_t>(register_pair(avr, 20) | (static_cast<std::uint32_t>(register_pair(avr, 22)) << 16));
    runs_.push_back(run);
  } else if (avr->pc == step_address_) {
    in_step_ = true;
    entry_sp_ = stack_pointer(avr);
    return_slot_ = register_pair(avr, 24);
    if (!runs_.empty()) runs_.back().inputs.push_back(read_inputs(avr, register_pair(avr, 20)));
  }
}

}  // namespace upright::board
