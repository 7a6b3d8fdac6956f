// The generated controller's calls in the running firmware, read from the
// AVR's registers and RAM as the calls happen: each reset's gyro bias (its
// second argument, r20..r23), each step's Inputs (where its third argument,
// r20:r21, points at the call) and Outputs (where the caller's return slot,
// the hidden first argument in r24:r25, points at the return: Outputs is
// larger than 8 bytes). The layouts are those of generated/<robot>/
// controller.hpp on the AVR, every field at 1-byte alignment;
// firmware/app/controller_port.cpp asserts the offsets read here.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <simavr/sim_avr.h>

#include "upright/controller_harness.hpp"

namespace upright::board {

class ControllerTracer {
 public:
  // Throws std::invalid_argument when the ELF has no <ns>::step or <ns>::reset.
  ControllerTracer(const std::string& elf_path, const std::string& controller_namespace, std::vector<TracedRun>& runs,
                   std::function<double()> now_s);
  void after_instruction(const avr_t* avr);

 private:
  std::vector<TracedRun>& runs_;
  std::function<double()> now_s_;
  std::uint32_t step_address_ = 0, reset_address_ = 0;
  bool in_step_ = false;
  std::uint16_t entry_sp_ = 0, return_slot_ = 0;
};

}  // namespace upright::board
