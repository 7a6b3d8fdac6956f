// Detection bounds are given as times in the spec and enforced in samples.
#pragma once

#include <stdint.h>

namespace upright { namespace fw {

// Consecutive bad samples after which a fault must be declared so that it is
// detected within bound_ms at rate_hz: a fault starting anywhere after one
// sample is declared on the N-th bad sample, at most N sample periods later,
// so N = floor(bound_ms * rate_hz / 1000), but at least one sample.
constexpr uint16_t samples_within_ms(uint32_t bound_ms, uint32_t rate_hz) {
  return bound_ms * rate_hz / 1000u == 0 ? 1u
                                         : static_cast<uint16_t>(bound_ms * rate_hz / 1000u);
}

}}  // namespace upright::fw
