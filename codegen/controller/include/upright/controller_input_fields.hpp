// The controller's inputs are one set of fields in three types: the
// reference's ControllerInputs, the PIL harness's HarnessInputs (models/board
// cannot see the controller's types) and the generated code's Inputs. This
// is the one copy between any two of them.
#pragma once

namespace upright {

template <class To, class From>
To with_input_fields_of(const From& in) {
  To out{};
  out.accel_x = in.accel_x;
  out.accel_z = in.accel_z;
  out.gyro_y = in.gyro_y;
  out.wheel_counts_left = in.wheel_counts_left;
  out.wheel_counts_right = in.wheel_counts_right;
  out.speed_command_mm_s = in.speed_command_mm_s;
  out.turn_command_dps = in.turn_command_dps;
  out.command_received = in.command_received;
  return out;
}

}  // namespace upright
