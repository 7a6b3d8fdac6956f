// Exact cycle counts of named firmware functions, from simavr's own clock:
// a call starts at the function's first instruction and ends when the stack
// pointer rises above its value there (the RET or RETI popped the return
// address). Callees and interrupts taken meanwhile are included, as they
// are in the time the step really takes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <simavr/sim_avr.h>

#include "upright/pil_board.hpp"

namespace upright::board {

struct ElfFunction {
  std::string name;       // demangled, without the argument list
  std::uint32_t address = 0;  // byte address in flash
  std::uint32_t size = 0;
};

// SP lives at I/O 0x3D/0x3E, data addresses 0x5D/0x5E.
std::uint16_t stack_pointer(const avr_t* avr);

// The FUNC symbols of an AVR ELF; throws std::runtime_error when unreadable.
std::vector<ElfFunction> read_elf_functions(const std::string& elf_path);

// Its OBJECT symbols (variables: addresses in data space, 0x800000 + RAM address).
using ElfSymbol = ElfFunction;
std::vector<ElfSymbol> read_elf_objects(const std::string& elf_path);

class FunctionProfiler {
 public:
  // Throws std::invalid_argument when a name is not a function of the ELF.
  FunctionProfiler(const std::string& elf_path, const std::vector<std::string>& names,
                   std::vector<FunctionProfile>& profiles);
  void after_instruction(const avr_t* avr);

 private:
  struct Open {
    bool active = false;
    std::uint64_t entry_cycle = 0;
    std::uint16_t entry_sp = 0;
    double sum = 0;
  };
  std::vector<FunctionProfile>& profiles_;
  std::vector<Open> open_;
};

}  // namespace upright::board
