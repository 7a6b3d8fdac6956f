#include "drivers/twi.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stddef.h>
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

const uint8_t kGo = _BV(TWINT) | _BV(TWEN) | _BV(TWIE);

}  // namespace

// The burst in flight, shared with the TWI interrupt (drivers/twi_burst.S,
// which addresses the fields at these offsets and names the phases' values).
struct TwiBurstShared {
  uint8_t* out;        // the next byte's place
  uint8_t remaining;   // bytes still to come
  uint8_t address;
  uint8_t reg;
  uint8_t phase;       // TwiPhase
  volatile uint8_t state;  // TwiBurst
};
enum TwiPhase : uint8_t { kStart, kAddressWrite, kRegister, kRepeatedStart, kAddressRead, kReceiving };
static_assert(offsetof(TwiBurstShared, remaining) == 2 && offsetof(TwiBurstShared, phase) == 5 &&
                  offsetof(TwiBurstShared, state) == 6,
              "drivers/twi_burst.S addresses the burst at these offsets");
static_assert(kTwiBurstDone == 2 && kTwiBurstFailed == 3 && kReceiving == 5,
              "drivers/twi_burst.S uses these values");

}}  // namespace upright::fw

extern "C" {
upright::fw::TwiBurstShared upright_twi_burst = {0, 0, 0, 0, 0, upright::fw::kTwiBurstIdle};
}

namespace upright { namespace fw {

namespace {
TwiBurstShared& g_burst = upright_twi_burst;
}  // namespace

void twi_burst_start(uint8_t address, uint8_t reg, uint8_t* out, uint8_t count) {
  g_burst.out = out;
  g_burst.remaining = count;
  g_burst.address = address;
  g_burst.reg = reg;
  g_burst.phase = kStart;
  g_burst.state = kTwiBurstBusy;
  TWCR = kGo | _BV(TWSTA);
}

TwiBurst twi_burst_state() { return static_cast<TwiBurst>(g_burst.state); }
const volatile uint8_t& twi_burst_state_byte() { return g_burst.state; }

void twi_burst_abort(uint8_t bit_rate) {
  TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO);
  g_burst.state = kTwiBurstFailed;
  TWCR = 0;
  twi_init(bit_rate);
}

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

