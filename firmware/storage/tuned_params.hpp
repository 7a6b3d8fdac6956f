// The parameters that live in EEPROM: the MSP PID table that SET_PID edits
// (each byte a percent of a generated gain; the mapping and its clamp are
// controller_set_pid's, firmware/app/controller_port.hpp) and the accelerometer zero from ACC_CALIBRATION. SET_PID
// changes the copy in RAM; EEPROM_WRITE stores it with store_tuned_params.
#pragma once

#include <stdint.h>

#include "protocol/msp_messages.hpp"
#include "storage/record.hpp"

namespace upright { namespace fw {

// Bump on any change to the serialised layout below.
const uint8_t kTunedParamsLayoutVersion = 1;
const uint8_t kTunedParamsBytes = kMspPidSize + 6;
const uint16_t kTunedParamsAddress = 0;

struct TunedParams {
  MspPid pid;
  int16_t accel_zero[3];
};

void serialize_tuned_params(const TunedParams& params, uint8_t* out);
void deserialize_tuned_params(const uint8_t* in, TunedParams& params);

template <class Store>
void store_tuned_params(Store& store, uint16_t config_id, const TunedParams& params) {
  uint8_t bytes[kTunedParamsBytes];
  serialize_tuned_params(params, bytes);
  const RecordKey key = {kTunedParamsLayoutVersion, config_id};
  save_record(store, kTunedParamsAddress, key, bytes, kTunedParamsBytes);
}

// Loads the stored parameters, or the defaults when the record is missing,
// damaged, of another layout or made for other generated defaults. Returns
// the record's status (kRecordOk when the stored values are in use).
template <class Store>
RecordStatus load_tuned_params(const Store& store, uint16_t config_id,
                               const TunedParams& defaults, TunedParams& params) {
  uint8_t bytes[kTunedParamsBytes];
  const RecordKey key = {kTunedParamsLayoutVersion, config_id};
  const RecordStatus status =
      load_record(store, kTunedParamsAddress, key, bytes, kTunedParamsBytes);
  if (status == kRecordOk) {
    deserialize_tuned_params(bytes, params);
  } else {
    params = defaults;
  }
  return status;
}

}}  // namespace upright::fw
