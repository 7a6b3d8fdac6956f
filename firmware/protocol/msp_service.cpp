#include "protocol/msp_service.hpp"

#include "protocol/msp_encoder.hpp"

namespace upright { namespace fw {

namespace {

uint8_t reply_with(const MspFrame& request, const uint8_t* payload, uint8_t length,
                   uint8_t* reply, uint8_t capacity) {
  return msp_encode(kMspReply, request.command, payload, length, reply, capacity);
}

uint8_t reply_error(const MspFrame& request, uint8_t* reply, uint8_t capacity) {
  return msp_encode(kMspError, request.command, 0, 0, reply, capacity);
}

}  // namespace

uint8_t msp_respond(const MspFrame& request, const MspTelemetry& t, MspRequests& requests,
                    uint8_t* reply, uint8_t capacity) {
  if (request.direction != kMspRequest) return 0;
  uint8_t payload[kMspMaxPayload];
  uint8_t length = 0;
  switch (request.command) {
    case kMspIdent: length = msp_serialize(t.ident, payload); break;
    case kMspStatus: length = msp_serialize(t.status, payload); break;
    case kMspRawImu: length = msp_serialize(t.raw_imu, payload); break;
    case kMspMotor: length = msp_serialize(t.motor, payload); break;
    case kMspRc: length = msp_serialize(t.rc, payload); break;
    case kMspAttitude: length = msp_serialize(t.attitude, payload); break;
    case kMspPid: length = msp_serialize(t.pid, payload); break;
    // Ground station and flash readback (issue 17).
    case kMspAnalog: length = msp_serialize(t.analog, payload); break;
    case kMspUprightVersion: length = msp_serialize(t.upright_version, payload); break;
    case kMspSetRawRc:
      if (!msp_parse(request.payload, request.length, requests.rc)) {
        return reply_error(request, reply, capacity);
      }
      requests.rc_received = true;
      break;
    case kMspSetPid: {
      MspPid pid;
      if (!msp_parse(request.payload, request.length, pid) || !msp_accepts_pid(pid)) {
        return reply_error(request, reply, capacity);
      }
      requests.pid = pid;
      requests.pid_received = true;
      break;
    }
    case kMspAccCalibration: requests.acc_calibration = true; break;
    case kMspEepromWrite: requests.eeprom_write = true; break;
    case kMspWiringTest: requests.wiring_test = true; break;
    default: return reply_error(request, reply, capacity);
  }
  return reply_with(request, payload, length, reply, capacity);
}

}}  // namespace upright::fw
