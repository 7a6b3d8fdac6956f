#include "storage/tuned_params.hpp"

#include "common/byte_order.hpp"

namespace upright { namespace fw {

void serialize_tuned_params(const TunedParams& params, uint8_t* out) {
  msp_serialize(params.pid, out);
  for (uint8_t axis = 0; axis < 3; ++axis) {
    put_i16(out + kMspPidSize + 2 * axis, params.accel_zero[axis]);
  }
}

void deserialize_tuned_params(const uint8_t* in, TunedParams& params) {
  msp_parse(in, kMspPidSize, params.pid);
  for (uint8_t axis = 0; axis < 3; ++axis) {
    params.accel_zero[axis] = get_i16(in + kMspPidSize + 2 * axis);
  }
}

}}  // namespace upright::fw
