#include "drivers/twi.hpp"

#include <avr/interrupt.h>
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

inline __attribute__((always_inline)) bool nacked(uint8_t status) { return status == 0x20 || status == 0x30 || status == 0x48; }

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

// The burst in flight, shared with the TWI interrupt.
struct Burst {
  uint8_t* out;        // the next byte's place
  uint8_t remaining;   // bytes still to come
  uint8_t address;
  uint8_t reg;
  uint8_t phase;
};
Burst g_burst;
volatile uint8_t g_burst_state = kTwiBurstIdle;

enum Phase : uint8_t { kStart, kAddressWrite, kRegister, kRepeatedStart, kAddressRead, kReceiving };

const uint8_t kGo = _BV(TWINT) | _BV(TWEN) | _BV(TWIE);

// Inlined into the interrupt: a call from it would make it save every
// call-clobbered register (about 60 cycles per byte).
inline __attribute__((always_inline)) void burst_end(uint8_t state) {
  TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO);  // STOP, interrupt off
  g_burst_state = state;
}

// ACK every byte but the last, which the master NACKs to end the read.
inline __attribute__((always_inline)) void receive_next(uint8_t remaining) {
  TWCR = remaining == 1 ? kGo : static_cast<uint8_t>(kGo | _BV(TWEA));
}

}  // namespace

void twi_burst_start(uint8_t address, uint8_t reg, uint8_t* out, uint8_t count) {
  g_burst.out = out;
  g_burst.remaining = count;
  g_burst.address = address;
  g_burst.reg = reg;
  g_burst.phase = kStart;
  g_burst_state = kTwiBurstBusy;
  TWCR = kGo | _BV(TWSTA);
}

TwiBurst twi_burst_state() { return static_cast<TwiBurst>(g_burst_state); }
const volatile uint8_t& twi_burst_state_byte() { return g_burst_state; }

void twi_burst_abort(uint8_t bit_rate) {
  TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO);
  g_burst_state = kTwiBurstFailed;
  TWCR = 0;
  twi_init(bit_rate);
}

// One bus step per interrupt; as the polled driver, it reads only the NACK
// codes of TWSR, which simavr 1.6 and the chip agree on.
namespace {

inline __attribute__((always_inline)) void on_twi_interrupt() {
  Burst& b = g_burst;
  if (b.phase == kReceiving) {  // 14 of the burst's 19 interrupts: first
    uint8_t* out = b.out;
    *out++ = TWDR;
    b.out = out;
    const uint8_t remaining = static_cast<uint8_t>(b.remaining - 1);
    b.remaining = remaining;
    if (remaining == 0) return burst_end(kTwiBurstDone);
    return receive_next(remaining);
  }
  const bool nack = nacked(TWSR & 0xF8);
  switch (b.phase) {
    case kStart:
      TWDR = static_cast<uint8_t>(b.address << 1);
      b.phase = kAddressWrite;
      TWCR = kGo;
      break;
    case kAddressWrite:
      if (nack) return burst_end(kTwiBurstFailed);
      TWDR = b.reg;
      b.phase = kRegister;
      TWCR = kGo;
      break;
    case kRegister:
      if (nack) return burst_end(kTwiBurstFailed);
      b.phase = kRepeatedStart;
      TWCR = kGo | _BV(TWSTA);
      break;
    case kRepeatedStart:
      TWDR = static_cast<uint8_t>((b.address << 1) | 1);
      b.phase = kAddressRead;
      TWCR = kGo;
      break;
    default:  // kAddressRead
      if (nack) return burst_end(kTwiBurstFailed);
      b.phase = kReceiving;
      receive_next(b.remaining);
      break;
  }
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

ISR(TWI_vect) { upright::fw::on_twi_interrupt(); }
