#include "app/robot.hpp"

#include <avr/io.h>
#include <avr/wdt.h>

#include "app/actuators.hpp"
#include "app/calibration.hpp"
#include "app/controller_port.hpp"
#include "board/pins.hpp"
#include "drivers/battery_adc.hpp"
#include "drivers/control_timer.hpp"
#include "drivers/eeprom_store.hpp"
#include "drivers/mpu6050.hpp"
#include "drivers/uart.hpp"
#include "protocol/msp_blackbox.hpp"
#include "protocol/msp_parser.hpp"
#include "protocol/msp_service.hpp"
#include "safety/battery_monitor.hpp"
#include "safety/detection_bound.hpp"
#include "safety/health_monitor.hpp"
#include "safety/led_pattern.hpp"
#include "safety/link_watchdog.hpp"
#include "safety/supervisor.hpp"
#include "safety/wiring_check.hpp"
#include "storage/blackbox.hpp"
#include "storage/tuned_params.hpp"
#include "upright_firmware_config.hpp"

// The build's identity, from `upright build` through firmware/CMakeLists.txt:
// reported by MSP UPRIGHT_VERSION so that `upright flash` can check what it wrote.
#if !defined(UPRIGHT_FIRMWARE_VERSION_MAJOR) || !defined(UPRIGHT_FIRMWARE_VERSION_MINOR) || \
    !defined(UPRIGHT_FIRMWARE_VERSION_PATCH) || !defined(UPRIGHT_SPEC_SHA32)
#error "the firmware version and spec sha are set by `upright build` (firmware/CMakeLists.txt)"
#endif

namespace upright { namespace fw {

namespace {

using namespace config;

const HealthConfig kHealth = {
    samples_within_ms(kSensorFaultDetectMs, kControlRateHz),
    samples_within_ms(kSensorFaultDetectMs, kControlRateHz),
    samples_within_ms(kAccelNormDetectMs, kControlRateHz),
    samples_within_ms(kSensorFaultDetectMs, kControlRateHz),
    accel_norm_bound_sq(kAccelLsbPerG, -kAccelNormTolerancePermille),
    accel_norm_bound_sq(kAccelLsbPerG, kAccelNormTolerancePermille)};
// The first arming may come anywhere inside the fall cut-off if the robot is
// held still (supervisor.hpp): the generated controller, reset at arming,
// balances from there, as it does when released by hand.
const SupervisorConfig kSupervisor = {kFallCutoffDecideg, kRearmTiltDecideg,
                                      samples_within_ms(kRearmHoldMs, kControlRateHz), kFallCutoffDecideg};
const BatteryConfig kBattery = {
    battery_adc_counts(kBatteryCutoffMv, kBatteryDividerPermille, kAdcReferenceMv),
    battery_adc_counts(kBatteryRecoverMv, kBatteryDividerPermille, kAdcReferenceMv),
    samples_within_ms(kBatteryTripMs, kControlRateHz)};
const DriveMapping kDriveMapping = {kRcPitch, kRcRoll, 10};

// Consecutive overrunning steps that count as a fault (one late step, e.g.
// after an EEPROM write, does not).
const uint8_t kOverrunFaultSteps = 3;
// While reads fail, the bus is recovered at most this often (steps).
const uint8_t kRecoveryIntervalSteps = 25;
// Received bytes handled per step (drivers/uart.hpp).
const uint8_t kMaxRxBytesPerStep = static_cast<uint8_t>(kRxBytesPerTwoPeriods);
// Frames answered per step: each costs about 2,000 cycles (refresh, reply,
// queueing). Two a step are more replies than the link can carry; the
// bytes behind them wait in the ring. Without the bound, the first step
// answered the requests that came during set-up (the sensor's 100 ms
// reset): six frames, a 23,000-cycle step, an overrun at 1 kHz.
const uint8_t kMaxFramesPerStep = 2;

HealthMonitor g_health(kHealth);
Supervisor g_supervisor(kSupervisor);
BatteryMonitor g_battery(kBattery);
LinkWatchdog g_link(samples_within_ms(kLinkTimeoutMs, kControlRateHz));
GyroCalibration g_gyro_calibration(kCalibrationSamples, kCalibrationStillSpreadLsb);
AccelCalibration g_accel_calibration;
MspParser g_parser;
MspTelemetry g_telemetry;
MspRequests g_requests;
TunedParams g_params;

#if UPRIGHT_CONFIG_DC_MOTOR
const uint8_t kBlackboxActuator = kBlackboxDcMotor;
const uint16_t kBlackboxMotorFullScale = kPwmResolutionCounts;
#else
const uint8_t kBlackboxActuator = kBlackboxStepper;
const uint16_t kBlackboxMotorFullScale = kMaxStepRateHz;
#endif
const BlackboxScaling kBlackboxScaling = {blackbox_shift_to_fit(kMaxSpeedMmS, kBlackboxInt7Max),
                                          blackbox_shift_to_fit(kMaxTurnDps, kBlackboxInt7Max),
                                          blackbox_shift_to_fit(kBlackboxMotorFullScale, kBlackboxInt12Max)};
const BlackboxConfig kBlackboxConfig = {kBlackboxCapacity, kBlackboxStepsPerSample, kControlRateHz,
                                        kBlackboxScaling, kBlackboxActuator, kBlackboxMotorFullScale,
                                        kConfigId};
uint8_t g_blackbox_ring[blackbox_data_bytes(kBlackboxCapacity)];
Blackbox g_blackbox(kBlackboxConfig, g_blackbox_ring);

// The wiring self-test's bounds for this spec (safety/wiring_check.hpp).
// The reaction a pulse must show is a body angle of 0.04 deg: the seed robot
// (wheel and rotor 2.2e-5 kg m^2, body 4.23e-3 kg m^2 about the axle) turns
// its free body by 0.16 deg backward for the 0.55 rad a wheel travels in a
// 0.1 s pulse to 1 rev/s; a quarter of that leaves room for a hand that
// damps the reaction, and is 50 times the summed gyro noise (0.005 deg/s per
// root Hz over the DLPF's 20 Hz, 50 samples).
struct WiringLimits {
  static constexpr uint16_t kHoldSamples = samples_within_ms(kRearmHoldMs, kControlRateHz);
  // Held within 20 deg of upright, with the accelerometer's zero-g offset
  // uncalibrated (the datasheet's +-80 mg on x and y, +-100 mg on z): gravity
  // along z at least cos 20 deg - 0.1 g (13/16 g), across at most
  // sin 20 deg + 0.08 g (14/32 g).
  static constexpr int16_t kGravityMinLsb = static_cast<int16_t>(kAccelLsbPerG / 16 * 13);
  static constexpr int16_t kCrossMaxLsb = static_cast<int16_t>(kAccelLsbPerG / 32 * 14);
  static constexpr int16_t kStillRateLsb = kCalibrationStillSpreadLsb;
  static constexpr uint16_t kPulseSamples = samples_within_ms(100, kControlRateHz);
  static constexpr uint16_t kObserveSamples = samples_within_ms(120, kControlRateHz);  // the spin-down's tail
#if UPRIGHT_CONFIG_DC_MOTOR
  static constexpr int16_t kPulseCommand = static_cast<int16_t>(kPwmResolutionCounts / 4);
  static constexpr WiringFeedback kFeedback = kWiringGyroAndEncoders;
#else
  static constexpr int16_t kPulseCommand = kWiringPulseStepRateHz;
  static constexpr WiringFeedback kFeedback = kWiringGyroOnly;
#endif
  // 0.04 deg as a sum of pitch-rate samples: deg x LSB/(deg/s) x samples/s.
  static constexpr int32_t kReactionMin = static_cast<int32_t>(kGyroLsbPerDpsX10) * kControlRateHz * 4 / 1000;
  static constexpr int16_t kEncoderMinCounts = 8;
};
WiringCheck<WiringLimits> g_wiring;

uint8_t g_driver_fault;    // from set-up or recovery: absent, wrong WHO_AM_I
uint8_t g_recovery_wait;
uint8_t g_overrun_run;
uint16_t g_overruns;
uint16_t g_busy_us;
uint16_t g_tick;
bool g_was_armed;
bool g_was_enabled;
DriveCommand g_drive;  // the drive command last given to the controller
bool g_calibration_moved;
ImuSample g_sample;
ActuatorCommand g_pending;  // computed in the last step, applied at this tick
bool g_pending_enabled;

// The defaults stored for this spec: every row at 100 percent of the
// generated gain it scales (rows used: pitch = angle loop, vel = speed loop).
TunedParams default_params() {
  TunedParams p = TunedParams();
  const MspPidRow generated = {100, 100, 100};
  p.pid.row[1] = generated;  // pitch
  p.pid.row[9] = generated;  // vel
  return p;
}

void refresh_telemetry();

// The blackbox's EEPROM area for BLACKBOX_READ; nothing while a byte is
// being written (a read would wait up to 3.3 ms, longer than a step).
struct BlackboxArea {
  uint8_t read(uint16_t offset, uint8_t length, uint8_t* out) const {
    const uint16_t area = g_blackbox.area_bytes();
    if (offset >= area || !EepromStore::ready()) return 0;
    if (length > area - offset) length = static_cast<uint8_t>(area - offset);
    const EepromStore store = {g_eeprom.blackbox};
    for (uint8_t i = 0; i < length; ++i) out[i] = store.read(static_cast<uint16_t>(kBlackboxAddress + offset + i));
    return length;
  }
};

MspBlackboxInfo blackbox_info() {
  MspBlackboxInfo b;
  b.state = g_blackbox.state();
  b.stored = g_blackbox.stored() ? 1 : 0;
  b.event_code = g_blackbox.stored_event_code();
  b.samples = g_blackbox.stored_samples();
  b.area_bytes = g_blackbox.area_bytes();
  b.sample_rate_hz = static_cast<uint16_t>(kControlRateHz / kBlackboxStepsPerSample);
  b.bytes_written = g_blackbox.bytes_written();
  return b;
}

void on_frame(void*, const MspFrame& frame) {
  refresh_telemetry();  // the first frame of a step brings it up to the last step's end
  uint8_t reply[kMspMaxFrame];
  BlackboxArea area;
  bool clear = false;
  uint8_t n = msp_respond_blackbox(frame, blackbox_info(), area, clear, reply, sizeof(reply));
  if (clear) g_blackbox.request_clear();
  if (n == 0) n = msp_respond(frame, g_telemetry, g_requests, reply, sizeof(reply));
  if (n != 0) uart_tx().push_all(reply, n);  // whole frames or nothing
}

// EEPROM writes take 3.4 ms per changed byte: only while disarmed, with the
// watchdog fed between bytes.
struct WatchedEepromStore {
  EepromStore store;
  explicit WatchedEepromStore(uint8_t* area = g_eeprom.tuned_params) : store{area} {}
  uint8_t read(uint16_t address) const { return store.read(address); }
  void write(uint16_t address, uint8_t value) {
    wdt_reset();
    store.write(address, value);
  }
};

// Returns whether the command fields changed this step.
bool act_on_requests(bool armed) {
  const bool received = g_requests.rc_received;
  if (received) {
    g_link.command_received();
    g_requests.rc_received = false;
  }
  if (g_requests.pid_received) {
    g_params.pid = g_requests.pid;
    controller_set_pid(g_params.pid);  // into the running controller (inside every band)
    g_requests.pid_received = false;
  }
  if (g_requests.acc_calibration && !armed) {
    g_accel_calibration.start();
    g_requests.acc_calibration = false;
  }
  if (g_requests.wiring_test && !armed) {
    // A test started and not passed runs again at the next boot.
    WatchedEepromStore marker(g_eeprom.wiring_marker);
    forget_wiring_marker(marker);
    g_wiring.start();
    g_requests.wiring_test = false;
  }
  if (g_requests.eeprom_write && !armed) {
    WatchedEepromStore eeprom;
    store_tuned_params(eeprom, kConfigId, g_params);
    g_requests.eeprom_write = false;
  }
  return received;
}

// x * ratio in Q16, rounded: a 32-bit library division costs about 600
// cycles on the AVR, a multiply and a byte-aligned shift a tenth of that.
constexpr int32_t ratio_q16(int32_t numerator, int32_t denominator) {
  return (numerator * 65536 + denominator / 2) / denominator;
}
inline int16_t scale(int16_t x, int32_t ratio) {
  return static_cast<int16_t>((static_cast<int32_t>(x) * ratio + 32768) >> 16);
}
// Stick deflection (+-500) to the spec's speed and turn rate.
const int32_t kSpeedPerStick = ratio_q16(kMaxSpeedMmS, 500);
const int32_t kTurnPerStick = ratio_q16(kMaxTurnDps, 500);

// The demand changes only when a SET_RAW_RC arrives or the link expires, so
// it is scaled then, not every step (the dead band's rescale divides: about
// 1,300 cycles for the two sticks).
DriveCommand drive_command(bool received) {
  static DriveCommand c;
  static bool scaled = false, scaled_fresh = false;
  const bool fresh = g_link.fresh();
  if (received || !scaled || fresh != scaled_fresh) {
    const DriveDemand d = drive_demand(g_requests.rc, fresh, kDriveMapping);
    c.speed_mm_s = scale(d.forward, kSpeedPerStick);
    // Stick right (roll above centre) turns clockwise: a negative turn rate.
    c.turn_dps = static_cast<int16_t>(-scale(d.turn, kTurnPerStick));
    scaled = true;
    scaled_fresh = fresh;
  }
  c.received = received && fresh;
  return c;
}

// The burst read by interrupt, awaited at most this far into the step (timer
// counts): 18 bytes at 400 kHz take 405 us (about 415 us with the START,
// repeated START and STOP), half a period at 1 kHz is 500 us; the burst is
// started first thing in the step.
const uint8_t kSensorDeadline = kControlTimerTop / 2;

uint8_t g_image[kMpuImageBytes];  // written by the TWI interrupt

// Starts the step's burst read unless the sensor is faulted; returns whether it did.
bool start_sensor_read() {
  if (g_driver_fault != kFaultNone) return false;
  mpu6050_start_read(g_image);
  return true;
}

// Awaits the burst; with bus recovery while reads fail or the sensor is missing.
bool finish_sensor_read(bool started) {
  if (started && mpu6050_finish_read(kSensorDeadline)) {
    g_recovery_wait = 0;
    return true;
  }
  if (g_recovery_wait == 0) {
    g_driver_fault = mpu6050_recover();
    g_recovery_wait = kRecoveryIntervalSteps;
  } else {
    --g_recovery_wait;
  }
  return false;
}

uint8_t system_fault(bool battery_low) {
  uint8_t f = battery_low ? uint8_t(kFaultLowBattery) : uint8_t(kFaultNone);
  if (g_overrun_run >= kOverrunFaultSteps) f = worse_fault(f, kFaultOverrun);
  if (!g_gyro_calibration.done() && g_calibration_moved) f = worse_fault(f, kFaultCalibration);
  return worse_fault(f, g_wiring.fault());  // a wiring fault stands until the self-test passes
}

// Pitch rate about the calibrated bias, gyro LSB x 2^-8.
int32_t pitch_rate_q8(const ImuSample& s) {
  return static_cast<int32_t>(s.gyro[1]) * 256 - g_gyro_calibration.bias_q8();
}

// Beyond the calibration's still limit (the supervisor does not arm before
// calibration, so the bias is known).
bool moving(const ImuSample& s) {
  const int32_t rate_q8 = pitch_rate_q8(s);
  const int32_t limit_q8 = static_cast<int32_t>(kCalibrationStillSpreadLsb) * 256;
  return rate_q8 > limit_q8 || rate_q8 < -limit_q8;
}

// Passed: the step that writes the marker (8 bytes, about 27 ms) is late
// once, disarmed; one late step is no overrun fault. Not inlined: the
// record's writer would otherwise sit in robot_step's frame (60 B of stack).
__attribute__((noinline)) void note_wiring_passed() {
  g_supervisor.forget_reported(kFaultWiringTest);
  WatchedEepromStore marker(g_eeprom.wiring_marker);
  store_wiring_marker(marker, kConfigId);
}

// The first boot after a flash of this spec: the self-test asks to be held.
// Not inlined, as above (into main's frame, under the whole step's).
__attribute__((noinline)) void start_wiring_test_at_first_boot() {
  const EepromStore marker = {g_eeprom.wiring_marker};
  if (!wiring_marker_stored(marker, kConfigId)) g_wiring.start();
}

// The self-test's step, on fresh samples once the bias is known; returns
// whether its pulse drives the wheels (drive holds the command).
bool wiring_step(bool read_ok, int32_t wheel_left, int32_t wheel_right, WheelDrive& drive) {
  drive.left = drive.right = 0;
  if (!g_wiring.running() || !read_ok || !g_gyro_calibration.done()) return false;
  const int16_t rate = static_cast<int16_t>(pitch_rate_q8(g_sample) >> 8);  // a byte shift
  drive = g_wiring.update(g_sample, rate, static_cast<int16_t>(wheel_left), static_cast<int16_t>(wheel_right));
  if (!g_wiring.running() && g_wiring.fault() == kFaultNone) note_wiring_passed();
  return g_wiring.phase() == kWiringPulseLeft || g_wiring.phase() == kWiringPulseRight;
}

uint16_t motor_channel(int16_t command, int32_t per_full_scale) {
  return static_cast<uint16_t>(1500 + scale(command, per_full_scale));
}

// What the telemetry reports, kept at the end of each step; the MSP image is
// filled from it only when a request has come (refresh_telemetry), not every
// step.
struct StepEnd {
  int16_t tilt_decideg;
  int16_t motor_left, motor_right;  // the commanded rates or duties
  bool armed;
};
StepEnd g_step_end;
bool g_telemetry_fresh;  // the image matches g_step_end

void keep_step_end(const ActuatorCommand& c, bool armed) {
  g_step_end.tilt_decideg = c.tilt_decideg;
  g_step_end.motor_left = actuators_commanded_left();
  g_step_end.motor_right = actuators_commanded_right();
  g_step_end.armed = armed;
  g_telemetry_fresh = false;
}

void refresh_telemetry() {
  if (g_telemetry_fresh) return;
  g_telemetry_fresh = true;
  MspStatus& s = g_telemetry.status;
  s.cycle_time_us = g_busy_us;
  s.i2c_errors = g_health.i2c_errors();
  s.sensors = g_driver_fault == kFaultNone ? kMspSensorAcc : 0;
  s.flags = kMspFlagAngleMode | (g_step_end.armed ? kMspFlagArmed : 0);
  s.fault_code = g_supervisor.fault_code();
  for (uint8_t i = 0; i < 3; ++i) {
    g_telemetry.raw_imu.acc[i] = g_sample.accel[i];
    g_telemetry.raw_imu.gyro[i] = g_sample.gyro[i];
  }
#if UPRIGHT_CONFIG_DC_MOTOR
  const int32_t per_count = ratio_q16(500, kPwmResolutionCounts);
#else
  const int32_t per_count = ratio_q16(500, kMaxStepRateHz);
#endif
  g_telemetry.motor.value[0] = motor_channel(g_step_end.motor_left, per_count);
  g_telemetry.motor.value[1] = motor_channel(g_step_end.motor_right, per_count);
  const bool fresh = g_link.fresh();
  for (uint8_t i = 0; i < kMspChannels; ++i) {
    g_telemetry.rc.value[i] = fresh ? g_requests.rc.value[i] : kMspRcCentre;
  }
  g_telemetry.attitude.pitch_decideg = g_step_end.tilt_decideg;
  g_telemetry.pid = g_params.pid;
  g_telemetry.analog.vbat_decivolts = battery_decivolts(
      g_battery.last_counts(), battery_decivolts_per_count_q16(kBatteryDividerPermille, kAdcReferenceMv));
}

// The LED's pattern changes at most once a slot (2^kLedSlotShift steps) or
// when the fault or the arming changes; led_on's modulo costs about 150
// cycles, so it is evaluated only then.
void update_led(bool armed) {
  static uint16_t slot = 0xFFFF;
  static uint8_t fault = 0xFF;
  static bool was_armed = false;
  const uint16_t now = static_cast<uint16_t>(g_tick >> kLedSlotShift);
  const uint8_t f = g_supervisor.fault_code();
  if (now == slot && f == fault && armed == was_armed) return;
  slot = now;
  fault = f;
  was_armed = armed;
  if (led_on(f, armed, g_tick, kLedSlotShift)) {
    PORTB |= pins::kLed;
  } else {
    PORTB &= static_cast<uint8_t>(~pins::kLed);
  }
}

// The step's sample into the blackbox when one is due; the record's EEPROM
// write, a byte per step and only with the motors off.
void update_blackbox(const ActuatorCommand& command, bool armed, bool enabled, bool read_ok) {
  if (g_was_enabled && !enabled) g_blackbox.note_event(g_supervisor.fault_code());
  g_was_enabled = enabled;
  if (g_blackbox.step_due()) {
    BlackboxSample s;
    s.tilt_decideg = command.tilt_decideg;
    s.gyro_pitch = g_sample.gyro[1];
    s.accel_x = g_sample.accel[0];
    s.accel_z = g_sample.accel[2];
    s.speed_mm_s = g_drive.speed_mm_s;
    s.turn_dps = g_drive.turn_dps;
    s.motor_left = actuators_commanded_left();
    s.motor_right = actuators_commanded_right();
    s.fault_code = g_supervisor.fault_code();
    s.flags = static_cast<uint8_t>((armed ? kBlackboxArmed : 0) | (enabled ? kBlackboxMotorsOn : 0) |
                                   (read_ok ? kBlackboxFreshSample : 0));
    g_blackbox.keep(s);
  }
  if (!enabled && g_blackbox.wants_write() && EepromStore::ready()) {
    EepromStore eeprom = {g_eeprom.blackbox};
    g_blackbox.write_next(eeprom, kBlackboxAddress);
  }
}

void serve_link() {
  msp_poll(uart_rx(), g_parser, kMaxRxBytesPerStep, on_frame, 0, kMaxFramesPerStep);
  uart_kick();
}

}  // namespace

void robot_init() {
  DDRB |= pins::kLed;
  actuators_init();
  actuators_apply(0, 0, false);
  WatchedEepromStore eeprom;
  load_tuned_params(eeprom, kConfigId, default_params(), g_params);
  controller_set_pid(g_params.pid);  // the stored gains, or the generated defaults
  const EepromStore blackbox_eeprom = {g_eeprom.blackbox};
  g_blackbox.load(blackbox_eeprom, kBlackboxAddress);
  g_telemetry.ident.version = 230;     // MultiWii 2.3 protocol level, as EZ-GUI expects
  g_telemetry.ident.multitype = 3;     // QUADX: what BalancingWii reports
  g_telemetry.ident.msp_version = 0;
  // MultiWii 2.3 gives meaning to capability bits 0..4 and 28..31 only; the
  // config id in bits 8..23 lets a plain MultiWii ground station tell builds apart.
  g_telemetry.ident.capability = static_cast<uint32_t>(kConfigId) << 8;
  g_telemetry.upright_version = {UPRIGHT_FIRMWARE_VERSION_MAJOR, UPRIGHT_FIRMWARE_VERSION_MINOR,
                                 UPRIGHT_FIRMWARE_VERSION_PATCH, kConfigId, UPRIGHT_SPEC_SHA32};
  for (uint8_t i = 0; i < kMspChannels; ++i) {
    g_requests.rc.value[i] = kMspRcCentre;
    g_telemetry.motor.value[i] = 1000;
  }
  g_telemetry_fresh = true;  // the image above until the first step has ended
  g_driver_fault = mpu6050_init();
  controller_reset(0);
  start_wiring_test_at_first_boot();
}

void robot_step(uint8_t missed_ticks) {
  if (missed_ticks) {
    g_overruns = static_cast<uint16_t>(g_overruns + missed_ticks);
    if (g_overrun_run != 0xFF) ++g_overrun_run;
  } else {
    g_overrun_run = 0;
  }
  // The burst starts first (a few dozen cycles): at 1 kHz and 400 kHz the
  // 18 bytes take about 415 us of the 500 us deadline.
  const bool reading = start_sensor_read();
  // The command computed in the last step takes effect at this tick: one
  // period of computation delay, fixed and free of the step's jitter, as the
  // controller was designed and verified for (MIL's output timing).
  actuators_apply(g_pending.left, g_pending.right, g_pending_enabled);

  // The burst crosses the bus while the link is served.
  serve_link();  // answered from the last step's telemetry
  const bool received = act_on_requests(g_supervisor.armed());

  const bool read_ok = finish_sensor_read(reading);
  const uint8_t* image = g_image;
  const uint8_t sensor_fault = worse_fault(g_driver_fault, g_health.update(image, read_ok));
  if (read_ok) {
    parse_mpu6050_image(image, g_sample);
    if (!g_gyro_calibration.done()) {
      const GyroCalibration::Status st = g_gyro_calibration.update(g_sample);
      if (st == GyroCalibration::kMoved) g_calibration_moved = true;
      if (st == GyroCalibration::kDone) controller_reset(g_gyro_calibration.bias_q8());
    }
    g_accel_calibration.update(g_sample, static_cast<int16_t>(kAccelLsbPerG), g_params.accel_zero);
  }
  const bool battery_low = g_battery.update(battery_adc_take());
  g_link.step();

  // The controller runs on fresh samples only; a failed read holds the last
  // command until the health monitor trips (within its detection bound).
  static ActuatorCommand command = ActuatorCommand();
  // Read every step, fresh sample or not: the step counts are 8 bits.
  int32_t wheel_left, wheel_right;
  actuators_wheels(wheel_left, wheel_right);
  if (read_ok) {
    g_drive = drive_command(received);
    command = controller_step(g_sample, g_params.accel_zero, wheel_left, wheel_right, g_drive);
  }
  const SupervisorInputs in = {sensor_fault, system_fault(battery_low), g_gyro_calibration.done(),
                               command.tilt_decideg, moving(g_sample)};
  const bool armed = g_supervisor.update(in);
  if (armed && !g_was_armed) {
    // Fresh integrators after every (re-)arm; the filter re-seeds from gravity.
    controller_reset(g_gyro_calibration.bias_q8());
    command = ActuatorCommand();
  }
  g_was_armed = armed;
  // The self-test runs only while disarmed (its fault keeps the robot so).
  WheelDrive test_drive;
  const bool testing = !armed && wiring_step(read_ok, wheel_left, wheel_right, test_drive);
  const bool controlled = armed && command.enabled;
  const bool enabled = controlled || testing;
  // Stopping does not wait for the next tick.
  if (!enabled) actuators_apply(0, 0, false);
  g_pending = command;
  if (testing) {
    g_pending.left = test_drive.left;
    g_pending.right = test_drive.right;
  }
  g_pending_enabled = enabled;

  // The self-test's pulses are not the controller's: their end is no event to record.
  update_blackbox(command, armed, controlled, read_ok);
  update_led(armed);
  ++g_tick;
  keep_step_end(command, armed);
  g_busy_us = control_timer_elapsed_us();
}

}}  // namespace upright::fw
