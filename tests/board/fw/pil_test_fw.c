/* A tiny firmware that exercises every part of the PIL board; the tests in
 * tests/board/ talk to it over the UART. Commands (one byte, then arguments):
 *   'w'            -> 'w' status who_am_i         (MPU6050 WHO_AM_I)
 *   'c' reg value  -> 'c' status                  (register write)
 *   'b'            -> 'b' status 14 bytes         (burst read from ACCEL_XOUT_H)
 *   's' dir n_lo n_hi -> 'S' when done            (n STEP pulses per wheel at 2 kHz;
 *                                                  dir bit 0 = left DIR, bit 1 = right DIR)
 *   'e' n then n bytes -> each byte echoed as it arrives
 *   'a'            -> 'a' adc_lo adc_hi           (ADC channel 0, AVcc reference)
 *   'p'            -> 'p' after a debug-pin pulse of 1600 loop cycles
 *   'm' a b        -> 'm'                         (TB6612 on, both bridges forward, Timer0
 *                                                  phase-correct PWM: OCR0A = a on PD6, OCR0B = b on PD5)
 * status: 0 = acknowledged, 1 = NACK, 2 = timeout (TWINT never set).
 * Pins as in models/board/include/upright/board_pins.hpp: STEP PD2/PD4,
 * DIR PD3/PD5, ENABLE PB0 (low = on), debug PD7; UART at 115200 baud. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/delay_basic.h>

#define MPU_SLA_W 0xD0
#define MPU_SLA_R 0xD1

enum { TWI_OK = 0, TWI_NACK = 1, TWI_TIMEOUT = 2 };

static void uart_init(void) {
  UCSR0A = _BV(U2X0);
  UBRR0 = 16; /* 16 MHz / (8 * 17) = 117647 baud, 2.1 % from 115200 */
  UCSR0B = _BV(RXEN0) | _BV(TXEN0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);
}

static void uart_put(uint8_t b) {
  while (!(UCSR0A & _BV(UDRE0))) {
  }
  UDR0 = b;
}

static uint8_t uart_get(void) {
  while (!(UCSR0A & _BV(RXC0))) {
  }
  return UDR0;
}

static uint8_t twi_wait(void) {
  uint16_t n = 0;
  while (!(TWCR & _BV(TWINT)))
    if (++n == 20000) return 0;
  return 1;
}

/* Only codes the chip and simavr 1.6 agree on: after SLA+W simavr reports
 * 0x28/0x30 where the chip reports 0x18/0x20. */
static uint8_t twi_start(uint8_t sla) {
  TWCR = _BV(TWINT) | _BV(TWSTA) | _BV(TWEN);
  if (!twi_wait()) return TWI_TIMEOUT;
  uint8_t s = TWSR & 0xF8;
  if (s != 0x08 && s != 0x10) return TWI_TIMEOUT;
  TWDR = sla;
  TWCR = _BV(TWINT) | _BV(TWEN);
  if (!twi_wait()) return TWI_TIMEOUT;
  s = TWSR & 0xF8;
  if (sla & 1) return s == 0x40 ? TWI_OK : TWI_NACK;
  return (s == 0x18 || s == 0x28) ? TWI_OK : TWI_NACK;
}

static uint8_t twi_write(uint8_t b) {
  TWDR = b;
  TWCR = _BV(TWINT) | _BV(TWEN);
  if (!twi_wait()) return TWI_TIMEOUT;
  return (TWSR & 0xF8) == 0x28 ? TWI_OK : TWI_NACK;
}

static uint8_t twi_read(uint8_t ack, uint8_t *out) {
  TWCR = _BV(TWINT) | _BV(TWEN) | (ack ? _BV(TWEA) : 0);
  if (!twi_wait()) return TWI_TIMEOUT;
  *out = TWDR;
  return TWI_OK;
}

static void twi_stop(void) { TWCR = _BV(TWINT) | _BV(TWEN) | _BV(TWSTO); }

/* After a timeout the TWI is switched off, which resets it (TWSTA too). */
static void twi_end(uint8_t s) {
  if (s == TWI_TIMEOUT)
    TWCR = 0;
  else
    twi_stop();
}

static uint8_t mpu_read(uint8_t reg, uint8_t *out, uint8_t n) {
  uint8_t s = twi_start(MPU_SLA_W);
  if (s == TWI_OK) s = twi_write(reg);
  if (s == TWI_OK) s = twi_start(MPU_SLA_R);
  for (uint8_t i = 0; s == TWI_OK && i < n; ++i) s = twi_read(i + 1 < n, &out[i]);
  twi_end(s);
  return s;
}

static uint8_t mpu_write(uint8_t reg, uint8_t value) {
  uint8_t s = twi_start(MPU_SLA_W);
  if (s == TWI_OK) s = twi_write(reg);
  if (s == TWI_OK) s = twi_write(value);
  twi_end(s);
  return s;
}

/* Stepping: Timer1 CTC at 4 kHz toggles both STEP pins: 2 kHz pulses. */
static volatile uint16_t steps_left;

ISR(TIMER1_COMPA_vect) {
  if (PORTD & _BV(PD2)) {
    PORTD &= ~(_BV(PD2) | _BV(PD4));
    if (--steps_left == 0) TCCR1B = 0;
  } else {
    PORTD |= _BV(PD2) | _BV(PD4);
  }
}

static void step(uint8_t dir, uint16_t n) {
  if (n == 0) return;
  PORTD = (PORTD & ~(_BV(PD3) | _BV(PD5))) | ((dir & 1) ? _BV(PD3) : 0) | ((dir & 2) ? _BV(PD5) : 0);
  PORTB &= ~_BV(PB0); /* drivers on */
  steps_left = n;
  TCNT1 = 0;
  OCR1A = 499; /* 16 MHz / 8 / 500 = 4 kHz */
  TCCR1A = 0;
  TCCR1B = _BV(WGM12) | _BV(CS11);
  while (TCCR1B) {
  }
  PORTB |= _BV(PB0); /* drivers off */
}

static uint16_t adc_read(void) {
  ADMUX = _BV(REFS0); /* AVcc, channel 0 */
  ADCSRA = _BV(ADEN) | _BV(ADSC) | _BV(ADPS2) | _BV(ADPS1) | _BV(ADPS0);
  while (ADCSRA & _BV(ADSC)) {
  }
  return ADC;
}

int main(void) {
  DDRD = _BV(PD2) | _BV(PD3) | _BV(PD4) | _BV(PD5) | _BV(PD7);
  DDRB = _BV(PB0);
  PORTB = _BV(PB0);
  TWBR = 12; /* 400 kHz at 16 MHz (simavr ignores it) */
  TWSR = 0;
  TIMSK1 = _BV(OCIE1A);
  uart_init();
  sei();
  for (;;) {
    uint8_t command = uart_get();
    uint8_t buffer[14];
    uint8_t s;
    switch (command) {
      case 'w':
        buffer[0] = 0;
        s = mpu_read(0x75, buffer, 1);
        uart_put('w');
        uart_put(s);
        uart_put(buffer[0]);
        break;
      case 'c': {
        uint8_t reg = uart_get();
        uint8_t value = uart_get();
        s = mpu_write(reg, value);
        uart_put('c');
        uart_put(s);
        break;
      }
      case 'b':
        s = mpu_read(0x3B, buffer, 14);
        uart_put('b');
        uart_put(s);
        for (uint8_t i = 0; i < 14; ++i) uart_put(buffer[i]);
        break;
      case 's': {
        uint8_t dir = uart_get();
        uint16_t n = uart_get();
        n |= (uint16_t)uart_get() << 8;
        step(dir, n);
        uart_put('S');
        break;
      }
      case 'e': {
        uint8_t n = uart_get();
        while (n--) uart_put(uart_get());
        break;
      }
      case 'a': {
        uint16_t v = adc_read();
        uart_put('a');
        uart_put(v & 0xFF);
        uart_put(v >> 8);
        break;
      }
      case 'm': {
        uint8_t a = uart_get();
        uint8_t b = uart_get();
        DDRB |= _BV(PB0) | _BV(PB1) | _BV(PB2) | _BV(PB3) | _BV(PB4);
        PORTB = (uint8_t)((PORTB | _BV(PB0) | _BV(PB2) | _BV(PB4)) & ~(_BV(PB1) | _BV(PB3)));
        DDRD |= _BV(PD5) | _BV(PD6);
        OCR0A = a;
        OCR0B = b;
        TCCR0A = _BV(COM0A1) | _BV(COM0B1) | _BV(WGM00); /* mode 1: phase-correct, TOP 0xFF */
        TCCR0B = _BV(CS00);
        uart_put('m');
        break;
      }
      case 'p':
        PORTD |= _BV(PD7);
        _delay_loop_2(400); /* 4 cycles per iteration */
        PORTD &= ~_BV(PD7);
        uart_put('p');
        break;
      default:
        break;
    }
  }
}
