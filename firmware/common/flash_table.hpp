// Constant tables in program memory.
//
// On the AVR, `const` data lives in RAM unless it is placed in flash with
// PROGMEM and read back with the LPM instruction; a 258-byte table would
// otherwise take an eighth of the ATmega328P's 2 KB. On the host both macros
// reduce to plain constant arrays, so the same source compiles everywhere.
#pragma once

#include <stdint.h>

#if defined(__AVR__)
#include <avr/pgmspace.h>
#define UPRIGHT_FLASH PROGMEM
namespace upright { namespace fw {
inline uint16_t flash_read_u16(const uint16_t* address) { return pgm_read_word(address); }
inline uint8_t flash_read_u8(const uint8_t* address) { return pgm_read_byte(address); }
}}  // namespace upright::fw
#else
#define UPRIGHT_FLASH
namespace upright { namespace fw {
inline uint16_t flash_read_u16(const uint16_t* address) { return *address; }
inline uint8_t flash_read_u8(const uint8_t* address) { return *address; }
}}  // namespace upright::fw
#endif
