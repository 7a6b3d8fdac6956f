// The parts soldered around the simulated ATmega328P. Each one attaches to
// the machine's IRQs in its constructor and keeps what it saw for the record.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "avr_machine.hpp"
#include "upright/board_pins.hpp"
#include "upright/mpu6050.hpp"
#include "upright/pil_board.hpp"

namespace upright::board {

// The MPU6050 model as a TWI slave. Before each START the chip is advanced
// to the AVR's time with `truth()` (the last plant kinematics).
class TwiMpu6050 {
 public:
  TwiMpu6050(AvrMachine& machine, Mpu6050& chip, const AvrPin& sda, std::function<ImuKinematics()> truth,
             std::vector<TwiTransaction>& log, PilCounters& counters);
  void set_faults(const Mpu6050Faults& faults);
  void advance_to(double time_s, const ImuKinematics& truth);

 private:
  static void on_message(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_status(avr_irq_t* irq, std::uint32_t value, void* param);
  static void write_twcr(avr_t* avr, avr_io_addr_t address, std::uint8_t value, void* param);
  static avr_cycle_count_t swallow_start(avr_t* avr, avr_cycle_count_t when, void* param);
  void reply(std::uint8_t msg, std::uint8_t address, std::uint8_t data);
  void close_transaction();

  AvrMachine& machine_;
  Mpu6050& chip_;
  AvrPin sda_;
  std::function<ImuKinematics()> truth_;
  std::vector<TwiTransaction>& log_;
  PilCounters& counters_;
  avr_irq_t* input_ = nullptr;
  void* twi_io_ = nullptr;     // simavr's avr_twi_t, to hold TWINT off while SDA is low
  avr_io_write_t simavr_twcr_write_ = nullptr;
  void* simavr_twcr_param_ = nullptr;
  bool addressed_ = false;     // the chip acknowledged the current transaction
  bool open_ = false;
};

// A4988 STEP/DIR/ENABLE, both wheels.
class StepperPinDecoder {
 public:
  StepperPinDecoder(AvrMachine& machine, const StepperPins& pins, PilCounters& counters);
  std::array<long, 2> positions() const;
  bool enabled() const { return enable_level_ == 0; }
  // The firmware's last switch-on (ENABLE driven low after it had been high),
  // with the step counts at that instant; cycle 0: not switched on yet (the
  // carrier's pull-down enables the drivers from reset, which is not an arming).
  struct SwitchOn {
    std::uint64_t cycle = 0;
    std::array<long, 2> positions{};
  };
  const SwitchOn& last_switch_on() const { return switch_on_; }
  // On now because the firmware switched the drivers on (not the reset state).
  bool switched_on() const { return enabled() && switch_on_.cycle != 0; }

  // Every STEP rising edge of either wheel not yet dropped, in
  // time order, with both wheels' counts just after it (DIR as latched at
  // the edge): where the A4988 moves its field to the next microstep.
  struct Edge {
    std::uint64_t cycle = 0;
    std::array<long, 2> positions{};
  };
  const std::vector<Edge>& edges() const { return edges_; }
  void drop_edges(std::size_t count) { edges_.erase(edges_.begin(), edges_.begin() + static_cast<long>(count)); }

 private:
  struct Wheel {
    StepperPinDecoder* owner = nullptr;
    int index = 0;
    int step_level = 0;
    int dir_level = 0;
    std::uint64_t step_changed = 0;
    std::uint64_t dir_changed = 0;
  };
  static void on_step(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_dir(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_enable(avr_irq_t* irq, std::uint32_t value, void* param);

  AvrMachine& machine_;
  StepperPins pins_;
  PilCounters& counters_;
  std::array<Wheel, 2> wheels_;
  std::vector<Edge> edges_;
  int enable_level_ = 1;       // pulled up on the carrier: drivers off until the firmware drives it low
  SwitchOn switch_on_;
};

// High time of a pin over the lock-step window (the PWM duty the motor feels).
class HighTimeMeter {
 public:
  HighTimeMeter(AvrMachine& machine, const AvrPin& pin);
  // Fraction of [window_start, now] the pin was high; starts the next window.
  double take_fraction();
  int level() const { return level_; }

 private:
  static void on_change(avr_irq_t* irq, std::uint32_t value, void* param);
  AvrMachine& machine_;
  int level_ = 0;
  std::uint64_t window_start_ = 0;
  std::uint64_t last_change_ = 0;
  std::uint64_t high_cycles_ = 0;
};

// The level of a pin the firmware drives.
class PinLevel {
 public:
  PinLevel(AvrMachine& machine, const AvrPin& pin, int initial);
  int level() const { return level_; }

 private:
  static void on_change(avr_irq_t* irq, std::uint32_t value, void* param);
  int level_ = 0;
};

// TB6612FNG inputs: signed duty per wheel (brake and coast both read as 0).
// The PWM duty on OC0A (PD6) or OC0B (PD5) over the window. simavr 1.6's
// ATmega328P has no Timer0 mode 1 (phase-correct PWM, TOP 0xFF: the mode the
// firmware uses for its 31.4 kHz): in that mode its timer does not run and
// the pins never move. There the duty is OCR0x / 255 (non-inverting), so the
// meter integrates it over the firmware's OCR0x writes; in any other mode,
// or on another pin, it counts the pin's own high time (simavr drives it).
class PwmDutyMeter {
 public:
  PwmDutyMeter(AvrMachine& machine, const AvrPin& pin);
  double take_fraction();

 private:
  static void write_ocr(avr_t* avr, avr_io_addr_t address, std::uint8_t value, void* param);
  bool phase_correct() const;   // Timer0 in mode 1 with this output non-inverting
  double register_duty() const;
  void integrate_to(std::uint64_t now);

  AvrMachine& machine_;
  HighTimeMeter pin_;
  std::uint16_t ocr_address_ = 0;  // 0: not a Timer0 output pin
  std::uint8_t com_bit1_ = 0;      // COM0x1 in TCCR0A
  avr_io_write_t simavr_write_ = nullptr;
  void* simavr_param_ = nullptr;
  std::uint64_t window_start_ = 0, last_ = 0;
  double duty_cycles_ = 0;         // duty x cycles since window_start_ (register model)
};

class DcPinDecoder {
 public:
  DcPinDecoder(AvrMachine& machine, const DcPins& pins);
  std::array<double, 2> take_duty();
  bool enabled() const { return standby_->level() == 1; }

 private:
  std::array<std::unique_ptr<PwmDutyMeter>, 2> pwm_;
  std::array<std::unique_ptr<PinLevel>, 2> in1_, in2_;
  std::unique_ptr<PinLevel> standby_;
};

// Quadrature lines of one wheel's encoder: the edges the plant's wheel angle
// made over the last window are put out evenly over the next one.
class EncoderLines {
 public:
  EncoderLines(AvrMachine& machine, const AvrPin& a, const AvrPin& b);
  void emit_towards(long counts, std::uint64_t over_cycles);
  long emitted() const { return emitted_; }

 private:
  static avr_cycle_count_t on_timer(avr_t* avr, avr_cycle_count_t when, void* param);
  void put(long position);
  AvrMachine& machine_;
  AvrPin a_, b_;
  long emitted_ = 0;
  long target_ = 0;
  std::uint64_t spacing_ = 1;
};

// The firmware's debug pin: pulse widths and periods in cycles.
class DebugPinMeter {
 public:
  DebugPinMeter(AvrMachine& machine, const AvrPin& pin, DebugPinStats& stats);

 private:
  static void on_change(avr_irq_t* irq, std::uint32_t value, void* param);
  AvrMachine& machine_;
  DebugPinStats& stats_;
  int level_ = 0;
  std::uint64_t rose_ = 0;
  bool has_risen_ = false;
  double high_sum_ = 0;
};

// The HC-05: bytes to the AVR's RX at the link's baud, bytes from its TX.
class UartLink {
 public:
  UartLink(AvrMachine& machine, int baud, PilRun& record, std::vector<TimeWindow> link_lost);
  ~UartLink();
  // Queues a byte to arrive no earlier than `at_cycle`, after the previous one.
  void queue(std::uint64_t at_cycle, std::uint8_t byte);
  // Opens a pseudo-terminal; returns its slave path.
  std::string open_pty();
  void poll_pty();
  std::uint64_t byte_cycles() const { return byte_cycles_; }

 private:
  struct Pending {
    std::uint64_t cycle;
    std::uint8_t byte;
  };
  static void on_tx(avr_irq_t* irq, std::uint32_t value, void* param);
  static void on_xoff(avr_irq_t* irq, std::uint32_t value, void* param);
  static avr_cycle_count_t deliver(avr_t* avr, avr_cycle_count_t when, void* param);
  void arm();
  double firmware_baud() const;

  AvrMachine& machine_;
  PilRun& record_;
  std::vector<TimeWindow> link_lost_;
  avr_irq_t* input_ = nullptr;
  std::uint64_t byte_cycles_ = 0;      // 10 bit times (8N1) at the link's baud
  std::deque<Pending> queue_;          // in arrival order
  std::uint64_t line_free_at_ = 0;     // end of the byte on the wire
  bool armed_ = false;
  MspReplyDecoder msp_;
  int pty_master_ = -1;
};

}  // namespace upright::board
