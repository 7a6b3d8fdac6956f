// The lock-step loop: run the AVR for one window, hand what its pins did to
// the plant, step the plant to the end of the window, feed the sensor. A
// stepper plant is also stepped at each STEP rising edge in the window, its
// field held at the count between edges (the A4988's staircase).
#include "upright/pil_board.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <optional>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

#include <simavr/avr_adc.h>
#include <simavr/avr_twi.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_io.h>
#include <simavr/sim_vcd_file.h>

#include "avr_machine.hpp"
#include "controller_tracer.hpp"
#include "function_profiler.hpp"
#include "virtual_parts.hpp"
#include "storage/wiring_marker.hpp"
#include "upright/config_id.hpp"

namespace upright {

using board::AvrMachine;

double StepCounter::mean_rate_hz(double clock_hz) const {
  if (rising_edges < 2 || last_edge_cycle == first_edge_cycle) return 0;
  return static_cast<double>(rising_edges - 1) * clock_hz / static_cast<double>(last_edge_cycle - first_edge_cycle);
}


class PilBoard::Impl {
 public:
  Impl(const RobotSpec& spec, const std::string& elf_path, const PilOptions& options);
  ~Impl();

  bool run_until(double time_s);
  void queue_bytes(double at_s, const std::vector<std::uint8_t>& bytes);
  void set_sensor_faults(const Mpu6050Faults& faults) { twi_->set_faults(faults); }
  PilRun finish();

  double now_s() const { return machine_.seconds(machine_.cycle()); }

  RobotSpec spec_;
  PilOptions options_;
  PilRun record_;
  AvrMachine machine_;
  Plant plant_;
  Mpu6050 chip_;
  ImuKinematics truth_;  // as the chip senses it: the plant's, through the mounting (BoardPins)
  ImuKinematics sensed_truth() const { return mounted(plant_.imu_kinematics(), options_.pins.imu_mounting); }
  std::unique_ptr<board::TwiMpu6050> twi_;
  std::unique_ptr<board::StepperPinDecoder> stepper_;
  std::unique_ptr<board::DcPinDecoder> dc_;
  std::array<std::unique_ptr<board::EncoderLines>, 2> encoders_;
  std::unique_ptr<board::DebugPinMeter> debug_;
  std::unique_ptr<board::UartLink> uart_;
  avr_irq_t* battery_irq_ = nullptr;
  std::unique_ptr<avr_vcd_t> vcd_;
  std::unique_ptr<board::FunctionProfiler> profiler_;
  std::unique_ptr<board::ControllerTracer> tracer_;

  // The hand (PilOptions::hand): while held_, the plant waits at rest; once
  // let go, the plant's clock starts at plant_offset_s_ of AVR time and its
  // microstep zero is the count at that instant.
  bool held_ = false;
  double plant_offset_s_ = 0;
  std::array<long, 2> step_offset_{};
  std::array<double, 2> last_duty_{};  // DC: what the bridge gave over the last window
  std::array<long, 2> field_counts_{}; // stepper: the drivers' counts after the last edge handed on
  double pending_push_N_s_ = 0;        // spread over the next window the plant runs
  ImuKinematics held_truth_;

  std::uint64_t window_cycles_ = 0;
  std::uint64_t windows_done_ = 0;
  std::size_t next_fault_ = 0;
  std::size_t next_battery_ = 0;
  bool stopped_ = false;
  std::chrono::steady_clock::duration wall_{};
  std::clock_t cpu_ticks_ = 0;
  // Pacing::wall_clock: the wall-clock instant of AVR time 0, set at the first window.
  std::optional<std::chrono::steady_clock::time_point> paced_from_;

 private:
  bool is_stepper() const { return spec_.actuator.type == ActuatorType::stepper; }
  void set_battery(double volts);
  void apply_events(double window_start_s, double window_end_s);
  void run_window();
  StepResult step_plant(double end_s);
  StepResult step_stepper_plant(double end_s);
  void push_over(double from_s, double to_s, double window_s);
  double let_go_s(double end_s) const;
  void hold_window(double end_s);
  void release(double at_s);
  bool drivers_enabled() const;
  void record_sample();
  void open_vcd();
  void queue_script();
  void pace(double avr_time_s);
  void drop_byte_logs();
};

namespace {

Mpu6050Params chip_params(const RobotSpec& spec, std::uint64_t seed) {
  return Mpu6050Params::from_spec(spec.imu, seed);
}

// Held still at `tilt_rad` (forward positive): the sensor feels gravity only.
ImuKinematics held_still(double tilt_rad) {
  ImuKinematics k;
  k.specific_force_m_s2 = {-standard_gravity_m_s2 * std::sin(tilt_rad), 0.0, standard_gravity_m_s2 * std::cos(tilt_rad)};
  k.angular_rate_rad_s = {0, 0, 0};
  return k;
}

// A stepper on the floor is stepped edge to edge (upright::pulse_driven); on
// the stand the body is clamped, the sensor still, and Euler keeps the board
// faster than real time with both wheels at the top step rate.
PlantOptions plant_options(const RobotSpec& spec, const PlantOptions& options) {
  const bool stepper = spec.actuator.type == ActuatorType::stepper;
  return stepper && options.mount == Mount::floor ? pulse_driven(options) : options;
}

// The EEPROM as storage/record.hpp's byte store, from an area's start.
struct EepromImageStore {
  std::vector<std::uint8_t>& image;
  std::size_t area;
  std::uint8_t read(std::uint16_t address) const { return image.at(area + address); }
  void write(std::uint16_t address, std::uint8_t value) { image.at(area + address) = value; }
};

// The firmware keeps the marker as the last member of g_eeprom
// (firmware/drivers/eeprom_store.hpp); an ELF without that symbol (a
// bootloader, an older firmware) is left as it is.
void put_wiring_marker(AvrMachine& machine, const RobotSpec& spec, const std::string& elf_path) {
  constexpr std::uint32_t kEepromSpace = 0x810000;  // avr-gcc's address of EEPROM byte 0
  for (const board::ElfSymbol& s : board::read_elf_objects(elf_path)) {
    if (s.name != "upright::fw::g_eeprom" || s.address < kEepromSpace) continue;
    std::vector<std::uint8_t> image = machine.eeprom();
    EepromImageStore store{image, s.address - kEepromSpace + s.size - fw::kWiringMarkerBytes};
    fw::store_wiring_marker(store, static_cast<std::uint16_t>(spec_config_id(spec)));
    machine.set_eeprom(image);
  }
}

}  // namespace

PilBoard::Impl::Impl(const RobotSpec& spec, const std::string& elf_path, const PilOptions& options)
    : spec_(spec),
      options_(options),
      machine_(elf_path, spec.mcu.clock_hz, spec.battery.adc_reference_V, options.eeprom_image),
      plant_(spec, plant_options(spec, options.plant)),
      chip_(chip_params(spec, options.sensor_seed)) {
  if (!(options_.lockstep_period_s > 0) || options_.lockstep_period_s > 1e-3)
    throw std::invalid_argument("PIL board: the lock-step period must be in (0, 1 ms]");
  window_cycles_ = static_cast<std::uint64_t>(std::llround(options_.lockstep_period_s * spec.mcu.clock_hz));
  if (options_.eeprom_image.empty() && options_.wiring_marker == WiringMarker::stored)
    put_wiring_marker(machine_, spec, elf_path);

  PlantPoint start;
  start.tilt_rad = options_.initial_tilt_rad;
  plant_.reset(start);
  held_ = options_.hand.hold;
  held_truth_ = mounted(held_still(options_.initial_tilt_rad), options_.pins.imu_mounting);
  truth_ = held_ ? held_truth_ : sensed_truth();
  if (held_) record_.released_at_s = -1;
  chip_.advance_to(0, truth_);

  twi_ = std::make_unique<board::TwiMpu6050>(machine_, chip_, options_.pins.sda, [this] { return truth_; },
                                             record_.twi, record_.counters);
  if (is_stepper()) {
    stepper_ = std::make_unique<board::StepperPinDecoder>(machine_, options_.pins.stepper, record_.counters);
  } else {
    dc_ = std::make_unique<board::DcPinDecoder>(machine_, options_.pins.dc);
    for (int w = 0; w < 2; ++w)
      encoders_[w] = std::make_unique<board::EncoderLines>(machine_, options_.pins.dc.encoder_a[w],
                                                           options_.pins.dc.encoder_b[w]);
  }
  // In the DC build D7 carries an encoder line: no debug pin there.
  bool debug_free = options_.pins.debug.connected();
  for (int w = 0; w < 2 && dc_; ++w)
    for (const AvrPin& line : {options_.pins.dc.encoder_a[w], options_.pins.dc.encoder_b[w]})
      if (line.port == options_.pins.debug.port && line.bit == options_.pins.debug.bit) debug_free = false;
  if (debug_free)
    debug_ = std::make_unique<board::DebugPinMeter>(machine_, options_.pins.debug, record_.counters.debug_pin);
  uart_ = std::make_unique<board::UartLink>(machine_, spec.link.baud, record_, options_.link_lost);
  if (options_.pty) record_.pty_path = uart_->open_pty();

  battery_irq_ = avr_io_getirq(machine_.avr(), AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + options_.pins.battery_adc_channel);
  set_battery(options_.battery_V.value_or(spec.battery.nominal_V));

  queue_script();
  if (!options_.vcd_path.empty()) open_vcd();
  if (!options_.profile_functions.empty())
    profiler_ = std::make_unique<board::FunctionProfiler>(elf_path, options_.profile_functions, record_.profiles);
  if (!options_.trace_controller_namespace.empty())
    tracer_ = std::make_unique<board::ControllerTracer>(elf_path, options_.trace_controller_namespace,
                                                        record_.controller_trace, [this] { return now_s(); });
  if (profiler_ || tracer_)
    machine_.set_instruction_hook(
        [](const avr_t* avr, void* p) {
          Impl& board = *static_cast<Impl*>(p);
          if (board.profiler_) board.profiler_->after_instruction(avr);
          if (board.tracer_) board.tracer_->after_instruction(avr);
        },
        this);
}

PilBoard::Impl::~Impl() {
  if (vcd_) {
    avr_vcd_stop(vcd_.get());
    avr_vcd_close(vcd_.get());
  }
}

void PilBoard::Impl::queue_bytes(double at_s, const std::vector<std::uint8_t>& bytes) {
  const auto at_cycle = static_cast<std::uint64_t>(std::llround(std::max(0.0, at_s) * machine_.clock_hz()));
  for (std::uint8_t b : bytes) uart_->queue(at_cycle, b);
}

void PilBoard::Impl::queue_script() {
  for (const RcFrame& frame : options_.drive) queue_bytes(frame.at_s, msp_set_raw_rc(frame.channels));
  for (const UartBurst& burst : options_.uart) queue_bytes(burst.at_s, burst.bytes);
  const double byte_s = machine_.seconds(uart_->byte_cycles());
  for (const RandomBytes& noise : options_.random_bytes) {
    std::mt19937_64 engine(noise.seed);
    const auto count = static_cast<long>(std::floor((noise.window.to_s - noise.window.from_s) / byte_s));
    for (long i = 0; i < count; ++i)
      queue_bytes(noise.window.from_s + i * byte_s, {static_cast<std::uint8_t>(engine() & 0xFF)});
  }
}

void PilBoard::Impl::set_battery(double volts) {
  // The divider scales the pack to the ADC pin; simavr takes millivolts.
  const double pin_V = volts / spec_.battery.adc_divider_ratio;
  avr_raise_irq(battery_irq_, static_cast<std::uint32_t>(std::lround(std::max(0.0, pin_V) * 1000.0)));
}

void PilBoard::Impl::apply_events(double window_start_s, double window_end_s) {
  while (next_fault_ < options_.sensor_faults.size() && options_.sensor_faults[next_fault_].at_s < window_end_s)
    twi_->set_faults(options_.sensor_faults[next_fault_++].faults);
  while (next_battery_ < options_.battery.size() && options_.battery[next_battery_].at_s < window_end_s)
    set_battery(options_.battery[next_battery_++].voltage_V);
  if (options_.push_N_s != 0 && options_.push_at_s >= window_start_s && options_.push_at_s < window_end_s)
    pending_push_N_s_ += options_.push_N_s;
}

void PilBoard::Impl::run_window() {
  const std::uint64_t end_cycle = (windows_done_ + 1) * window_cycles_;
  const double start_s = machine_.seconds(windows_done_ * window_cycles_);
  const double end_s = machine_.seconds(end_cycle);
  apply_events(start_s, end_s);
  uart_->poll_pty();
  if (!machine_.run_to(end_cycle)) {
    stopped_ = true;
    record_.stop_reason = machine_.state_name();
    return;
  }

  if (held_) {
    // Let go inside the window: the plant runs from that instant to its end.
    const double let_go = let_go_s(end_s);
    if (let_go < 0 || let_go > end_s - 1e-9) {
      hold_window(end_s);
      return;
    }
    release(let_go);
  }
  const StepResult step = step_plant(end_s);
  truth_ = sensed_truth();
  twi_->advance_to(end_s, truth_);
  if (dc_)
    for (int w = 0; w < 2; ++w) encoders_[w]->emit_towards(plant_.encoder_counts(w), window_cycles_);
  ++windows_done_;
  record_sample();
  if (step.fallen && !record_.fallen) {
    record_.fallen = true;
    record_.fallen_at_s = end_s;
    if (options_.stop_when_fallen) {
      stopped_ = true;
      record_.stop_reason = "fallen";
    }
  }
}

// The plant from its time to the window's end (AVR time `end_s`).
StepResult PilBoard::Impl::step_plant(double end_s) {
  if (stepper_) return step_stepper_plant(end_s);
  PlantInputs inputs;
  if (dc_) inputs.duty = last_duty_ = dc_->take_duty();
  if (pending_push_N_s_ != 0) plant_.push_next_interval(pending_push_N_s_);
  pending_push_N_s_ = 0;
  return plant_.step_to(end_s - plant_offset_s_, inputs);
}

// A window's share of the push, for the part [from_s, to_s) of it.
void PilBoard::Impl::push_over(double from_s, double to_s, double window_s) {
  if (pending_push_N_s_ != 0) plant_.push_next_interval(pending_push_N_s_ * (to_s - from_s) / window_s);
}

// The field as the drivers make it: at each STEP rising edge it jumps to the
// new count and stays there until the next edge, so the plant is stepped
// edge to edge with the count held. Edges before the plant's time (in the
// hand) only move the count; an edge the core ran past the window's end (an
// instruction's overshoot) waits for the next window.
StepResult PilBoard::Impl::step_stepper_plant(double end_s) {
  const double from_s = plant_.time_s();
  const double to_s = end_s - plant_offset_s_;
  const std::uint64_t end_cycle = (windows_done_ + 1) * window_cycles_;
  StepResult result{from_s, plant_.fallen()};
  auto hold_to = [&](double t_s) {
    if (!(t_s > plant_.time_s() + 1e-12)) return;
    push_over(plant_.time_s(), t_s, to_s - from_s);
    PlantInputs inputs;
    inputs.microstep_hold = std::array<long, 2>{field_counts_[0] - step_offset_[0], field_counts_[1] - step_offset_[1]};
    result = plant_.step_to(t_s, inputs);
  };
  const auto& edges = stepper_->edges();
  std::size_t handed = 0;
  for (; handed < edges.size() && edges[handed].cycle <= end_cycle; ++handed) {
    hold_to(machine_.seconds(edges[handed].cycle) - plant_offset_s_);
    field_counts_ = edges[handed].positions;
  }
  hold_to(to_s);
  stepper_->drop_edges(handed);
  pending_push_N_s_ = 0;
  return result;
}

bool PilBoard::Impl::drivers_enabled() const {
  return stepper_ ? stepper_->enabled() : dc_ && dc_->enabled();
}

// When the hand lets go, if within the window ending at `end_s` (negative:
// still held). The stepper's switch-on edge is timed to the cycle, so the
// robot is let go at the instant its motors come on; the DC driver's standby
// pin and the hand's own deadline count at the window's end.
double PilBoard::Impl::let_go_s(double end_s) const {
  if (stepper_) {
    if (stepper_->switched_on()) return std::min(machine_.seconds(stepper_->last_switch_on().cycle), end_s);
  } else if (drivers_enabled()) {
    return end_s;
  }
  return end_s >= options_.hand.release_at_s - 1e-12 ? end_s : -1;
}

// The robot in the hand: the sensor runs on gravity, pulses move nothing.
void PilBoard::Impl::hold_window(double end_s) {
  if (dc_) last_duty_ = dc_->take_duty();
  if (stepper_) {
    field_counts_ = stepper_->positions();
    stepper_->drop_edges(stepper_->edges().size());
  }
  truth_ = held_truth_;
  twi_->advance_to(end_s, truth_);
  ++windows_done_;
  if (let_go_s(end_s) >= 0) release(end_s);
  record_sample();
}

// Lets go at `at_s`: the plant starts from rest at the held tilt, its wheels
// at the positions the drivers held then.
void PilBoard::Impl::release(double at_s) {
  held_ = false;
  record_.released_at_s = at_s;
  plant_offset_s_ = at_s;
  if (stepper_) {
    step_offset_ = stepper_->switched_on() ? stepper_->last_switch_on().positions : stepper_->positions();
  }
  truth_ = sensed_truth();
}

void PilBoard::Impl::record_sample() {
  PilSample s;
  s.avr_time_s = now_s();
  s.plant_time_s = plant_.time_s() + plant_offset_s_;
  s.held = held_;
  s.tilt_rad = plant_.tilt_rad();
  s.tilt_rate_rad_s = plant_.tilt_rate_rad_s();
  for (int w = 0; w < 2; ++w) {
    s.wheel_rad[w] = plant_.wheel_angle_rad(w);
    s.wheel_rate_rad_s[w] = plant_.wheel_rate_rad_s(w);
    if (encoders_[w]) s.encoder_counts[w] = encoders_[w]->emitted();
    s.duty[w] = last_duty_[w];
  }
  if (stepper_) {
    s.microsteps = stepper_->positions();
    for (int w = 0; w < 2; ++w) s.microsteps[w] -= step_offset_[w];
    s.drivers_enabled = stepper_->enabled();
  }
  if (dc_) s.drivers_enabled = dc_->enabled();
  record_.trajectory.push_back(s);
}

// A board faster than the wall clock waits at the end of each window, so a
// ground station sees the link's replies in real time. One that falls
// behind (a slow host, a stalled process) by more than kPacingSlack runs
// on from where it is instead of racing to catch up, which would bunch
// the replies of the lost time together.
void PilBoard::Impl::pace(double avr_time_s) {
  using Clock = std::chrono::steady_clock;
  constexpr std::chrono::milliseconds kPacingSlack{100};
  const Clock::time_point now = Clock::now();
  const auto avr_time = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(avr_time_s));
  if (!paced_from_ || now - (*paced_from_ + avr_time) > kPacingSlack) paced_from_ = now - avr_time;
  const Clock::time_point due = *paced_from_ + avr_time;
  if (due > now) std::this_thread::sleep_until(due);
}

// Between windows no I2C transaction is being logged but the last, which a
// START in the previous window may have left open: it stays.
void PilBoard::Impl::drop_byte_logs() {
  record_.uart_rx.clear();
  record_.uart_tx.clear();
  if (record_.twi.size() > 1) record_.twi.erase(record_.twi.begin(), record_.twi.end() - 1);
}

bool PilBoard::Impl::run_until(double time_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  // A time beyond any run (e.g. infinity: until stopped) saturates instead of overflowing the cast.
  const double target_cycles = std::max(0.0, time_s * machine_.clock_hz());
  const std::uint64_t target =
      target_cycles >= 9e18 ? UINT64_MAX : static_cast<std::uint64_t>(std::llround(target_cycles));
  while (!stopped_ && windows_done_ * window_cycles_ < target) {
    if (options_.stop_request && options_.stop_request->load()) {
      stopped_ = true;
      record_.stop_reason = "interrupted";
      break;
    }
    run_window();
    if (options_.byte_logs == ByteLogs::dropped) drop_byte_logs();
    if (options_.pacing == Pacing::wall_clock) pace(now_s());
  }
  wall_ += std::chrono::steady_clock::now() - wall_start;
  cpu_ticks_ += std::clock() - cpu_start;
  return !stopped_;
}

void PilBoard::Impl::open_vcd() {
  vcd_ = std::make_unique<avr_vcd_t>();
  avr_t* avr = machine_.avr();
  if (avr_vcd_init(avr, options_.vcd_path.c_str(), vcd_.get(), 1000) != 0)
    throw std::runtime_error("PIL board: cannot write VCD '" + options_.vcd_path + "'");
  auto pin = [&](const AvrPin& p, const char* name) {
    if (p.connected()) avr_vcd_add_signal(vcd_.get(), machine_.pin_irq(p), 1, name);
  };
  if (is_stepper()) {
    const StepperPins& s = options_.pins.stepper;
    pin(s.step[0], "step_left");
    pin(s.dir[0], "dir_left");
    pin(s.step[1], "step_right");
    pin(s.dir[1], "dir_right");
    pin(s.enable, "enable_n");
  } else {
    const DcPins& d = options_.pins.dc;
    pin(d.pwm[0], "pwm_left");
    pin(d.pwm[1], "pwm_right");
    pin(d.encoder_a[0], "enc_left_a");
    pin(d.encoder_b[0], "enc_left_b");
    pin(d.encoder_a[1], "enc_right_a");
    pin(d.encoder_b[1], "enc_right_b");
    pin(d.standby, "standby");
  }
  pin(options_.pins.debug, "debug");
  avr_vcd_add_signal(vcd_.get(), avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_STATUS), 8, "twsr");
  avr_vcd_add_signal(vcd_.get(), avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), 8, "uart_tx");
  avr_vcd_add_signal(vcd_.get(), avr_io_getirq(avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), 8, "uart_rx");
  avr_vcd_start(vcd_.get());
}

PilRun PilBoard::Impl::finish() {
  if (vcd_) {
    avr_vcd_stop(vcd_.get());
    avr_vcd_close(vcd_.get());
    vcd_.reset();
  }
  if (record_.stop_reason.empty()) record_.stop_reason = "time";
  record_.counters.cycles = machine_.cycle();
  record_.counters.sleep_cycles = machine_.sleep_cycles();
  record_.simulated_s = now_s();
  record_.wall_s = std::chrono::duration<double>(wall_).count();
  record_.speed_ratio = record_.wall_s > 0 ? record_.simulated_s / record_.wall_s : 0;
  record_.cpu_s = static_cast<double>(cpu_ticks_) / CLOCKS_PER_SEC;
  return record_;
}

// ------------------------------------------------------------------ PilBoard

PilBoard::PilBoard(const RobotSpec& spec, const std::string& elf_path, const PilOptions& options)
    : impl_(std::make_unique<Impl>(spec, elf_path, options)) {}
PilBoard::~PilBoard() = default;

bool PilBoard::run_until(double time_s) { return impl_->run_until(time_s); }
void PilBoard::send(const std::vector<std::uint8_t>& bytes) { impl_->queue_bytes(impl_->now_s(), bytes); }
void PilBoard::send_rc(const std::array<std::uint16_t, 8>& channels) { send(msp_set_raw_rc(channels)); }
void PilBoard::set_sensor_faults(const Mpu6050Faults& faults) { impl_->set_sensor_faults(faults); }
double PilBoard::time_s() const { return impl_->now_s(); }
bool PilBoard::stopped() const { return impl_->stopped_; }
const PilRun& PilBoard::record() const { return impl_->record_; }
std::vector<PilSample> PilBoard::take_samples() {
  std::vector<PilSample> samples;
  samples.swap(impl_->record_.trajectory);
  return samples;
}
PilRun PilBoard::finish() { return impl_->finish(); }
const Mpu6050& PilBoard::sensor() const { return impl_->chip_; }
const Plant& PilBoard::plant() const { return impl_->plant_; }
std::uint64_t PilBoard::cycle() const { return impl_->machine_.cycle(); }
std::uint64_t PilBoard::sleep_cycles() const { return impl_->machine_.sleep_cycles(); }
std::vector<std::uint8_t> PilBoard::eeprom_image() const { return impl_->machine_.eeprom(); }

PilRun run_pil(const RobotSpec& spec, const std::string& elf_path, const PilOptions& options) {
  PilBoard board(spec, elf_path, options);
  board.run_until(options.seconds);
  return board.finish();
}

}  // namespace upright
