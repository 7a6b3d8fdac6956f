// The HC-05 on USART0. Bytes to the AVR go out back to back at the link's
// baud (8N1: 10 bit times each): each is handed to simavr's receiver as its
// start bit begins, and simavr raises RXC one frame time later.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <simavr/avr_uart.h>
#include <simavr/sim_io.h>

#include "virtual_parts.hpp"

namespace upright::board {

namespace {
// ATmega328P USART0 data-space addresses and bits (datasheet, register summary).
constexpr std::uint16_t kUcsr0a = 0xC0;
constexpr std::uint16_t kUcsr0b = 0xC1;
constexpr std::uint16_t kUbrr0l = 0xC4;
constexpr std::uint16_t kUbrr0h = 0xC5;
constexpr std::uint8_t kU2x0 = 1u << 1;
constexpr std::uint8_t kRxen0 = 1u << 4;
constexpr int kBitsPerFrame = 10;  // start, 8 data, stop

// The accessors of simavr's receive FIFO (its header declares the type only).
DEFINE_FIFO(uint16_t, uart_fifo);

avr_uart_t* find_uart0(avr_t* avr) {
  for (avr_io_t* io = avr->io_port; io; io = io->next)
    if (io->kind && std::strcmp(io->kind, "uart") == 0 && reinterpret_cast<avr_uart_t*>(io)->name == '0')
      return reinterpret_cast<avr_uart_t*>(io);
  return nullptr;
}
}  // namespace

UartLink::UartLink(AvrMachine& machine, int baud, PilRun& record, std::vector<TimeWindow> link_lost)
    : machine_(machine), record_(record), link_lost_(std::move(link_lost)) {
  if (baud <= 0) throw std::invalid_argument("PIL board: link baud must be positive");
  byte_cycles_ = static_cast<std::uint64_t>(std::llround(kBitsPerFrame * machine_.clock_hz() / baud));
  avr_t* avr = machine_.avr();
  input_ = avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_tx, this);
  // simavr's "poll sleep" would usleep() while the firmware polls UCSR0A,
  // and its stdio flag echoes TX lines to the console.
  if (avr_uart_t* uart = find_uart0(avr)) uart->flags &= ~(AVR_UART_FLAG_POLL_SLEEP | AVR_UART_FLAG_STDIO);
}

UartLink::~UartLink() {
  if (pty_master_ >= 0) ::close(pty_master_);
}

void UartLink::queue(std::uint64_t at_cycle, std::uint8_t byte) {
  // In time order; bytes due at the same cycle keep the order they came in.
  auto later = std::upper_bound(queue_.begin(), queue_.end(), at_cycle,
                                [](std::uint64_t c, const Pending& p) { return c < p.cycle; });
  queue_.insert(later, {at_cycle, byte});
  arm();
}

void UartLink::arm() {
  if (queue_.empty()) {
    armed_ = false;
    return;
  }
  armed_ = true;
  machine_.at_cycle(std::max(queue_.front().cycle, line_free_at_), deliver, this);
}

double UartLink::firmware_baud() const {
  const unsigned ubrr = machine_.data(kUbrr0l) | ((machine_.data(kUbrr0h) & 0x0F) << 8);
  const double divisor = (machine_.data(kUcsr0a) & kU2x0) ? 8.0 : 16.0;
  return machine_.clock_hz() / (divisor * (ubrr + 1));
}

avr_cycle_count_t UartLink::deliver(avr_t* avr, avr_cycle_count_t when, void* param) {
  auto& self = *static_cast<UartLink*>(param);
  if (self.queue_.empty()) {
    self.armed_ = false;
    return 0;
  }
  const std::uint64_t now = std::max<std::uint64_t>(when, avr->cycle);
  const Pending next = self.queue_.front();
  if (next.cycle > now || self.line_free_at_ > now) {  // not due yet (queued while armed)
    return std::max(next.cycle, self.line_free_at_);
  }
  self.queue_.pop_front();
  // The wire's schedule, not the instruction boundary the timer fired at:
  // back-to-back bytes stay exactly one frame apart.
  const std::uint64_t start = std::max(next.cycle, self.line_free_at_);
  self.line_free_at_ = start + self.byte_cycles_;
  const double t = self.machine_.seconds(start);
  PilCounters& counters = self.record_.counters;
  bool lost = false;
  for (const TimeWindow& w : self.link_lost_) lost = lost || w.contains(t);
  if (lost) {
    ++counters.uart_rx_lost_link;
  } else if (!(self.machine_.data(kUcsr0b) & kRxen0)) {
    ++counters.uart_rx_not_enabled;
  } else {
    avr_uart_t* uart = find_uart0(avr);
    if (uart && uart_fifo_isfull(&uart->input)) {
      ++counters.uart_rx_fifo_full;
    } else {
      avr_raise_irq(self.input_, next.byte);
      ++counters.uart_rx_delivered;
      counters.firmware_baud = self.firmware_baud();
      self.record_.uart_rx.push_back({t, next.byte});
    }
  }
  if (self.queue_.empty()) {
    self.armed_ = false;
    return 0;
  }
  return std::max(self.queue_.front().cycle, self.line_free_at_);
}

void UartLink::on_tx(avr_irq_t*, std::uint32_t value, void* param) {
  auto& self = *static_cast<UartLink*>(param);
  const auto byte = static_cast<std::uint8_t>(value);
  const double t = self.machine_.seconds(self.machine_.cycle());
  self.record_.uart_tx.push_back({t, byte});
  ++self.record_.counters.uart_tx_bytes;
  if (self.msp_.feed(byte, t)) self.record_.msp_replies.push_back(self.msp_.frame());
  self.record_.counters.msp_reply_checksum_errors = self.msp_.checksum_errors();
  if (self.pty_master_ >= 0) {
    const ssize_t written = ::write(self.pty_master_, &byte, 1);
    (void)written;  // a ground station that does not read loses bytes, as over the air
  }
}

std::string UartLink::open_pty() {
  pty_master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (pty_master_ < 0 || ::grantpt(pty_master_) != 0 || ::unlockpt(pty_master_) != 0)
    throw std::runtime_error("PIL board: cannot open a pseudo-terminal");
  termios raw{};
  ::tcgetattr(pty_master_, &raw);
  ::cfmakeraw(&raw);
  ::tcsetattr(pty_master_, TCSANOW, &raw);
  ::fcntl(pty_master_, F_SETFL, ::fcntl(pty_master_, F_GETFL) | O_NONBLOCK);
  return ::ptsname(pty_master_);
}

void UartLink::poll_pty() {
  if (pty_master_ < 0) return;
  std::uint8_t buffer[256];
  const ssize_t n = ::read(pty_master_, buffer, sizeof buffer);
  for (ssize_t i = 0; i < n; ++i) queue(machine_.cycle(), buffer[i]);
}

}  // namespace upright::board
