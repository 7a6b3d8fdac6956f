// MSP v1 (MultiWii Serial Protocol) framing constants and command numbers.
//
// Frame: '$' 'M' direction length command payload[length] checksum, where
// direction is '<' for a request to the robot, '>' for its reply and '!' for
// an error reply, and checksum is the XOR of length, command and payload.
// Multi-byte payload fields are little-endian.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

const uint8_t kMspPreamble0 = '$';
const uint8_t kMspPreamble1 = 'M';
const uint8_t kMspRequest = '<';
const uint8_t kMspReply = '>';
const uint8_t kMspError = '!';

// Largest payload the robot accepts or sends: SET_PID and PID carry 30 bytes;
// a bound this small keeps the receive window at 38 bytes of the 2 KB RAM.
const uint8_t kMspMaxPayload = 32;
// '$' 'M' direction length command payload checksum.
const uint8_t kMspOverhead = 6;
const uint8_t kMspMaxFrame = kMspMaxPayload + kMspOverhead;

// Command numbers (MultiWii 2.3 numbering, as used by EZ-GUI).
enum MspCommand : uint8_t {
  kMspIdent = 100,
  kMspStatus = 101,
  kMspRawImu = 102,
  kMspMotor = 104,
  kMspRc = 105,
  kMspAttitude = 108,
  kMspPid = 112,
  kMspSetRawRc = 200,
  kMspSetPid = 202,
  kMspAccCalibration = 205,
  kMspEepromWrite = 250,
  // The blackbox (storage/blackbox.hpp; 70-79 are free in MultiWii 2.3).
  kMspBlackboxInfo = 70,
  kMspBlackboxRead = 71,
  kMspBlackboxClear = 72,
  // The wiring self-test (safety/wiring_check.hpp), only while disarmed.
  kMspWiringTest = 73,
  // Ground station and flash readback (issue 17): ANALOG as MultiWii 2.3
  // numbers it; 60, free in MultiWii, carries upright's own identification.
  kMspUprightVersion = 60,
  kMspAnalog = 110,
};

// A received frame. payload points into the parser's window and is valid only
// during the handler call that receives it.
struct MspFrame {
  uint8_t direction;
  uint8_t command;
  uint8_t length;
  const uint8_t* payload;
};

}}  // namespace upright::fw
