#include "drivers/twi.hpp"

#include <avr/io.h>
#include <util/delay.h>

#include "board/pins.hpp"

namespace upright { namespace fw {

namespace {

// One byte at 400 kHz takes 23 us (360 cycles); a polling iteration costs
// about 6 cycles. 1,000 iterations (about 0.4 ms) is several bytes' time:
// only a hung bus reaches it, and a hung bus costs less than a control step.
const uint16_t kWaitIterations = 1000;

bool wait_for_twint() {
  for (uint16_t i = 0; i < kWaitIterations; ++i) {
    if (TWCR & _BV(TWINT)) return true;
  }
  return false;
}

bool nacked(uint8_t status) { return status == 0x20 || status == 0x30 || status == 0x48; }

TwiResult command(uint8_t control) {
  TWCR = static_cast<uint8_t>(control | _BV(TWINT) | _BV(TWEN));
  return wait_for_twint() ? kTwiOk : kTwiTimeout;
}

TwiResult send_byte(uint8_t byte) {
  TWDR = byte;
  if (command(0) != kTwiOk) return kTwiTimeout;
  return nacked(TWSR & 0xF8) ? kTwiNack : kTwiOk;
}

void stop() { TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO); }

// START, address with the R/W bit, then the register pointer for a write.
TwiResult begin(uint8_t address, uint8_t reg) {
  if (command(_BV(TWSTA)) != kTwiOk) return kTwiTimeout;
  TwiResult r = send_byte(static_cast<uint8_t>(address << 1));
  if (r == kTwiOk) r = send_byte(reg);
  return r;
}

}  // namespace

void twi_init(uint8_t bit_rate) {
  PORTC |= pins::kSda | pins::kScl;  // internal pull-ups; the GY-521 board adds 4.7 k
  TWSR = 0;                          // prescaler 1
  TWBR = bit_rate;
  TWCR = _BV(TWEN);
}

TwiResult twi_write_register(uint8_t address, uint8_t reg, uint8_t value) {
  TwiResult r = begin(address, reg);
  if (r == kTwiOk) r = send_byte(value);
  stop();
  return r;
}

TwiResult twi_read_registers(uint8_t address, uint8_t reg, uint8_t* out, uint8_t count) {
  TwiResult r = begin(address, reg);
  if (r == kTwiOk) r = command(_BV(TWSTA)) == kTwiOk ? kTwiOk : kTwiTimeout;  // repeated START
  if (r == kTwiOk) r = send_byte(static_cast<uint8_t>((address << 1) | 1));
  for (uint8_t i = 0; r == kTwiOk && i < count; ++i) {
    // ACK every byte but the last, which the master NACKs to end the read.
    if (command(i + 1 < count ? _BV(TWEA) : 0) != kTwiOk) {
      r = kTwiTimeout;
    } else {
      out[i] = TWDR;
    }
  }
  stop();
  return r;
}

bool twi_recover_bus(uint8_t bit_rate) {
  TWCR = 0;  // hand the pins back to the port
  DDRC &= static_cast<uint8_t>(~pins::kSda);
  PORTC |= pins::kSda;
  // Clock out the byte the slave believes it is sending: SCL as open drain
  // (output low, or input with pull-up for high), 5 us per half period.
  for (uint8_t i = 0; i < 9 && !(PINC & pins::kSda); ++i) {
    DDRC |= pins::kScl;
    PORTC &= static_cast<uint8_t>(~pins::kScl);
    _delay_us(5);
    DDRC &= static_cast<uint8_t>(~pins::kScl);
    PORTC |= pins::kScl;
    _delay_us(5);
  }
  // STOP: SDA low -> high while SCL is high.
  PORTC &= static_cast<uint8_t>(~pins::kSda);
  DDRC |= pins::kSda;
  _delay_us(5);
  DDRC &= static_cast<uint8_t>(~pins::kSda);
  PORTC |= pins::kSda;
  _delay_us(5);
  const bool released = (PINC & pins::kSda) != 0;
  twi_init(bit_rate);
  return released;
}

}}  // namespace upright::fw
