// Motor-side pins: A4988 STEP/DIR/ENABLE decoding, TB6612 PWM duty,
// quadrature encoder lines, and the firmware's debug pin.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "virtual_parts.hpp"

namespace upright::board {

namespace {
// A4988 datasheet: STEP high and low at least 1 us, DIR set up 200 ns before
// the STEP rising edge.
constexpr double kMinStepPulse_s = 1e-6;
constexpr double kDirSetup_s = 200e-9;

std::uint64_t cycles_of(const AvrMachine& machine, double seconds) {
  return static_cast<std::uint64_t>(std::ceil(seconds * machine.clock_hz()));
}
}  // namespace

// ------------------------------------------------------------------ stepper

StepperPinDecoder::StepperPinDecoder(AvrMachine& machine, const StepperPins& pins, PilCounters& counters)
    : machine_(machine), pins_(pins), counters_(counters) {
  // The A4988 carrier pulls ENABLE low: with the AVR pin still an input
  // after reset, the drivers are on until the firmware drives it high.
  enable_level_ = 0;
  for (int i = 0; i < 2; ++i) {
    wheels_[i].owner = this;
    wheels_[i].index = i;
    machine_.on_pin(pins_.step[i], on_step, &wheels_[i]);
    machine_.on_pin(pins_.dir[i], on_dir, &wheels_[i]);
  }
  if (pins_.enable.connected()) machine_.on_pin(pins_.enable, on_enable, this);
  edges_.reserve(64);  // 16 kHz on both wheels: 32 edges a millisecond
}

std::array<long, 2> StepperPinDecoder::positions() const {
  return {counters_.steps[0].position, counters_.steps[1].position};
}

void StepperPinDecoder::on_step(avr_irq_t*, std::uint32_t value, void* param) {
  auto& wheel = *static_cast<Wheel*>(param);
  StepperPinDecoder& self = *wheel.owner;
  StepCounter& counter = self.counters_.steps[wheel.index];
  const int level = value ? 1 : 0;
  if (level == wheel.step_level) return;
  const std::uint64_t now = self.machine_.cycle();
  const bool had_edge = counter.rising_edges > 0;
  if (had_edge && now - wheel.step_changed < cycles_of(self.machine_, kMinStepPulse_s)) ++counter.short_pulses;
  if (level) {
    if (wheel.dir_changed && now - wheel.dir_changed < cycles_of(self.machine_, kDirSetup_s))
      ++counter.dir_setup_violations;
    // The translator counts whatever ENABLE says (A4988 datasheet).
    counter.position += wheel.dir_level == self.pins_.dir_level_forward[wheel.index] ? 1 : -1;
    if (!self.enabled()) ++counter.steps_while_disabled;
    if (!had_edge) counter.first_edge_cycle = now;
    counter.last_edge_cycle = now;
    ++counter.rising_edges;
    self.edges_.push_back({now, self.positions()});
  }
  wheel.step_level = level;
  wheel.step_changed = now;
}

void StepperPinDecoder::on_dir(avr_irq_t*, std::uint32_t value, void* param) {
  auto& wheel = *static_cast<Wheel*>(param);
  const int level = value ? 1 : 0;
  if (level == wheel.dir_level) return;
  wheel.dir_level = level;
  wheel.dir_changed = wheel.owner->machine_.cycle();
}

void StepperPinDecoder::on_enable(avr_irq_t*, std::uint32_t value, void* param) {
  auto& self = *static_cast<StepperPinDecoder*>(param);
  const int level = value ? 1 : 0;
  if (self.enable_level_ == 1 && level == 0) self.switch_on_ = {self.machine_.cycle(), self.positions()};
  self.enable_level_ = level;
}

// ------------------------------------------------------------------ DC motor

HighTimeMeter::HighTimeMeter(AvrMachine& machine, const AvrPin& pin)
    : machine_(machine), window_start_(machine.cycle()), last_change_(machine.cycle()) {
  machine_.on_pin(pin, on_change, this);
}

void HighTimeMeter::on_change(avr_irq_t*, std::uint32_t value, void* param) {
  auto& self = *static_cast<HighTimeMeter*>(param);
  const int level = value ? 1 : 0;
  if (level == self.level_) return;
  const std::uint64_t now = self.machine_.cycle();
  if (self.level_) self.high_cycles_ += now - self.last_change_;
  self.last_change_ = now;
  self.level_ = level;
}

double HighTimeMeter::take_fraction() {
  const std::uint64_t now = machine_.cycle();
  if (level_) high_cycles_ += now - last_change_;
  last_change_ = now;
  const std::uint64_t window = now - window_start_;
  const double fraction = window ? static_cast<double>(high_cycles_) / static_cast<double>(window) : level_;
  high_cycles_ = 0;
  window_start_ = now;
  return fraction;
}

PinLevel::PinLevel(AvrMachine& machine, const AvrPin& pin, int initial) : level_(initial) {
  machine.on_pin(pin, on_change, this);
}

void PinLevel::on_change(avr_irq_t*, std::uint32_t value, void* param) {
  static_cast<PinLevel*>(param)->level_ = value ? 1 : 0;
}

namespace {
// ATmega328P data-space addresses and bits of Timer0.
constexpr std::uint16_t kTccr0a = 0x44, kTccr0b = 0x45, kOcr0a = 0x47, kOcr0b = 0x48;
constexpr std::uint8_t kWgm00 = 1 << 0, kWgm01 = 1 << 1, kWgm02 = 1 << 3;
constexpr std::uint8_t kCom0b0 = 1 << 4, kCom0b1 = 1 << 5, kCom0a0 = 1 << 6, kCom0a1 = 1 << 7;
}  // namespace

PwmDutyMeter::PwmDutyMeter(AvrMachine& machine, const AvrPin& pin)
    : machine_(machine), pin_(machine, pin), window_start_(machine.cycle()), last_(machine.cycle()) {
  if (pin.port == 'D' && pin.bit == 6) ocr_address_ = kOcr0a, com_bit1_ = kCom0a1;
  if (pin.port == 'D' && pin.bit == 5) ocr_address_ = kOcr0b, com_bit1_ = kCom0b1;
  if (!ocr_address_) return;
  // Wrap simavr's own OCR0x handler, which still keeps the register.
  auto& w = machine_.avr()->io[AVR_DATA_TO_IO(ocr_address_)].w;
  simavr_write_ = w.c;
  simavr_param_ = w.param;
  w.c = write_ocr;
  w.param = this;
}

bool PwmDutyMeter::phase_correct() const {
  if (!ocr_address_) return false;
  const std::uint8_t* d = machine_.avr()->data;
  const std::uint8_t com0 = com_bit1_ == kCom0a1 ? kCom0a0 : kCom0b0;
  const bool mode1 = (d[kTccr0a] & (kWgm00 | kWgm01)) == kWgm00 && !(d[kTccr0b] & kWgm02);
  return mode1 && (d[kTccr0a] & com_bit1_) && !(d[kTccr0a] & com0);
}

double PwmDutyMeter::register_duty() const {
  return phase_correct() ? machine_.avr()->data[ocr_address_] / 255.0 : 0.0;
}

void PwmDutyMeter::integrate_to(std::uint64_t now) {
  duty_cycles_ += register_duty() * static_cast<double>(now - last_);
  last_ = now;
}

void PwmDutyMeter::write_ocr(avr_t* avr, avr_io_addr_t address, std::uint8_t value, void* param) {
  auto& self = *static_cast<PwmDutyMeter*>(param);
  self.integrate_to(self.machine_.cycle());
  if (self.simavr_write_) {
    self.simavr_write_(avr, address, value, self.simavr_param_);
  } else {
    avr->data[address] = value;
  }
}

double PwmDutyMeter::take_fraction() {
  const std::uint64_t now = machine_.cycle();
  const double pin_fraction = pin_.take_fraction();
  if (!phase_correct()) {
    window_start_ = last_ = now;
    duty_cycles_ = 0;
    return pin_fraction;
  }
  integrate_to(now);
  const std::uint64_t window = now - window_start_;
  const double fraction = window ? duty_cycles_ / static_cast<double>(window) : register_duty();
  window_start_ = now;
  duty_cycles_ = 0;
  return fraction;
}

DcPinDecoder::DcPinDecoder(AvrMachine& machine, const DcPins& pins) {
  for (int i = 0; i < 2; ++i) {
    pwm_[i] = std::make_unique<PwmDutyMeter>(machine, pins.pwm[i]);
    in1_[i] = std::make_unique<PinLevel>(machine, pins.in1[i], 0);
    in2_[i] = std::make_unique<PinLevel>(machine, pins.in2[i], 0);
  }
  standby_ = std::make_unique<PinLevel>(machine, pins.standby, 0);  // pulled down on the carrier: off
}

std::array<double, 2> DcPinDecoder::take_duty() {
  std::array<double, 2> duty{};
  for (int i = 0; i < 2; ++i) {
    const double fraction = pwm_[i]->take_fraction();
    const int in1 = in1_[i]->level(), in2 = in2_[i]->level();
    const double sign = (in1 && !in2) ? 1.0 : (!in1 && in2) ? -1.0 : 0.0;
    duty[i] = enabled() ? sign * fraction : 0.0;
  }
  return duty;
}

// ------------------------------------------------------------------ encoder

EncoderLines::EncoderLines(AvrMachine& machine, const AvrPin& a, const AvrPin& b) : machine_(machine), a_(a), b_(b) {
  put(0);
}

// Gray code: forward A leads B.
void EncoderLines::put(long position) {
  static constexpr int kA[4] = {0, 1, 1, 0};
  static constexpr int kB[4] = {0, 0, 1, 1};
  const int phase = static_cast<int>(((position % 4) + 4) % 4);
  machine_.drive_pin(a_, kA[phase]);
  machine_.drive_pin(b_, kB[phase]);
}

void EncoderLines::emit_towards(long counts, std::uint64_t over_cycles) {
  target_ = counts;
  const long edges = std::labs(target_ - emitted_);
  if (edges == 0) return;
  spacing_ = std::max<std::uint64_t>(1, over_cycles / static_cast<std::uint64_t>(edges));
  machine_.at_cycle(machine_.cycle() + spacing_, on_timer, this);
}

avr_cycle_count_t EncoderLines::on_timer(avr_t*, avr_cycle_count_t when, void* param) {
  auto& self = *static_cast<EncoderLines*>(param);
  if (self.emitted_ == self.target_) return 0;
  self.emitted_ += self.target_ > self.emitted_ ? 1 : -1;
  self.put(self.emitted_);
  return self.emitted_ == self.target_ ? 0 : when + self.spacing_;
}

// ------------------------------------------------------------------ debug pin

DebugPinMeter::DebugPinMeter(AvrMachine& machine, const AvrPin& pin, DebugPinStats& stats)
    : machine_(machine), stats_(stats) {
  machine_.on_pin(pin, on_change, this);
}

void DebugPinMeter::on_change(avr_irq_t*, std::uint32_t value, void* param) {
  auto& self = *static_cast<DebugPinMeter*>(param);
  const int level = value ? 1 : 0;
  if (level == self.level_) return;
  self.level_ = level;
  const std::uint64_t now = self.machine_.cycle();
  DebugPinStats& s = self.stats_;
  if (level) {
    if (self.has_risen_) {
      const std::uint64_t period = now - self.rose_;
      s.min_period_cycles = s.min_period_cycles ? std::min(s.min_period_cycles, period) : period;
      s.max_period_cycles = std::max(s.max_period_cycles, period);
    }
    self.rose_ = now;
    self.has_risen_ = true;
  } else if (self.has_risen_) {
    const std::uint64_t high = now - self.rose_;
    ++s.pulses;
    s.min_high_cycles = s.pulses == 1 ? high : std::min(s.min_high_cycles, high);
    s.max_high_cycles = std::max(s.max_high_cycles, high);
    self.high_sum_ += static_cast<double>(high);
    s.mean_high_cycles = self.high_sum_ / static_cast<double>(s.pulses);
  }
}

}  // namespace upright::board
