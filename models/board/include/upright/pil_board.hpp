// The PIL board: a firmware ELF on simavr's ATmega328P, wired to the
// Simbody robot through virtual parts, all in one clock.
//
//   firmware ELF --simavr ATmega328P @ spec.mcu.clock_hz-----------------+
//     TWI  <-> MPU6050 model (upright/mpu6050.hpp) at spec.imu.i2c_address|
//     PORT -> A4988 STEP/DIR/ENABLE decoder -> counted microsteps ------+  |
//     PORT -> TB6612 PWM/IN1/IN2 high-time -> duty ---------------------+  |
//     PORT <- quadrature encoder lines <- plant wheel angles           |  |
//     UART <-> HC-05: scripted bytes at spec.link.baud, TX collected,  |  |
//              optionally a pty for a real ground station              |  |
//     ADC  <- battery voltage / spec.battery.adc_divider_ratio         |  |
//   Plant (upright/plant.hpp) <-----------------------------------------+  |
//     stepped to every STEP rising edge of either wheel (its AVR cycle)   |
//     and to the end of every lock-step window (1 ms of AVR time), the    |
//     rotor field held at the count between edges (the A4988 moves its    |
//     currents to the next microstep at the edge: a staircase); its IMU   |
//     kinematics at the window's end then feed the MPU6050 model, which   |
//     is also advanced to the AVR time of every I2C start (inputs held    |
//     from the window's end: at most one window stale, under the DLPF's   |
//     delay).                                                             |
//
// Fidelity notes (simavr 1.6): TWI bytes take a fixed 9 us whatever TWBR
// says, and TWSR after SLA+W reads 0x28/0x30 instead of 0x18/0x20; simavr
// never clears TWINT when the firmware writes one to it (the board does, so
// drivers that poll TWINT work as on the chip); the UART
// receiver delivers one byte per 11 bit times of the firmware's UBRR (it
// counts a parity bit) from a 64-byte FIFO, so a flood faster than that
// backs up there instead of overrunning a 2-byte FIFO as the chip would; the
// ADC scales by 1023/Vref. TX bytes are time-stamped at the UDR write.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "upright/board_pins.hpp"
#include "upright/controller_harness.hpp"
#include "upright/mpu6050.hpp"
#include "upright/plant.hpp"
#include "upright/spec.hpp"

namespace upright {

// ---------------------------------------------------------------- the script

struct RcFrame {          // one MSP SET_RAW_RC (200) request, as EZ-GUI sends it
  double at_s = 0;
  std::array<std::uint16_t, 8> channels{{1500, 1500, 1500, 1500, 1500, 1500, 1500, 1500}};  // roll, pitch, yaw, throttle, aux1..4
};

struct UartBurst {        // raw bytes to the AVR, back to back from at_s
  double at_s = 0;
  std::vector<std::uint8_t> bytes;
};

struct TimeWindow {
  double from_s = 0;
  double to_s = 0;
  bool contains(double t) const { return t >= from_s && t < to_s; }
};

struct RandomBytes {      // line noise: uniformly random bytes at full baud
  TimeWindow window;
  std::uint64_t seed = 1;
};

struct SensorFaultEvent { // from at_s on, the chip has these faults
  double at_s = 0;
  Mpu6050Faults faults;
};

struct BatteryEvent {     // from at_s on, the pack is at voltage_V
  double at_s = 0;
  double voltage_V = 0;
};

// A hand holds the robot still at PilOptions::initial_tilt_rad while the
// firmware boots and calibrates its gyro, as a user does, and lets go once
// the firmware has enabled the motor drivers (it armed), or at release_at_s
// if that comes first. While held the plant is not stepped; the MPU6050
// senses gravity only. The plant starts at the release instant from rest at
// the initial tilt, with the step counts of the held time as its zero.
struct Hand {
  bool hold = false;
  double release_at_s = 1e9;          // at the latest
};

// The wiring self-test's pass marker (firmware/storage/wiring_marker.hpp)
// when PilOptions::eeprom_image is empty.
enum class WiringMarker {
  stored,  // the ELF's .eeprom with the marker for this spec: a robot whose wiring was tested once
  absent,  // the ELF's .eeprom alone: the first boot after a flash, the self-test runs
};

// How the board's AVR clock relates to the wall clock.
enum class Pacing {
  as_fast_as_possible,  // tests, campaigns
  wall_clock,           // a ground station on the pty: one AVR second per wall second at most
};

// What the board keeps of the link and the bus in PilRun (the counters count
// either way).
enum class ByteLogs {
  kept,     // uart_rx, uart_tx and twi hold the whole run: tests read them
  dropped,  // emptied at every window: a session of hours on the pty (msp_replies stay)
};

struct PilOptions {
  double seconds = 1;
  double initial_tilt_rad = 0;
  Hand hand;
  double push_N_s = 0;                 // horizontal impulse on the body at its CoM
  double push_at_s = 0;
  std::vector<RcFrame> drive;
  std::vector<UartBurst> uart;         // MSP requests, malformed frames, test commands
  std::vector<RandomBytes> random_bytes;
  std::vector<TimeWindow> link_lost;   // bytes due to reach the AVR in these windows are lost
  std::vector<SensorFaultEvent> sensor_faults;
  std::optional<double> battery_V;     // at start; default spec.battery.nominal_V
  std::vector<BatteryEvent> battery;
  PlantOptions plant;
  std::uint64_t sensor_seed = 1;
  BoardPins pins;
  double lockstep_period_s = 1e-3;     // the plant is stepped at least this often
  bool stop_when_fallen = true;
  std::string vcd_path;                // GTKWave trace of the board's pins; empty: none
  bool pty = false;                    // connect the UART to a pseudo-terminal too
  Pacing pacing = Pacing::as_fast_as_possible;
  // Checked at every lock-step window: once it reads true the run stops
  // ("interrupted"), e.g. set by a SIGINT handler. Null: never.
  const std::atomic<bool>* stop_request = nullptr;
  ByteLogs byte_logs = ByteLogs::kept;
  // The EEPROM at power-on: empty, the ELF's .eeprom section (a fresh
  // flash); else a previous board's eeprom_image() (a power cycle).
  std::vector<std::uint8_t> eeprom_image;
  WiringMarker wiring_marker = WiringMarker::stored;
  // Firmware functions to time exactly (demangled names without arguments,
  // e.g. "seed_robot::step", "__vector_11"); see FunctionProfile.
  std::vector<std::string> profile_functions;
  // The generated controller's namespace (e.g. "seed_robot"): record its
  // calls as the firmware makes them (PilRun::controller_trace, the log that
  // `upright replay` replays); empty: none.
  std::string trace_controller_namespace;
};

// ---------------------------------------------------------------- the record

struct PilSample {        // one per lock-step window, at its end
  double avr_time_s = 0;  // AVR cycles / clock
  double plant_time_s = 0;
  double tilt_rad = 0;
  double tilt_rate_rad_s = 0;
  std::array<double, 2> wheel_rad{};
  std::array<double, 2> wheel_rate_rad_s{};
  std::array<long, 2> microsteps{};    // stepper: counted STEP pulses with DIR
  std::array<double, 2> duty{};        // DC: measured over the window, signed
  std::array<long, 2> encoder_counts{};// DC: edges put out on the encoder lines
  bool drivers_enabled = false;        // A4988 ENABLE low / TB6612 STBY high
  bool held = false;                   // the hand still holds the robot (Hand)
};

struct UartByte {
  double time_s = 0;
  std::uint8_t value = 0;
};

struct MspReply {         // a frame the firmware sent: $M> (or $M! for errors)
  double time_s = 0;      // its last byte
  std::uint8_t command = 0;
  bool error = false;
  std::vector<std::uint8_t> payload;
};

struct TwiTransaction {   // one START .. STOP (or repeated START) with the chip
  double time_s = 0;      // at START
  int address_7bit = 0;
  bool read = false;
  bool acknowledged = false;
  std::vector<std::uint8_t> bytes;   // written or read
};

struct StepCounter {
  long position = 0;                   // microsteps, forward positive
  std::uint64_t rising_edges = 0;
  std::uint64_t first_edge_cycle = 0;
  std::uint64_t last_edge_cycle = 0;
  std::uint64_t dir_setup_violations = 0;  // DIR changed < 200 ns before a STEP edge
  std::uint64_t short_pulses = 0;          // STEP high or low for < 1 us (A4988 minimum)
  std::uint64_t steps_while_disabled = 0;
  double mean_rate_hz(double clock_hz) const;  // over first..last edge
};

struct DebugPinStats {    // the firmware's debug pin: high during the control step
  std::uint64_t pulses = 0;
  std::uint64_t min_high_cycles = 0;
  std::uint64_t max_high_cycles = 0;
  double mean_high_cycles = 0;
  std::uint64_t min_period_cycles = 0; // rising edge to rising edge
  std::uint64_t max_period_cycles = 0;
};

struct FunctionProfile {  // cycles from a function's first instruction through its return,
  std::string name;       // callees and interrupts taken meanwhile included
  std::uint32_t address = 0;  // byte address in flash
  std::uint32_t size = 0;     // bytes
  std::uint64_t calls = 0;
  std::uint64_t min_cycles = 0;
  std::uint64_t max_cycles = 0;
  double mean_cycles = 0;
};

struct PilCounters {
  std::uint64_t cycles = 0;
  std::uint64_t sleep_cycles = 0;      // the core asleep: 1 - sleep/cycles is the CPU load
  std::array<StepCounter, 2> steps;
  DebugPinStats debug_pin;
  std::uint64_t twi_starts = 0;
  std::uint64_t twi_nacks = 0;         // addresses nobody acknowledged
  std::uint64_t uart_rx_delivered = 0;
  std::uint64_t uart_rx_lost_link = 0; // dropped by a link-loss window
  std::uint64_t uart_rx_not_enabled = 0;  // arrived while RXEN was off
  std::uint64_t uart_rx_fifo_full = 0; // simavr's receive FIFO refused a byte
  std::uint64_t uart_tx_bytes = 0;
  std::uint64_t msp_reply_checksum_errors = 0;
  double firmware_baud = 0;            // from UBRR0/U2X0 at the last delivered byte; 0: never set
};

struct PilRun {
  std::vector<PilSample> trajectory;
  std::vector<UartByte> uart_rx;       // what reached the AVR, when
  std::vector<UartByte> uart_tx;       // what the AVR sent, when
  std::vector<MspReply> msp_replies;
  std::vector<TwiTransaction> twi;
  PilCounters counters;
  std::vector<FunctionProfile> profiles;  // in the order of PilOptions::profile_functions
  std::vector<TracedRun> controller_trace;  // PilOptions::trace_controller_namespace
  bool fallen = false;
  double fallen_at_s = 0;
  double released_at_s = 0;            // AVR time the hand let go (0: not held; negative: never let go)
  std::string stop_reason;             // "time", "fallen", "avr crashed", "avr done", "interrupted"
  double simulated_s = 0;
  double wall_s = 0;
  double speed_ratio = 0;              // simulated seconds per wall second
  double cpu_s = 0;                    // process CPU time spent in the run (steadier than wall on a busy host)
  std::string pty_path;
};

// ---------------------------------------------------------------- the board

// Step by step (tests that talk to the firmware) or all at once (run_pil).
class PilBoard {
 public:
  // Throws std::runtime_error when the ELF cannot be read or loaded.
  PilBoard(const RobotSpec& spec, const std::string& elf_path, const PilOptions& options = {});
  ~PilBoard();
  PilBoard(const PilBoard&) = delete;
  PilBoard& operator=(const PilBoard&) = delete;

  // Runs lock-step windows until AVR time reaches time_s (or the run stops:
  // fallen, AVR crashed). Returns false once stopped.
  bool run_until(double time_s);
  // Queues bytes to reach the AVR from now on, paced at the spec's baud.
  void send(const std::vector<std::uint8_t>& bytes);
  void send_rc(const std::array<std::uint16_t, 8>& channels);
  // Changes the chip's faults now.
  void set_sensor_faults(const Mpu6050Faults& faults);

  double time_s() const;               // AVR time
  bool stopped() const;
  const PilRun& record() const;        // filled as the run goes
  // Hands over the samples recorded since the last call (record().trajectory
  // then starts empty again), for a caller that writes them as the run goes.
  std::vector<PilSample> take_samples();
  PilRun finish();                     // closes traces, fills the timing figures
  const Mpu6050& sensor() const;
  const Plant& plant() const;
  std::uint64_t cycle() const;
  std::uint64_t sleep_cycles() const;  // so far (PilCounters::sleep_cycles)
  // The EEPROM now: pass it as PilOptions::eeprom_image to the next board
  // for a power cycle.
  std::vector<std::uint8_t> eeprom_image() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole run of `options.seconds` from `options.initial_tilt_rad`.
PilRun run_pil(const RobotSpec& spec, const std::string& elf_path, const PilOptions& options = {});

// MSP v1 (MultiWii Serial Protocol) framing, for scripts and for reading replies.
std::vector<std::uint8_t> msp_request(std::uint8_t command, const std::vector<std::uint8_t>& payload = {});
std::vector<std::uint8_t> msp_set_raw_rc(const std::array<std::uint16_t, 8>& channels);
// What a ground station sends over `seconds`: EZ-GUI's SET_RAW_RC every 100 ms
// from 0.05 s (sticks centred: the commands are parsed, scaled and fed to the
// controller) with a round of telemetry requests (STATUS ATTITUDE RAW_IMU MOTOR RC).
std::vector<UartBurst> ground_station_traffic(double seconds);

// Feeds bytes one by one; completes MspReply frames ($M> and $M!).
class MspReplyDecoder {
 public:
  // Returns true when `byte` completed a frame, which is then in `frame()`.
  bool feed(std::uint8_t byte, double time_s);
  const MspReply& frame() const { return frame_; }
  std::uint64_t checksum_errors() const { return checksum_errors_; }

 private:
  enum class State { idle, m, direction, length, command, payload, checksum };
  State state_ = State::idle;
  MspReply frame_;
  std::uint8_t length_ = 0;
  std::uint8_t checksum_ = 0;
  std::uint64_t checksum_errors_ = 0;
};

}  // namespace upright
