// UART0 to the HC-05: interrupt-driven both ways. The receive interrupt
// appends to a ring the main loop drains; the main loop queues whole reply
// frames on a transmit ring the data-register-empty interrupt empties. The
// main loop never waits on the UART.
#pragma once

#include <stdint.h>

#include "protocol/ring_buffer.hpp"
#include "upright_firmware_config.hpp"

namespace upright { namespace fw {

// Received bytes the main loop drains per step: two periods' worth at the
// link's baud (10 bits a byte; 47 at 115200 baud and 500 Hz, 93 at 250 Hz),
// so the parser keeps up with a stream at full speed and catches up after a
// backlog. The receive ring holds them: 64 bytes, or 128 (its indices are
// bytes) where two periods bring more; `upright check` rejects a link whose
// two periods bring more than 128.
const uint32_t kRxBytesPerTwoPeriods =
    (2 * config::kBaud + 10ul * config::kControlRateHz - 1) / (10ul * config::kControlRateHz);
static_assert(kRxBytesPerTwoPeriods <= 128, "more than the receive ring holds per step");
typedef ByteRing<(kRxBytesPerTwoPeriods <= 64 ? 64 : 128)> UartRxRing;
typedef ByteRing<128> UartTxRing;  // a few replies (PID is 36 bytes)

void uart_init(uint16_t ubrr_double_speed);

UartRxRing& uart_rx();
UartTxRing& uart_tx();

// Starts sending what is queued on the transmit ring.
void uart_kick();

// Bytes that arrived with a framing or overrun error (dropped).
uint8_t uart_line_errors();

}}  // namespace upright::fw
