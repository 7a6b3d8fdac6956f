// UART0 to the HC-05: interrupt-driven both ways. The receive interrupt
// appends to a ring the main loop drains; the main loop queues whole reply
// frames on a transmit ring the data-register-empty interrupt empties. The
// main loop never waits on the UART.
#pragma once

#include <stdint.h>

#include "protocol/ring_buffer.hpp"

namespace upright { namespace fw {

typedef ByteRing<64> UartRxRing;   // 5.6 ms of bytes at 115200 baud: > 2 control steps
typedef ByteRing<128> UartTxRing;  // a few replies (PID is 36 bytes)

void uart_init(uint16_t ubrr_double_speed);

UartRxRing& uart_rx();
UartTxRing& uart_tx();

// Starts sending what is queued on the transmit ring.
void uart_kick();

// Bytes that arrived with a framing or overrun error (dropped).
uint8_t uart_line_errors();

}}  // namespace upright::fw
