// The robot's side of the MSP conversation: answers a request frame from a
// telemetry snapshot and records what the ground station asked for. The main
// loop owns both structures; it refreshes the snapshot once per control step
// and acts on the requests (apply RC with the link watchdog, SET_PID into
// RAM, EEPROM_WRITE into the parameter store, calibration only when disarmed).
#pragma once

#include <stdint.h>

#include "protocol/msp.hpp"
#include "protocol/msp_messages.hpp"

namespace upright { namespace fw {

struct MspTelemetry {
  MspIdent ident;
  MspStatus status;
  MspRawImu raw_imu;
  MspChannels motor;
  MspChannels rc;        // the drive channels in force (neutral once expired)
  MspAttitude attitude;
  MspPid pid;
  MspAnalog analog;
  MspUprightVersion upright_version;
};

// Set by msp_respond, cleared by the main loop once it has acted on them.
struct MspRequests {
  bool rc_received;
  MspChannels rc;
  bool pid_received;
  MspPid pid;
  bool acc_calibration;
  bool eeprom_write;
  bool wiring_test;
};

// Whether a SET_PID may take effect; a refused one gets an error reply and
// leaves MspRequests::pid as it was. Defined by the program that links the
// service (the firmware: the live-tuning band, app/controller_port.hpp), a
// direct call so that the stack's static bound still holds.
bool msp_accepts_pid(const MspPid& pid);

// Writes the reply frame for request into reply (capacity >= kMspMaxFrame)
// and returns its size: the data for a query, an empty '>' acknowledgement
// for a command, an empty '!' error for an unknown command, a command whose
// payload has the wrong length, or a SET_PID that msp_accepts_pid refuses.
// Returns 0 for frames that are not requests.
uint8_t msp_respond(const MspFrame& request, const MspTelemetry& telemetry,
                    MspRequests& requests, uint8_t* reply, uint8_t capacity);

}}  // namespace upright::fw
