#include "upright/avr_budget.hpp"

#include <cxxabi.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

namespace upright::avr {

namespace {

struct Function {
  long address = -1;
  long frame = 0;
  std::set<std::string> callees;
  bool indirect = false;
  bool enables_interrupts = false;
};

std::string demangle(const std::string& name) {
  if (name.rfind("_Z", 0) != 0) return name;  // C and assembler names as they are
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> s(abi::__cxa_demangle(name.c_str(), nullptr, nullptr, &status), std::free);
  return status == 0 && s ? std::string(s.get()) : name;
}

// "<name+0x1c>" -> "name"
std::string target_symbol(const std::string& comment) {
  const size_t open = comment.find('<');
  const size_t close = comment.rfind('>');
  if (open == std::string::npos || close == std::string::npos || close <= open) return "";
  std::string s = comment.substr(open + 1, close - open - 1);
  const size_t plus = s.rfind('+');
  if (plus != std::string::npos && s.compare(plus, 3, "+0x") == 0) s.erase(plus);
  return s;
}

long number(const std::string& s) { return std::strtol(s.c_str(), nullptr, 0); }

std::map<std::string, Function> parse_functions(const std::string& disassembly) {
  std::map<std::string, Function> fns;
  static const std::regex header(R"(^[0-9a-f]+ <([^>]+)>:\s*$)");
  static const std::regex insn(R"(^\s*[0-9a-f]+:\s+(?:[0-9a-f]{2} )+\s*([a-z]+)\s*([^;]*)(;.*)?$)");
  std::istringstream in(disassembly);
  std::string line, current;
  bool frame_pointer = false, frame_done = false;
  long pending_subi = -1;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, header)) {
      current = m[1];
      if (fns[current].address < 0) fns[current].address = std::strtol(line.c_str(), nullptr, 16);
      frame_pointer = frame_done = false;
      pending_subi = -1;
      continue;
    }
    if (current.empty() || !std::regex_match(line, m, insn)) continue;
    if (fns[current].address < 0) continue;
    Function& f = fns[current];
    const std::string op = m[1];
    std::string args = m[2];
    args.erase(std::remove(args.begin(), args.end(), ' '), args.end());
    args.erase(std::remove(args.begin(), args.end(), '\t'), args.end());
    const std::string comment = m[3];
    if (op == "push") {
      f.frame += 1;
    } else if (op == "in" && args == "r28,0x3d") {
      frame_pointer = true;
    } else if (frame_pointer && !frame_done && op == "sbiw" && args.rfind("r28,", 0) == 0) {
      f.frame += number(args.substr(4));
      frame_done = true;
    } else if (frame_pointer && !frame_done && op == "subi" && args.rfind("r28,", 0) == 0) {
      pending_subi = number(args.substr(4));
    } else if (pending_subi >= 0 && op == "sbci" && args.rfind("r29,", 0) == 0) {
      const long n = pending_subi + 256 * number(args.substr(4));
      if (n < 0x8000) f.frame += n;  // a negative subtraction frees a frame
      pending_subi = -1;
      frame_done = true;
    } else if (op == "icall" || op == "eicall" || op == "ijmp" || op == "eijmp") {
      // The libgcc table jumps go to a case label of their caller's switch.
      if (current != "__tablejump2__" && current != "__tablejump__") f.indirect = true;
    } else if (op == "sei") {
      f.enables_interrupts = true;
    } else if (op == "call" || op == "rcall" || op == "jmp" || op == "rjmp") {
      if (op == "rcall" && args == ".+0") {
        f.frame += 2;  // reserves two bytes of frame
        continue;
      }
      // A jump inside the function is a branch; a call to itself is recursion.
      const std::string target = target_symbol(comment);
      const bool is_call = op == "call" || op == "rcall";
      if (!target.empty() && (target != current || is_call)) f.callees.insert(target);
    }
  }
  return fns;
}

// Functions whose code address the program takes (icall targets): the
// code-address relocations kept by -Wl,-q, either against a symbol or
// against the output section .text (which starts at 0) plus an addend. An
// address inside a function (a switch's jump table) is no call target.
std::set<std::string> address_taken(const std::string& relocations, const std::map<std::string, Function>& fns) {
  std::map<long, std::string> by_address;
  for (const auto& [name, f] : fns) {
    if (f.address >= 0 && !by_address.count(f.address)) by_address[f.address] = name;
  }
  std::set<std::string> taken;
  std::istringstream in(relocations);
  std::string line, section;
  static const std::regex section_header(R"(^Relocation section '([^']+)')");
  static const std::regex entry(R"(^[0-9a-f]+\s+[0-9a-f]+\s+(R_AVR_\w+)\s+[0-9a-f]+\s+(\S+)(?:\s*\+\s*([0-9a-f]+))?)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, section_header)) {
      section = m[1];
      continue;
    }
    if (section.find("debug") != std::string::npos || !std::regex_search(line, m, entry)) continue;
    const std::string type = m[1];
    if (type.find("_NEG") != std::string::npos) continue;
    if (type.find("_GS") == std::string::npos && type.find("_PM") == std::string::npos) continue;
    const std::string sym = m[2];
    const long addend = m[3].matched ? std::strtol(m[3].str().c_str(), nullptr, 16) : 0;
    if (sym == ".text") {
      auto it = by_address.find(addend);
      if (it != by_address.end()) taken.insert(it->second);
    } else if (addend == 0 && fns.count(sym)) {
      taken.insert(sym);
    }
  }
  return taken;
}

class DepthSolver {
 public:
  DepthSolver(const std::map<std::string, Function>& fns, const std::set<std::string>& taken)
      : fns_(fns), taken_(taken) {}

  // Deepest stack use of name and what it calls, not counting its own return address.
  long depth(const std::string& name, std::vector<std::string>& path) {
    auto memo = memo_.find(name);
    if (memo != memo_.end()) {
      path = paths_[name];
      return memo->second;
    }
    if (active_.count(name)) {
      bounded_ = false;
      problem_ = "recursion through " + demangle(name);
      return 0;
    }
    auto it = fns_.find(name);
    if (it == fns_.end()) {
      bounded_ = false;
      problem_ = "call to unknown code " + name;
      return 0;
    }
    active_.insert(name);
    std::set<std::string> callees = it->second.callees;
    if (it->second.indirect) callees.insert(taken_.begin(), taken_.end());
    long deepest = 0;
    std::vector<std::string> deepest_path;
    for (const std::string& c : callees) {
      std::vector<std::string> p;
      const long d = 2 + depth(c, p);
      if (d > deepest) {
        deepest = d;
        deepest_path = p;
      }
    }
    active_.erase(name);
    deepest_path.insert(deepest_path.begin(), demangle(name));
    memo_[name] = it->second.frame + deepest;
    paths_[name] = deepest_path;
    path = deepest_path;
    return memo_[name];
  }

  bool bounded() const { return bounded_; }
  const std::string& problem() const { return problem_; }

 private:
  const std::map<std::string, Function>& fns_;
  const std::set<std::string>& taken_;
  std::map<std::string, long> memo_;
  std::map<std::string, std::vector<std::string>> paths_;
  std::set<std::string> active_;
  bool bounded_ = true;
  std::string problem_;
};

}  // namespace

SectionSizes parse_size_sections(const std::string& out) {
  SectionSizes s;
  std::istringstream in(out);
  std::string name;
  long size = 0;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    if (!(l >> name >> size)) continue;
    if (name == ".text") s.text = size;
    if (name == ".data") s.data = size;
    if (name == ".bss") s.bss = size;
    if (name == ".noinit") s.noinit = size;
    if (name == ".eeprom") s.eeprom = size;
  }
  return s;
}

long ram_symbol_bytes(const std::string& out, const std::string& part) {
  constexpr unsigned long kRamBase = 0x800000, kEepromBase = 0x810000;
  long bytes = 0;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string address, size, type;
    if (!(l >> address >> size >> type)) continue;  // symbols without a size
    std::string name;
    std::getline(l, name);
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    const unsigned long at = std::stoul(address, nullptr, 16);
    if (name.find(part) != std::string::npos && at >= kRamBase && at < kEepromBase)
      bytes += std::stol(size, nullptr, 16);
  }
  return bytes;
}

StackReport analyse_stack(const std::string& disassembly, const std::string& relocations) {
  const std::map<std::string, Function> fns = parse_functions(disassembly);
  const std::set<std::string> taken = address_taken(relocations, fns);
  DepthSolver solver(fns, taken);
  StackReport r;
  if (!fns.count("main")) {
    r.bounded = false;
    r.problem = "no main in the disassembly";
    return r;
  }
  r.main_bytes = 2 + solver.depth("main", r.main_path);  // __init calls main
  static const std::regex vector_name(R"(__vector_\d+)");
  long nesting = 0;
  for (const auto& [name, f] : fns) {
    if (!std::regex_match(name, vector_name)) continue;
    std::vector<std::string> p;
    const long d = 2 + solver.depth(name, p);  // the interrupt pushes the return address
    if (f.enables_interrupts) nesting += d;
    if (d > r.interrupt_bytes) {
      r.interrupt_bytes = d;
      r.worst_interrupt = name;
    }
  }
  r.interrupt_bytes += nesting;
  r.worst_bytes = r.main_bytes + r.interrupt_bytes;
  r.bounded = solver.bounded();
  r.problem = solver.problem();
  return r;
}

}  // namespace upright::avr
