// Links every firmware logic module into one AVR program. Inputs come from
// volatile variables so that nothing is folded away; the ELF is not run (the
// PIL tests run the real firmware), it shows that the code compiles, links
// without libstdc++ and what it costs in flash and RAM.
#include <avr/eeprom.h>
#include <stdint.h>

#include "motion/step_rate.hpp"
#include "protocol/msp_encoder.hpp"
#include "protocol/msp_parser.hpp"
#include "protocol/msp_service.hpp"
#include "protocol/ring_buffer.hpp"
#include "safety/battery_monitor.hpp"
#include "safety/detection_bound.hpp"
#include "safety/health_monitor.hpp"
#include "safety/led_pattern.hpp"
#include "safety/link_watchdog.hpp"
#include "safety/supervisor.hpp"
#include "storage/tuned_params.hpp"

using namespace upright::fw;

// The program's band check (the firmware's is controller_pid_in_band).
bool upright::fw::msp_accepts_pid(const MspPid&) { return true; }

namespace {

struct EepromStore {
  uint8_t read(uint16_t address) const {
    return eeprom_read_byte(reinterpret_cast<const uint8_t*>(address));
  }
  void write(uint16_t address, uint8_t value) {
    eeprom_update_byte(reinterpret_cast<uint8_t*>(address), value);
  }
};

volatile uint8_t g_input_byte;
volatile int16_t g_input_rate;
volatile uint16_t g_input_adc;
volatile uint8_t g_output;

ByteRing<64> g_rx;
ByteRing<64> g_tx;
MspTelemetry g_telemetry;
MspRequests g_requests;
MspParser g_parser;
TunedParams g_params;

void on_frame(void*, const MspFrame& frame) {
  uint8_t reply[kMspMaxFrame];
  const uint8_t n = msp_respond(frame, g_telemetry, g_requests, reply, sizeof(reply));
  for (uint8_t i = 0; i < n; ++i) g_tx.push(reply[i]);
}

const HealthConfig kHealth = {samples_within_ms(20, 500), samples_within_ms(20, 500),
                              samples_within_ms(100, 500), samples_within_ms(20, 500),
                              accel_norm_bound_sq(8192, -500), accel_norm_bound_sq(8192, 500)};
const SupervisorConfig kSupervisor = {450, 50, samples_within_ms(1000, 500), 450};
const BatteryConfig kBattery = {battery_adc_counts(10500, 3000, 5000),
                                battery_adc_counts(10800, 3000, 5000), 50};
const StepTimerConfig kTimer = make_step_timer(16000000ul / 8, 20000);

}  // namespace

int main() {
  EepromStore eeprom;
  const TunedParams defaults = {};
  load_tuned_params(eeprom, 0x1234, defaults, g_params);
  HealthMonitor health(kHealth);
  Supervisor supervisor(kSupervisor);
  BatteryMonitor battery(kBattery);
  LinkWatchdog link(samples_within_ms(500, 500));
  const DriveMapping mapping = {kRcPitch, kRcRoll, 10};
  int16_t rate = 0;
  for (uint16_t tick = 0;; ++tick) {
    g_rx.push(g_input_byte);
    uint8_t byte;
    while (g_rx.pop(byte)) g_parser.feed(byte, on_frame, 0);
    if (g_requests.rc_received) {
      link.command_received();
      g_requests.rc_received = false;
    }
    uint8_t image[kMpuImageBytes];
    for (uint8_t i = 0; i < kMpuImageBytes; ++i) image[i] = g_input_byte;
    const uint8_t sensor_fault = health.update(image, g_input_byte != 0);
    const SupervisorInputs in = {sensor_fault,
                                 battery.update(g_input_adc) ? uint8_t(kFaultLowBattery)
                                                             : uint8_t(kFaultNone),
                                 true, g_input_rate, g_input_byte == 0xFF};
    const bool enabled = supervisor.update(in);
    const DriveDemand demand = drive_demand(g_requests.rc, link.step(), mapping);
    rate = slew_step_rate(rate, static_cast<int16_t>(g_input_rate + demand.forward), 40);
    const StepCommand command = step_command(rate, kTimer);
    if (g_requests.eeprom_write) {
      store_tuned_params(eeprom, 0x1234, g_params);
      g_requests.eeprom_write = false;
    }
    g_output = static_cast<uint8_t>(command.period_ticks ^ enabled ^
                                    led_on(supervisor.fault_code(), enabled, tick, 6));
  }
}
