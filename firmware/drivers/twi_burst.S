// The TWI interrupt of the interrupt-driven burst read (drivers/twi.cpp
// starts it and owns upright_twi_burst): one bus step per interrupt, START,
// SLA+W, register, repeated START, SLA+R, then one data byte each, ACKed
// but the last, STOP.
//
// Written by hand: 19 interrupts every control step. It saves only r24,
// SREG and Z (the compiled one saved eight registers and cleared r1):
// 52 cycles per data byte from the vector to RETI against 70 compiled. As
// the compiled one, it reads only TWSR's NACK codes (0x20 SLA+W, 0x30 data
// written, 0x48 SLA+R), which simavr 1.6 and the chip agree on.
#include <avr/io.h>

// upright_twi_burst (drivers/twi.cpp, struct TwiBurstShared).
#define B_OUT 0        // uint8_t*: the next byte's place
#define B_REMAINING 2  // bytes still to come
#define B_ADDRESS 3    // 7-bit device address
#define B_REG 4        // first register
#define B_PHASE 5
#define B_STATE 6      // TwiBurst, read by the main loop
#define BURST upright_twi_burst

// Phases (TwiPhase in drivers/twi.cpp).
#define PHASE_START 0
#define PHASE_ADDRESS_WRITE 1
#define PHASE_REGISTER 2
#define PHASE_REPEATED_START 3
#define PHASE_ADDRESS_READ 4
#define PHASE_RECEIVING 5

// TwiBurst values (drivers/twi.hpp).
#define BURST_DONE 2
#define BURST_FAILED 3

#define GO (_BV(TWINT) | _BV(TWEN) | _BV(TWIE))
#define STOP (_BV(TWINT) | _BV(TWEN) | _BV(TWSTO))  // and the interrupt off

  .text
  .global TWI_vect
  .type TWI_vect, @function
TWI_vect:
  push r24
  in   r24, _SFR_IO_ADDR(SREG)
  push r24
  push r30
  push r31
  lds  r24, BURST + B_PHASE
  cpi  r24, PHASE_RECEIVING  // 14 of the burst's 19 interrupts: first
  brne .Lsetup
  lds  r30, BURST + B_OUT
  lds  r31, BURST + B_OUT + 1
  lds  r24, _SFR_MEM_ADDR(TWDR)
  st   Z+, r24
  sts  BURST + B_OUT + 1, r31
  sts  BURST + B_OUT, r30
  lds  r24, BURST + B_REMAINING
  dec  r24
  sts  BURST + B_REMAINING, r24
  breq .Ldone
.Lreceive_next:            // r24 = bytes still to come (>= 1): NACK the last
  cpi  r24, 1
  ldi  r24, GO | _BV(TWEA)
  brne .Lcontrol
  ldi  r24, GO
.Lcontrol:
  sts  _SFR_MEM_ADDR(TWCR), r24
.Lexit:
  pop  r31
  pop  r30
  pop  r24
  out  _SFR_IO_ADDR(SREG), r24
  pop  r24
  reti

.Ldone:
  ldi  r24, BURST_DONE
.Lend:                     // r24 = the burst's final state
  ldi  r30, STOP
  sts  _SFR_MEM_ADDR(TWCR), r30
  sts  BURST + B_STATE, r24
  rjmp .Lexit

.Lsetup:                   // r24 = phase
  cpi  r24, PHASE_START
  breq .Lstart
  cpi  r24, PHASE_REPEATED_START
  breq .Lrepeated_start
  // SLA+W, the register or SLA+R went out: NACKed?
  lds  r30, _SFR_MEM_ADDR(TWSR)
  andi r30, 0xF8
  cpi  r30, 0x20
  breq .Lfailed
  cpi  r30, 0x30
  breq .Lfailed
  cpi  r30, 0x48
  breq .Lfailed
  cpi  r24, PHASE_ADDRESS_WRITE
  breq .Laddress_write
  cpi  r24, PHASE_REGISTER
  breq .Lregister
  // SLA+R acknowledged: receive
  ldi  r24, PHASE_RECEIVING
  sts  BURST + B_PHASE, r24
  lds  r24, BURST + B_REMAINING
  rjmp .Lreceive_next

.Lfailed:
  ldi  r24, BURST_FAILED
  rjmp .Lend

.Lstart:                   // START done: SLA+W
  lds  r24, BURST + B_ADDRESS
  lsl  r24
  sts  _SFR_MEM_ADDR(TWDR), r24
  ldi  r24, PHASE_ADDRESS_WRITE
  rjmp .Lnext_phase

.Laddress_write:           // SLA+W acknowledged: the register
  lds  r24, BURST + B_REG
  sts  _SFR_MEM_ADDR(TWDR), r24
  ldi  r24, PHASE_REGISTER
.Lnext_phase:              // r24 = the phase; send TWDR
  sts  BURST + B_PHASE, r24
  ldi  r24, GO
  rjmp .Lcontrol

.Lregister:                // register acknowledged: repeated START
  ldi  r24, PHASE_REPEATED_START
  sts  BURST + B_PHASE, r24
  ldi  r24, GO | _BV(TWSTA)
  rjmp .Lcontrol

.Lrepeated_start:          // repeated START done: SLA+R
  lds  r24, BURST + B_ADDRESS
  lsl  r24
  ori  r24, 1
  sts  _SFR_MEM_ADDR(TWDR), r24
  ldi  r24, PHASE_ADDRESS_READ
  rjmp .Lnext_phase
  .size TWI_vect, . - TWI_vect
