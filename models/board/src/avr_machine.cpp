#include "avr_machine.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <simavr/avr_eeprom.h>
#include <simavr/avr_extint.h>
#include <simavr/avr_ioport.h>
#include <simavr/sim_elf.h>

namespace upright::board {

namespace {

// simavr paces itself to the wall clock through avr->sleep; PIL runs as fast
// as it can, the AVR's cycle count being the only clock.
void no_sleep(avr_t*, avr_cycle_count_t) {}

constexpr std::uint16_t kSleepOpcode = 0x9588;

avr_cycle_count_t noop_timer(avr_t*, avr_cycle_count_t, void*) { return 0; }

// simavr's logger prints everything logged without a core (the ELF loader's
// "Loaded ..." lines); keep errors only, and a core's own level otherwise.
void quiet_logger(avr_t* avr, const int level, const char* format, va_list arguments) {
  const int shown = avr ? static_cast<int>(avr->log) : static_cast<int>(LOG_ERROR);
  if (level > shown) return;
  std::vfprintf(stderr, format, arguments);
}

}  // namespace

AvrMachine::AvrMachine(const std::string& elf_path, double clock_hz, double analog_reference_V,
                       const std::vector<std::uint8_t>& eeprom_image)
    : clock_hz_(clock_hz) {
  avr_global_logger_set(quiet_logger);
  elf_firmware_t firmware{};
  if (elf_read_firmware(elf_path.c_str(), &firmware) != 0)
    throw std::runtime_error("PIL board: cannot read firmware ELF '" + elf_path + "'");
  avr_ = avr_make_mcu_by_name("atmega328p");
  if (!avr_) throw std::runtime_error("PIL board: simavr has no atmega328p core");
  avr_init(avr_);
  avr_->log = LOG_NONE;  // quiet while loading ("Loaded ... .text")
  avr_load_firmware(avr_, &firmware);
  avr_->log = LOG_ERROR;
  std::free(firmware.flash);
  std::free(firmware.eeprom);
  if (!eeprom_image.empty()) set_eeprom(eeprom_image);
  // The ELF may carry its own clock (simavr's .mmcu section); the spec rules.
  avr_->frequency = static_cast<std::uint32_t>(clock_hz);
  const auto millivolts = static_cast<std::uint32_t>(analog_reference_V * 1000.0 + 0.5);
  avr_->vcc = avr_->avcc = avr_->aref = millivolts;
  avr_->sleep = no_sleep;
}

void AvrMachine::set_eeprom(const std::vector<std::uint8_t>& image) {
  const std::size_t size = avr_->e2end + 1u;
  if (image.size() != size)
    throw std::runtime_error("PIL board: an EEPROM image of " + std::to_string(image.size()) +
                             " bytes for the ATmega328P's " + std::to_string(size));
  std::vector<std::uint8_t> bytes = image;
  avr_eeprom_desc_t desc{bytes.data(), 0, static_cast<std::uint32_t>(size)};
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &desc);
}

std::vector<std::uint8_t> AvrMachine::eeprom() const {
  std::vector<std::uint8_t> bytes(avr_->e2end + 1u);
  avr_eeprom_desc_t desc{bytes.data(), 0, static_cast<std::uint32_t>(bytes.size())};
  avr_ioctl(avr_, AVR_IOCTL_EEPROM_GET, &desc);
  return bytes;
}

AvrMachine::~AvrMachine() {
  if (avr_) {
    avr_terminate(avr_);
    std::free(avr_);
  }
}

bool AvrMachine::running() const {
  return avr_->state != cpu_Done && avr_->state != cpu_Crashed && avr_->state != cpu_Stopped;
}

std::string AvrMachine::state_name() const {
  switch (avr_->state) {
    case cpu_Done: return "avr done (slept with interrupts off)";
    case cpu_Crashed: return "avr crashed";
    case cpu_Stopped: return "avr stopped";
    default: return "running";
  }
}

// simavr 1.6 polls INT0 and INT1 (PD2, PD3: a STEP and a DIR line, or the
// encoders' A channels) on every cycle while the pin is low and its sense
// control is the reset value (low level), whether or not EIMSK enables the
// interrupt: a callback per instruction, about a third of PIL's wall time.
// The firmware never enables INT0/INT1, so with the poll off the core sees
// the same flags (one raise per falling edge). A watchdog reset turns the
// poll back on, hence here and not once after avr_init.
void AvrMachine::no_level_poll() {
  for (std::uint8_t extint = 0; extint < 2; ++extint) avr_extint_set_strict_lvl_trig(avr_, extint, 0);
}

bool AvrMachine::run_to(std::uint64_t target) {
  if (avr_->cycle >= target) return running();
  no_level_poll();
  // A sleeping core jumps to its next timer; this one bounds the jump.
  avr_cycle_timer_register(avr_, target - avr_->cycle, noop_timer, this);
  while (avr_->cycle < target && running()) {
    // simavr adds a nap to the cycle count in the call that executes SLEEP
    // (up to the next timer event, where an interrupt usually wakes the core
    // in the same call), and in the following calls while it stays asleep.
    const bool napping = avr_->state == cpu_Sleeping || opcode_at(avr_->pc) == kSleepOpcode;
    const std::uint64_t before = avr_->cycle;
    avr_run(avr_);
    if (napping) sleep_cycles_ += avr_->cycle - before;
    if (hook_) hook_(avr_, hook_param_);
  }
  return running();
}

avr_irq_t* AvrMachine::pin_irq(const AvrPin& pin) {
  if (!pin.connected() || pin.bit < 0 || pin.bit > 7)
    throw std::invalid_argument("PIL board: pin not connected");
  avr_irq_t* irq = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(pin.port), pin.bit);
  if (!irq) throw std::invalid_argument(std::string("PIL board: no port ") + pin.port);
  return irq;
}

void AvrMachine::on_pin(const AvrPin& pin, avr_irq_notify_t notify, void* param) {
  avr_irq_register_notify(pin_irq(pin), notify, param);
}

void AvrMachine::drive_pin(const AvrPin& pin, int level) {
  auto& [mask, value] = external_[pin.port];
  const auto bit = static_cast<std::uint8_t>(1u << pin.bit);
  mask |= bit;
  value = level ? (value | bit) : (value & ~bit);
  avr_ioport_external_t external{};
  external.name = pin.port;
  external.mask = mask;
  external.value = value;
  avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL(pin.port), &external);
  avr_raise_irq(pin_irq(pin), level ? 1 : 0);
}

void AvrMachine::at_cycle(std::uint64_t when, avr_cycle_timer_t timer, void* param) {
  const std::uint64_t now = avr_->cycle;
  avr_cycle_timer_register(avr_, when > now ? when - now : 0, timer, param);
}

}  // namespace upright::board
