#include "drivers/eeprom_store.hpp"

namespace upright { namespace fw {

uint8_t g_eeprom_area[kTunedParamsAddress + kTunedParamsBytes + kRecordHeaderBytes + kRecordCrcBytes] EEMEM;

}}  // namespace upright::fw
