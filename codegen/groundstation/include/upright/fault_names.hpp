// The firmware's fault codes (firmware/safety/fault_code.hpp, the last byte
// of MSP STATUS and the LED's blink count) in words, for what a ground
// station shows and logs. The codes come from the firmware's header; only
// the words are written here.
#pragma once

#include <string>

namespace upright::groundstation {

struct FaultName {
  int code = 0;
  std::string name;      // one word for a CSV column: "none", "fall", "imu_absent", ...
  std::string meaning;   // a sentence for a person
};

// A code the table does not know (a newer firmware) gets the name
// "fault_<code>" and says so, rather than being dropped.
FaultName fault_name(int code);

}  // namespace upright::groundstation
