#include "protocol/msp_service.hpp"

#include "common/byte_order.hpp"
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
    // The blackbox (70, 72; 71 is msp_blackbox_read_request's).
    case kMspBlackboxInfo: length = msp_serialize(t.blackbox_info, payload); break;
    case kMspBlackboxClear: requests.blackbox_clear = true; break;
    default: return reply_error(request, reply, capacity);
  }
  return reply_with(request, payload, length, reply, capacity);
}

bool msp_blackbox_read_request(const MspFrame& request, MspBlackboxRead& read) {
  return request.direction == kMspRequest && request.command == kMspBlackboxRead &&
         msp_parse(request.payload, request.length, read) && read.length <= kMspBlackboxChunkBytes;
}

uint8_t msp_blackbox_reply(const MspBlackboxRead& read, uint8_t* payload, uint8_t n, uint8_t* reply,
                           uint8_t capacity) {
  if (n == 0 || n > kMspBlackboxChunkBytes) return msp_encode(kMspError, kMspBlackboxRead, 0, 0, reply, capacity);
  put_u16(payload, read.offset);
  return msp_encode(kMspReply, kMspBlackboxRead, payload, static_cast<uint8_t>(2 + n), reply, capacity);
}

}}  // namespace upright::fw
