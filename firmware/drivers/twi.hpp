// TWI (I2C) master for the MPU6050: polled transfers for set-up, an
// interrupt-driven burst read for the control step, every wait bounded, and
// a bus recovery for a slave that holds SDA low.
//
// simavr 1.6 reports other TWSR status codes than the real chip for some
// steps (docs/FINDINGS.md), so the driver relies only on what both agree on:
// TWINT ends every step, and an address or data byte that was not
// acknowledged gives one of the NACK codes (0x20, 0x30, 0x48).
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

enum TwiResult : uint8_t {
  kTwiOk = 0,
  kTwiNack,     // the slave did not acknowledge (absent, or refused a byte)
  kTwiTimeout,  // TWINT never came: the bus is stuck or the peripheral hung
};

void twi_init(uint8_t bit_rate);

// Writes value into register reg of the 7-bit address.
TwiResult twi_write_register(uint8_t address, uint8_t reg, uint8_t value);

// Reads count bytes starting at register reg (auto-increment) into out.
TwiResult twi_read_registers(uint8_t address, uint8_t reg, uint8_t* out, uint8_t count);

// The burst read of the control step, driven by the TWI interrupt: START,
// address+W, register, repeated START, address+R, count bytes, STOP, while
// the CPU does other work. The polled functions above must not be used
// while a burst is busy (twi_burst_abort ends one).
enum TwiBurst : uint8_t { kTwiBurstIdle = 0, kTwiBurstBusy, kTwiBurstDone, kTwiBurstFailed };
void twi_burst_start(uint8_t address, uint8_t reg, uint8_t* out, uint8_t count);
TwiBurst twi_burst_state();
// The state's byte itself (a TwiBurst), written by the interrupt: to sleep on.
const volatile uint8_t& twi_burst_state_byte();
// Ends a burst that did not finish in time: STOP, and the TWI reset.
void twi_burst_abort(uint8_t bit_rate);

// Releases a bus held by a slave stuck mid-byte: with the TWI off, clocks SCL
// until SDA is released (at most 9 clocks), sends a STOP and re-enables the
// TWI. Returns false when SDA is still low afterwards.
bool twi_recover_bus(uint8_t bit_rate);

}}  // namespace upright::fw
