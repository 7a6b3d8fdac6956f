// A simulated Arduino for the flash test: simavr's ATmega328P at 16 MHz
// running a bootloader HEX (Debian's ATmegaBOOT_168_atmega328.hex) from the
// boot section, its UART0 on a pseudo-terminal. Prints "pty <path>" on
// stdout once the terminal is open, then runs until killed or until the
// simulated time given as the second argument (seconds) has passed.
// The chip is held to real time, as a real one runs: simavr free-running
// would time the bootloader's waits for avrdude (about a second between
// bytes) in a fraction of that on the wall clock, so a moment's delay in
// avrdude on a loaded machine would let the bootloader give up.
//
//   sim_bootloader BOOTLOADER.hex [SECONDS]
//
// The simulator runs as its own process because uart_pty_stop() hangs in
// simavr 1.6: the test kills it instead.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>

extern "C" {
#include <simavr/sim_avr.h>
}
// The parts header has no extern "C" of its own.
extern "C" {
#include <simavr/parts/uart_pty.h>
}

namespace {

// Intel HEX into flash (record types 00 data, 01 end, 02/04 address bases;
// 03/05 start addresses ignored). simavr 1.6's reader refuses type 03, which
// the ATmegaBOOT file has. Returns the lowest address written, or -1.
long load_hex(const char* path, uint8_t* flash, uint32_t flash_size) {
  std::ifstream in(path);
  std::string line;
  uint32_t base = 0;
  long lowest = -1;
  while (std::getline(in, line)) {
    if (line.size() < 11 || line[0] != ':') continue;
    auto byte = [&](size_t i) { return static_cast<uint32_t>(std::stoul(line.substr(1 + 2 * i, 2), nullptr, 16)); };
    const uint32_t count = byte(0), offset = (byte(1) << 8) | byte(2), type = byte(3);
    uint8_t sum = 0;
    for (size_t i = 0; i < count + 5; ++i) sum = static_cast<uint8_t>(sum + byte(i));
    if (sum != 0) return -1;
    if (type == 0) {
      const uint32_t at = base + offset;
      if (at + count > flash_size) return -1;
      for (uint32_t i = 0; i < count; ++i) flash[at + i] = static_cast<uint8_t>(byte(4 + i));
      if (lowest < 0 || at < static_cast<uint32_t>(lowest)) lowest = at;
    } else if (type == 1) {
      break;
    } else if (type == 2) {
      base = ((byte(4) << 8) | byte(5)) << 4;
    } else if (type == 4) {
      base = ((byte(4) << 8) | byte(5)) << 16;
    }
  }
  return lowest;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s BOOTLOADER.hex [SECONDS]\n", argv[0]);
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 120.0;
  avr_t* avr = avr_make_mcu_by_name("atmega328p");
  if (!avr) return 2;
  avr_init(avr);
  avr->frequency = 16000000;
  // The bootloader sits at 0x7800 (the 2 KB boot section), where BOOTRST
  // points the reset vector.
  const long lowest = load_hex(argv[1], avr->flash, avr->flashend + 1);
  if (lowest < 0) {
    std::fprintf(stderr, "cannot load %s into flash\n", argv[1]);
    return 2;
  }
  avr->pc = lowest;
  avr->reset_pc = lowest;
  avr->codeend = avr->flashend;

  static uart_pty_t pty;
  uart_pty_init(avr, &pty);
  uart_pty_connect(&pty, '0');
  std::printf("pty %s\n", pty.port[0].slavename);
  std::fflush(stdout);

  const avr_cycle_count_t end = static_cast<avr_cycle_count_t>(seconds * avr->frequency);
  const auto started = std::chrono::steady_clock::now();
  const avr_cycle_count_t pace_every = avr->frequency / 1000;  // check the clock each simulated ms
  avr_cycle_count_t next_pace = pace_every;
  while (avr->cycle < end) {
    const int state = avr_run(avr);
    if (state == cpu_Done || state == cpu_Crashed) break;
    if (avr->cycle < next_pace) continue;
    next_pace = avr->cycle + pace_every;
    const auto simulated = std::chrono::duration<double>(static_cast<double>(avr->cycle) / avr->frequency);
    const auto ahead = simulated - (std::chrono::steady_clock::now() - started);
    if (ahead.count() > 0) std::this_thread::sleep_for(ahead);
  }
  std::fflush(stdout);
  std::_Exit(0);  // no uart_pty_stop(): it hangs in simavr 1.6
}
