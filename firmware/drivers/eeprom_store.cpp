#include "drivers/eeprom_store.hpp"

namespace upright { namespace fw {

EepromAreas g_eeprom EEMEM;

}}  // namespace upright::fw
