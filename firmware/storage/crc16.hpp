// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection,
// no final XOR; check value 0x29B1 for "123456789"). Bitwise: the parameter
// block is read once at start and written on request, so 8 shift steps per
// byte cost nothing that matters and save a 512-byte table.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace upright { namespace fw {

const uint16_t kCrc16Initial = 0xFFFF;

uint16_t crc16_update(uint16_t crc, uint8_t byte);
uint16_t crc16(const uint8_t* data, size_t length, uint16_t crc = kCrc16Initial);

}}  // namespace upright::fw
