// The EEPROM as the byte store of storage/record.hpp. The record area is a
// named EEMEM object, so it appears in the ELF's .eeprom section and in the
// size report; addresses are relative to it.
#pragma once

#include <avr/eeprom.h>
#include <stdint.h>

#include "storage/tuned_params.hpp"

namespace upright { namespace fw {

extern uint8_t g_eeprom_area[] EEMEM;

struct EepromStore {
  uint8_t read(uint16_t address) const { return eeprom_read_byte(g_eeprom_area + address); }
  // Writes only bytes that change: EEPROM cells wear out after 100,000 writes.
  void write(uint16_t address, uint8_t value) { eeprom_update_byte(g_eeprom_area + address, value); }
};

}}  // namespace upright::fw
