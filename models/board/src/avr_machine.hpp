// simavr's ATmega328P with a firmware loaded, unpaced (no wall-clock
// sleeping), and the few operations the virtual parts need.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <simavr/sim_avr.h>
#include <simavr/sim_irq.h>
#include <simavr/sim_cycle_timers.h>

#include "upright/board_pins.hpp"

namespace upright::board {

class AvrMachine {
 public:
  // Throws std::runtime_error when the ELF cannot be read.
  // A non-empty `eeprom_image` replaces the ELF's .eeprom section: the EEPROM
  // a power cycle keeps.
  AvrMachine(const std::string& elf_path, double clock_hz, double analog_reference_V,
             const std::vector<std::uint8_t>& eeprom_image = {});
  ~AvrMachine();
  AvrMachine(const AvrMachine&) = delete;
  AvrMachine& operator=(const AvrMachine&) = delete;

  avr_t* avr() { return avr_; }
  std::uint64_t cycle() const { return avr_->cycle; }
  double clock_hz() const { return clock_hz_; }
  double seconds(std::uint64_t cycles) const { return static_cast<double>(cycles) / clock_hz_; }

  // Runs instructions until the cycle count reaches `target`; false when the
  // core has stopped (crashed, or slept with interrupts off).
  bool run_to(std::uint64_t target);
  bool running() const;
  std::string state_name() const;

  // The IRQ of a port pin (fires on change, with avr->cycle as the time).
  avr_irq_t* pin_irq(const AvrPin& pin);
  void on_pin(const AvrPin& pin, avr_irq_notify_t notify, void* param);
  // Drives an input pin from outside, as a part on the board would: the
  // level survives the firmware's writes to that port (pull-up or not).
  void drive_pin(const AvrPin& pin, int level);
  // Calls `timer` at absolute cycle `when` (or now, if that has passed).
  void at_cycle(std::uint64_t when, avr_cycle_timer_t timer, void* param);
  std::uint8_t data(std::uint16_t address) const { return avr_->data[address]; }
  // The whole EEPROM as it is now (1,024 bytes on the ATmega328P).
  std::vector<std::uint8_t> eeprom() const;
  // Replaces the whole EEPROM (its size exactly).
  void set_eeprom(const std::vector<std::uint8_t>& image);
  // Cycles the core spent asleep so far (SLEEP until an interrupt): the
  // time the firmware left free; the rest is its CPU load.
  std::uint64_t sleep_cycles() const { return sleep_cycles_; }
  // The instruction word at byte address `pc` of flash.
  std::uint16_t opcode_at(std::uint32_t pc) const {
    return pc + 1 <= avr_->flashend ? static_cast<std::uint16_t>(avr_->flash[pc] | (avr_->flash[pc + 1] << 8)) : 0;
  }
  // Called after every instruction run_to executes (nullptr: none).
  void set_instruction_hook(void (*hook)(const avr_t*, void*), void* param) {
    hook_ = hook;
    hook_param_ = param;
  }

 private:
  void no_level_poll();

  avr_t* avr_ = nullptr;
  double clock_hz_ = 0;
  void (*hook_)(const avr_t*, void*) = nullptr;
  void* hook_param_ = nullptr;
  std::uint64_t sleep_cycles_ = 0;
  std::map<char, std::pair<std::uint8_t, std::uint8_t>> external_;  // port -> (mask, value)
};

}  // namespace upright::board
