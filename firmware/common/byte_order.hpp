// Little-endian field access for wire formats and EEPROM records. Written
// byte by byte so the layout does not depend on the compiler's struct
// padding or the machine's byte order (host and AVR must agree).
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

inline void put_u16(uint8_t* out, uint16_t v) {
  out[0] = static_cast<uint8_t>(v);
  out[1] = static_cast<uint8_t>(v >> 8);
}
inline void put_u32(uint8_t* out, uint32_t v) {
  put_u16(out, static_cast<uint16_t>(v));
  put_u16(out + 2, static_cast<uint16_t>(v >> 16));
}
inline void put_i16(uint8_t* out, int16_t v) { put_u16(out, static_cast<uint16_t>(v)); }

inline uint16_t get_u16(const uint8_t* in) {
  return static_cast<uint16_t>(in[0] | (static_cast<uint16_t>(in[1]) << 8));
}
inline uint32_t get_u32(const uint8_t* in) {
  return get_u16(in) | (static_cast<uint32_t>(get_u16(in + 2)) << 16);
}
inline int16_t get_i16(const uint8_t* in) { return static_cast<int16_t>(get_u16(in)); }

}}  // namespace upright::fw
