// The MPU6050 on simavr's TWI. simavr's master raises a message on its
// output IRQ for every START+address, data byte and STOP, and expects the
// slave to answer on its input IRQ before it returns: an ACK bit for an
// address or a written byte, the byte itself for a read. No answer = NACK.
#include <algorithm>
#include <cstring>

#include <simavr/avr_twi.h>
#include <simavr/sim_interrupts.h>
#include <simavr/sim_io.h>
#include <simavr/sim_regbit.h>

#include "virtual_parts.hpp"

namespace upright::board {

namespace {
constexpr std::uint8_t kTwsrStart = 0x08;
constexpr std::uint8_t kTwsrRepeatedStart = 0x10;
constexpr std::uint8_t kTwsrNoState = 0xF8;
constexpr std::uint16_t kTwcr = 0xBC;  // ATmega328P data-space address
constexpr std::uint8_t kTwint = 0x80;
}  // namespace

TwiMpu6050::TwiMpu6050(AvrMachine& machine, Mpu6050& chip, const AvrPin& sda,
                       std::function<ImuKinematics()> truth, std::vector<TwiTransaction>& log,
                       PilCounters& counters)
    : machine_(machine), chip_(chip), sda_(sda), truth_(std::move(truth)), log_(log), counters_(counters) {
  avr_t* avr = machine_.avr();
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), on_message, this);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_STATUS), on_status, this);
  input_ = avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
  // Wrap simavr's TWCR write handler (see write_twcr).
  auto& twcr = avr->io[AVR_DATA_TO_IO(kTwcr)].w;
  simavr_twcr_write_ = twcr.c;
  simavr_twcr_param_ = twcr.param;
  twcr.c = write_twcr;
  twcr.param = this;
  for (avr_io_t* io = avr->io_port; io; io = io->next)
    if (io->kind && std::strcmp(io->kind, "twi") == 0) twi_io_ = io;
  if (sda_.connected()) machine_.drive_pin(sda_, 1);  // the breakout's pull-up
}

void TwiMpu6050::set_faults(const Mpu6050Faults& faults) {
  chip_.set_faults(faults);
  if (sda_.connected()) machine_.drive_pin(sda_, faults.sda_held_low ? 0 : 1);
}

void TwiMpu6050::advance_to(double time_s, const ImuKinematics& truth) {
  chip_.advance_to(std::max(time_s, chip_.time_s()), truth);
}

void TwiMpu6050::reply(std::uint8_t msg, std::uint8_t address, std::uint8_t data) {
  avr_raise_irq(input_, avr_twi_irq_msg(msg, address, data));
}

void TwiMpu6050::close_transaction() {
  open_ = false;
  addressed_ = false;
}

void TwiMpu6050::on_message(avr_irq_t*, std::uint32_t value, void* param) {
  auto& self = *static_cast<TwiMpu6050*>(param);
  avr_twi_msg_irq_t message;
  message.u.v = value;
  const std::uint8_t msg = message.u.twi.msg;
  const std::uint8_t address = message.u.twi.addr;  // SLA+R/W, 8 bits
  const std::uint8_t data = message.u.twi.data;

  if (msg & TWI_COND_START) {
    ++self.counters_.twi_starts;
    if (self.open_ && self.addressed_) self.chip_.i2c_stop();  // repeated start: the chip sees a new start
    self.advance_to(self.machine_.seconds(self.machine_.cycle()), self.truth_());
    const int address_7bit = address >> 1;
    const bool read = address & 1;
    self.addressed_ = self.chip_.i2c_start(address_7bit, read);
    self.open_ = true;
    self.log_.push_back({self.machine_.seconds(self.machine_.cycle()), address_7bit, read, self.addressed_, {}});
    if (self.addressed_)
      self.reply(TWI_COND_ACK, address, 1);
    else
      ++self.counters_.twi_nacks;
  } else if (msg & TWI_COND_STOP) {
    if (self.open_ && self.addressed_) self.chip_.i2c_stop();
    self.close_transaction();
  } else if (msg & TWI_COND_WRITE) {
    if (!self.addressed_) return;
    self.log_.back().bytes.push_back(data);
    if (self.chip_.i2c_write(data)) self.reply(TWI_COND_ACK, address, 1);
  } else if (msg & TWI_COND_READ) {
    // Nobody drives SDA for an unaddressed read: the pull-up reads 0xFF.
    const std::uint8_t byte = self.addressed_ ? self.chip_.i2c_read() : 0xFF;
    if (self.addressed_) self.log_.back().bytes.push_back(byte);
    self.reply(TWI_COND_READ, address, byte);
  }
}

// simavr 1.6 declares TWINT "sticky": writing one to it, which clears it on
// the chip, leaves it set, so a driver that polls TWINT (as the firmware's
// does) would run ahead of the bus. This wraps simavr's own TWCR handler;
// the status of the operation just started arrives from a cycle timer
// afterwards and sets TWINT again, as the chip would.
void TwiMpu6050::write_twcr(avr_t* avr, avr_io_addr_t address, std::uint8_t value, void* param) {
  auto& self = *static_cast<TwiMpu6050*>(param);
  self.simavr_twcr_write_(avr, address, value, self.simavr_twcr_param_);
  if (value & kTwint) avr->data[kTwcr] &= static_cast<std::uint8_t>(~kTwint);
}

// With SDA held low the bus never becomes free: the real TWI waits for it
// and TWINT never sets after TWSTA. simavr grants every START after 0 us,
// so the board takes it back before the core runs another instruction.
void TwiMpu6050::on_status(avr_irq_t*, std::uint32_t value, void* param) {
  auto& self = *static_cast<TwiMpu6050*>(param);
  if (!self.chip_.faults().sda_held_low || !self.twi_io_) return;
  if (value == kTwsrStart || value == kTwsrRepeatedStart)
    self.machine_.at_cycle(self.machine_.cycle(), swallow_start, param);
}

avr_cycle_count_t TwiMpu6050::swallow_start(avr_t* avr, avr_cycle_count_t, void* param) {
  auto& self = *static_cast<TwiMpu6050*>(param);
  auto* twi = static_cast<avr_twi_t*>(self.twi_io_);
  avr_clear_interrupt(avr, &twi->twi);
  avr_regbit_setto_raw(avr, twi->twsr, kTwsrNoState);
  return 0;
}

}  // namespace upright::board
