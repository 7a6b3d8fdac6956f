// The two step-pulse interrupts (Timer1 compare A: left wheel, B: right):
// STEP high, the next compare one period on, one more pulse counted, STEP
// low (2.2 us high; the A4988 needs 1 us). drivers/stepper.cpp owns the
// wheels' state and folds the pulse count into the position.
//
// Written by hand because this is the firmware's most frequent code, up to
// 40,000 times a second at the spec's step-rate limit: it saves only the
// three registers it uses and SREG (avr-gcc's prologue for the same C saved
// eleven registers and cleared r1), 59 cycles with the interrupt's entry
// and RETI against 120 compiled.
#include <avr/io.h>

// upright::fw::StepWheel (drivers/stepper.cpp): period at byte 0, pulses at 2.
#define PERIOD 0
#define PULSES 2

.macro step_interrupt vector, step_bit, ocr_low, ocr_high, wheel
  .global \vector
  .type \vector, @function
\vector:
  sbi  _SFR_IO_ADDR(PORTD), \step_bit
  push r24
  in   r24, _SFR_IO_ADDR(SREG)
  push r24
  push r25
  push r26
  // OCR1x += period (reading OCR1x does not use TEMP; writing it takes the
  // high byte first)
  lds  r24, \ocr_low
  lds  r26, \wheel + PERIOD
  add  r24, r26
  lds  r25, \ocr_high
  lds  r26, \wheel + PERIOD + 1
  adc  r25, r26
  sts  \ocr_high, r25
  sts  \ocr_low, r24
  // ++pulses
  lds  r24, \wheel + PULSES
  lds  r25, \wheel + PULSES + 1
  adiw r24, 1
  sts  \wheel + PULSES + 1, r25
  sts  \wheel + PULSES, r24
  cbi  _SFR_IO_ADDR(PORTD), \step_bit
  pop  r26
  pop  r25
  pop  r24
  out  _SFR_IO_ADDR(SREG), r24
  pop  r24
  reti
  .size \vector, . - \vector
.endm

  .text
step_interrupt TIMER1_COMPA_vect, PORTD2, OCR1AL, OCR1AH, upright_step_left
step_interrupt TIMER1_COMPB_vect, PORTD4, OCR1BL, OCR1BH, upright_step_right
