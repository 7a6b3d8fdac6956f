#include "drivers/uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

namespace upright { namespace fw {

namespace {

UartRxRing g_rx;
UartTxRing g_tx;
volatile uint8_t g_line_errors;

}  // namespace

void uart_init(uint16_t ubrr_double_speed) {
  UBRR0H = static_cast<uint8_t>(ubrr_double_speed >> 8);
  UBRR0L = static_cast<uint8_t>(ubrr_double_speed);
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

UartRxRing& uart_rx() { return g_rx; }
UartTxRing& uart_tx() { return g_tx; }

void uart_kick() {
  if (!g_tx.empty()) UCSR0B |= _BV(UDRIE0);
}

uint8_t uart_line_errors() { return g_line_errors; }

}}  // namespace upright::fw

using upright::fw::g_rx;
using upright::fw::g_tx;

ISR(USART_RX_vect) {
  const uint8_t status = UCSR0A;
  const uint8_t byte = UDR0;
  if (status & (_BV(FE0) | _BV(DOR0))) {
    if (upright::fw::g_line_errors != 0xFF) ++upright::fw::g_line_errors;
    return;
  }
  g_rx.push(byte);  // a full ring counts the byte as lost; the parser resynchronises
}

ISR(USART_UDRE_vect) {
  uint8_t byte;
  if (g_tx.pop(byte)) {
    UDR0 = byte;
  } else {
    UCSR0B &= static_cast<uint8_t>(~_BV(UDRIE0));
  }
}
