#include "function_profiler.hpp"

#include <cxxabi.h>
#include <elf.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace upright::board {

namespace {

std::string demangled_name(const char* symbol) {
  int status = 0;
  char* text = abi::__cxa_demangle(symbol, nullptr, nullptr, &status);
  std::string name = status == 0 && text ? text : symbol;
  std::free(text);
  // The argument list starts at the first parenthesis that is not a namespace's.
  const std::string anonymous = "(anonymous namespace)";
  std::size_t paren = name.find('(');
  while (paren != std::string::npos && name.compare(paren, anonymous.size(), anonymous) == 0)
    paren = name.find('(', paren + anonymous.size());
  return paren == std::string::npos ? name : name.substr(0, paren);
}

template <typename T>
T read_at(const std::vector<char>& file, std::size_t offset) {
  if (offset + sizeof(T) > file.size()) throw std::runtime_error("PIL board: truncated ELF");
  T value;
  std::memcpy(&value, file.data() + offset, sizeof(T));
  return value;
}

}  // namespace

std::uint16_t stack_pointer(const avr_t* avr) {
  return static_cast<std::uint16_t>(avr->data[0x5D] | (avr->data[0x5E] << 8));
}

namespace {

std::vector<ElfFunction> read_elf_symbols(const std::string& elf_path, unsigned char type) {
  std::ifstream in(elf_path, std::ios::binary);
  if (!in) throw std::runtime_error("PIL board: cannot read '" + elf_path + "'");
  const std::vector<char> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto header = read_at<Elf32_Ehdr>(file, 0);
  if (std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0 || header.e_ident[EI_CLASS] != ELFCLASS32)
    throw std::runtime_error("PIL board: '" + elf_path + "' is not a 32-bit ELF");
  std::vector<ElfFunction> functions;
  for (unsigned i = 0; i < header.e_shnum; ++i) {
    const auto section = read_at<Elf32_Shdr>(file, header.e_shoff + i * header.e_shentsize);
    if (section.sh_type != SHT_SYMTAB) continue;
    const auto strings = read_at<Elf32_Shdr>(file, header.e_shoff + section.sh_link * header.e_shentsize);
    for (std::size_t at = 0; at + sizeof(Elf32_Sym) <= section.sh_size; at += sizeof(Elf32_Sym)) {
      const auto symbol = read_at<Elf32_Sym>(file, section.sh_offset + at);
      if (ELF32_ST_TYPE(symbol.st_info) != type || symbol.st_name >= strings.sh_size) continue;
      const char* name = file.data() + strings.sh_offset + symbol.st_name;
      functions.push_back({demangled_name(name), symbol.st_value, symbol.st_size});
    }
  }
  return functions;
}

}  // namespace

std::vector<ElfFunction> read_elf_functions(const std::string& elf_path) { return read_elf_symbols(elf_path, STT_FUNC); }
std::vector<ElfSymbol> read_elf_objects(const std::string& elf_path) { return read_elf_symbols(elf_path, STT_OBJECT); }

FunctionProfiler::FunctionProfiler(const std::string& elf_path, const std::vector<std::string>& names,
                                   std::vector<FunctionProfile>& profiles)
    : profiles_(profiles) {
  const std::vector<ElfFunction> functions = read_elf_functions(elf_path);
  for (const std::string& wanted : names) {
    const ElfFunction* found = nullptr;
    for (const ElfFunction& f : functions)
      if (f.name == wanted) found = &f;
    if (!found) throw std::invalid_argument("PIL board: no function '" + wanted + "' in " + elf_path);
    FunctionProfile p;
    p.name = wanted;
    p.address = found->address;
    p.size = found->size;
    profiles_.push_back(p);
  }
  open_.resize(profiles_.size());
}

void FunctionProfiler::after_instruction(const avr_t* avr) {
  for (std::size_t i = 0; i < open_.size(); ++i) {
    Open& o = open_[i];
    FunctionProfile& p = profiles_[i];
    if (!o.active) {
      if (avr->pc != p.address) continue;
      o.active = true;
      o.entry_cycle = avr->cycle;
      o.entry_sp = stack_pointer(avr);
    } else if (stack_pointer(avr) > o.entry_sp) {
      const std::uint64_t cycles = avr->cycle - o.entry_cycle;
      o.active = false;
      ++p.calls;
      p.min_cycles = p.calls == 1 ? cycles : std::min(p.min_cycles, cycles);
      p.max_cycles = std::max(p.max_cycles, cycles);
      o.sum += static_cast<double>(cycles);
      p.mean_cycles = o.sum / static_cast<double>(p.calls);
    }
  }
}

}  // namespace upright::board
