// The EEPROM as the byte store of storage/record.hpp. The record area is a
// named EEMEM object, so it appears in the ELF's .eeprom section and in the
// size report; addresses are relative to an area: the tuned parameters, or
// the blackbox (storage/blackbox.hpp, sized from the control rate).
#pragma once

#include <avr/eeprom.h>
#include <stdint.h>

#include "storage/blackbox.hpp"
#include "storage/tuned_params.hpp"
#include "storage/wiring_marker.hpp"
#include "upright_firmware_config.hpp"

namespace upright { namespace fw {

const uint8_t kBlackboxStepsPerSample = blackbox_steps_per_sample(config::kControlRateHz);
const uint8_t kBlackboxCapacity = blackbox_capacity(config::kControlRateHz);
const uint16_t kBlackboxAddress = 0;  // in g_eeprom.blackbox

// One object, so that the tuned parameters stay at EEPROM address 0, where
// every firmware before the blackbox kept them (a reflash keeps the gains).
struct EepromAreas {
  uint8_t tuned_params[kTunedParamsAddress + record_size(kTunedParamsBytes)];
  uint8_t blackbox[blackbox_area_bytes(kBlackboxCapacity)];
  // Last, so that the PIL board finds it at the end of g_eeprom's symbol
  // (models/board: WiringMarker), whatever the blackbox's size.
  uint8_t wiring_marker[kWiringMarkerBytes];
};
extern EepromAreas g_eeprom EEMEM;

struct EepromStore {
  uint8_t* area;  // g_eeprom.tuned_params, .blackbox or .wiring_marker
  uint8_t read(uint16_t address) const { return eeprom_read_byte(area + address); }
  // Writes only bytes that change: EEPROM cells wear out after 100,000 writes.
  void write(uint16_t address, uint8_t value) { eeprom_update_byte(area + address, value); }
  // No write in progress: a read or write now does not wait.
  static bool ready() { return eeprom_is_ready(); }
};

}}  // namespace upright::fw
