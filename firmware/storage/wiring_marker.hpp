// The wiring self-test's pass marker in EEPROM: an empty record of
// storage/record.hpp keyed to the config id. Absent (a fresh EEPROM, another
// spec's firmware, or a test that was started and did not pass), the next
// boot runs the self-test. `upright flash` writes only the flash, so the
// marker of the spec flashed before stays and a new spec runs the test again.
// The PIL board writes the same record (models/board) for a robot whose
// wiring was tested once.
#pragma once

#include <stdint.h>

#include "storage/record.hpp"

namespace upright { namespace fw {

const uint8_t kWiringMarkerLayoutVersion = 1;
const uint16_t kWiringMarkerBytes = record_size(0);

template <class Store>
bool wiring_marker_stored(const Store& store, uint16_t config_id) {
  const RecordKey key = {kWiringMarkerLayoutVersion, config_id};
  return load_record(store, 0, key, static_cast<uint8_t*>(0), 0) == kRecordOk;
}

template <class Store>
void store_wiring_marker(Store& store, uint16_t config_id) {
  const RecordKey key = {kWiringMarkerLayoutVersion, config_id};
  save_record(store, 0, key, static_cast<const uint8_t*>(0), 0);
}

// Spoils the magic: one byte.
template <class Store>
void forget_wiring_marker(Store& store) {
  store.write(0, 0xFF);
}

}}  // namespace upright::fw
