// Memory budgets of an AVR firmware ELF: flash, static RAM and EEPROM from
// its sections, and the worst stack depth from a static analysis of the
// machine code (call graph and frame sizes).
//
// Stack depth: for every function, the bytes its prologue takes (each
// `push`, each `rcall .+0` that reserves two bytes, and the frame made by
// `in r28,SPL ... sbiw/subi r28,N`), plus two bytes of return address per
// call. Calls are the `call`/`rcall` instructions and jumps into other
// functions (tail calls, counted as calls: an overestimate). An indirect
// call (`icall`) may reach any function whose address the program takes,
// which the linker's kept relocations (-Wl,-q) name: code-address
// relocations (R_AVR_*_GS, *_PM, R_AVR_16_PM) outside the vector table.
// The worst case is main's deepest path plus the deepest interrupt handler
// (handlers do not re-enable interrupts; one that contains `sei` is
// reported as nesting and added on top). Recursion makes the bound
// unknown, which fails the budget.
#pragma once

#include <string>
#include <vector>

namespace upright::avr {

struct SectionSizes {
  long text = 0, data = 0, bss = 0, noinit = 0, eeprom = 0;
  long flash() const { return text + data; }
  long static_ram() const { return data + bss + noinit; }
};

// From the output of `avr-size -A file.elf`.
SectionSizes parse_size_sections(const std::string& avr_size_output);

// The RAM bytes of the symbols whose demangled names contain `part` (lower
// case; the names compared in lower case), from
// the output of `avr-nm -S -C --defined-only file.elf` (RAM is at 0x800000
// in the ELF, EEPROM at 0x810000).
long ram_symbol_bytes(const std::string& avr_nm_output, const std::string& part);

struct StackReport {
  long main_bytes = 0;                // main's deepest path, with its return address
  std::vector<std::string> main_path; // demangled, outermost first
  long interrupt_bytes = 0;           // the deepest handler (or sum of nesting ones)
  std::string worst_interrupt;
  long worst_bytes = 0;               // main + interrupts
  bool bounded = true;
  std::string problem;                // recursion or an unresolved call
};

// disassembly: `avr-objdump -d file.elf`; relocations: `avr-readelf -rW file.elf`.
StackReport analyse_stack(const std::string& disassembly, const std::string& relocations);

}  // namespace upright::avr
