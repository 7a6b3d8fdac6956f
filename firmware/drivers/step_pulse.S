// The two step-pulse interrupts (Timer1 compare A: left wheel, B: right):
// STEP high, the next compare one period on, one more pulse counted, STEP
// low (2.1 us high; the A4988 needs 1 us). drivers/stepper.cpp owns the
// wheels' state and folds the pulse count into the position every step.
//
// Written by hand because this is the firmware's most frequent code, up to
// 40,000 times a second at the spec's step-rate limit: it saves only the
// three registers it uses and SREG (avr-gcc's prologue for the same C saved
// eleven registers and cleared r1), and counts the pulses in an 8-bit
// general-purpose I/O register (GPIOR1 left, GPIOR2 right: IN, INC, OUT in
// three cycles, against ten for a 16-bit counter in RAM): 43 cycles from
// the vector to RETI against 120 compiled.
#include <avr/io.h>

// upright::fw::StepWheel (drivers/stepper.cpp): period at byte 0.
#define PERIOD 0

.macro step_interrupt vector, step_bit, ocr_low, ocr_high, wheel, pulses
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
  // ++pulses (wraps at 256: folded every control step)
  in   r24, _SFR_IO_ADDR(\pulses)
  inc  r24
  out  _SFR_IO_ADDR(\pulses), r24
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
step_interrupt TIMER1_COMPA_vect, PORTD2, OCR1AL, OCR1AH, upright_step_left, GPIOR1
step_interrupt TIMER1_COMPB_vect, PORTD4, OCR1BL, OCR1BH, upright_step_right, GPIOR2
