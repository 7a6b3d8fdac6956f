// The wiring self-test (MSP WIRING_TEST, and the first boot of a flash): with
// the robot held upright by hand, gravity in the accelerometer checks how the
// IMU is mounted, then a short forward pulse on each wheel in turn checks that
// motor's direction by the body's reaction in the pitch gyro and, where the
// robot has encoders, by the sign of the count.
//
// Why the gyro sees a wheel: the motor turns the wheel forward (about +y, the
// body frame's left axis) by pushing back on the stator, so a wheel spun up
// forward pitches a loosely held body backward (negative pitch rate, forward
// lean being positive). Angular momentum about the axle is shared: the body
// turns by -(wheel inertia / body inertia) x the wheel's angle, so the sum of
// the pitch rate over the pulse (the body's angle) is negative and grows with
// the wheel's travel. A hand that clamps the body rigidly takes the reaction
// and leaves nothing to see: the test assumes a hand that holds the robot
// from falling, not still against the motors.
//
// Plain C++ without registers, so the host tests it; the thresholds come as
// a Limits type with static constexpr members (no RAM for a configuration:
// the firmware has a few dozen bytes left).
#pragma once

#include <stdint.h>

#include "safety/fault_code.hpp"
#include "safety/health_monitor.hpp"

namespace upright { namespace fw {

// What tells a wheel's direction besides the gyro.
enum WiringFeedback : uint8_t {
  kWiringGyroOnly,          // steppers: the emitted steps say nothing about the wheel
  kWiringGyroAndEncoders,   // DC motors with quadrature encoders
};

enum WiringPhase : uint8_t {
  kWiringIdle,        // not asked for, or finished (fault() holds the verdict)
  kWiringWaitHeld,    // waiting for the robot to be held upright and still
  kWiringPulseLeft,
  kWiringPulseRight,
};

// The direction one pulse showed.
enum WiringSign : int8_t { kWiringBackward = -1, kWiringNone = 0, kWiringForward = 1 };

// What one wheel's pulse showed: the body's reaction and both encoders'
// change (a pulse meant for the left wheel that moves the right encoder
// says the motors are swapped).
struct WheelReaction {
  int8_t gyro;            // WiringSign
  int16_t encoder_left;   // counts over the observation
  int16_t encoder_right;
};

struct WheelDrive {
  int16_t left;
  int16_t right;
};

inline int8_t wiring_sign(int32_t value, int32_t threshold) {
  if (value >= threshold) return kWiringForward;
  if (value <= -threshold) return kWiringBackward;
  return kWiringNone;
}

inline int16_t magnitude(int16_t counts) { return counts < 0 ? static_cast<int16_t>(-counts) : counts; }

// The verdict from the two pulses: kFaultNone when both wheels went forward.
// Without encoders, a motor swap cannot be seen (both wheels pitch the body
// alike), and both wheels backward is read as the IMU turned 180 degrees
// about z (one fault, rather than both motors reversed).
inline uint8_t wiring_verdict(const WheelReaction& left, const WheelReaction& right, int16_t encoder_min_counts,
                              WiringFeedback feedback) {
  if (feedback == kWiringGyroOnly) {
    if (left.gyro == kWiringNone || right.gyro == kWiringNone) return kFaultWiringTest;
    if (left.gyro == kWiringBackward && right.gyro == kWiringBackward) return kFaultImuMounting;
    if (left.gyro == kWiringBackward || right.gyro == kWiringBackward) return kFaultMotorReversed;
    return kFaultNone;
  }
  // The pulse that turned the other wheel further than its own, both times:
  // swapped. (The other wheel turns too, less: the body it moves rolls it.)
  if (magnitude(left.encoder_right) > magnitude(left.encoder_left) &&
      magnitude(right.encoder_left) > magnitude(right.encoder_right))
    return kFaultMotorsSwapped;
  const int8_t left_own = wiring_sign(left.encoder_left, encoder_min_counts);
  const int8_t right_own = wiring_sign(right.encoder_right, encoder_min_counts);
  if (left_own == kWiringNone || right_own == kWiringNone) return kFaultWiringTest;  // a wheel did not turn
  // The encoders counted forward, the gyro saw both wheels backward: the IMU is turned.
  if (left_own == kWiringForward && right_own == kWiringForward && left.gyro == kWiringBackward &&
      right.gyro == kWiringBackward)
    return kFaultImuMounting;
  uint8_t verdict = kFaultNone;
  const WheelReaction* reactions[2] = {&left, &right};
  const int8_t own[2] = {left_own, right_own};
  for (uint8_t w = 0; w < 2; ++w) {
    const int8_t gyro = reactions[w]->gyro;
    if (gyro == kWiringBackward) {
      verdict = worse_fault(verdict, kFaultMotorReversed);  // whatever the encoder says, the motor ran backward
    } else if (own[w] == kWiringBackward) {
      // Forward by the gyro, backward by the count: channels A and B are swapped.
      // Without a reaction the count alone cannot tell a swap from a reversed motor.
      verdict = worse_fault(verdict, gyro == kWiringForward ? uint8_t(kFaultEncoderSwapped) : uint8_t(kFaultWiringTest));
    }
  }
  return verdict;
}

// Limits: static constexpr members
//   uint16_t kHoldSamples;       held upright and still this long before the first pulse
//   int16_t kGravityMinLsb;      |accel z| at least this: gravity along z (sign: up or upside down)
//   int16_t kCrossMaxLsb;        |accel x|, |accel y| at most this
//   int16_t kStillRateLsb;       |pitch rate about the bias| at most this while waiting
//   uint16_t kPulseSamples;      the wheel is commanded for this long ...
//   uint16_t kObserveSamples;    ... and watched this long from the pulse's start (>= kPulseSamples)
//   int16_t kPulseCommand;       forward, in the actuator's unit (steps/s or PWM counts)
//   int32_t kReactionMin;        |sum of the pitch rate over the observation| (LSB x samples) for a reaction
//   int16_t kEncoderMinCounts;   |count change| for a wheel that turned
//   WiringFeedback kFeedback;
template <class Limits>
class WiringCheck {
 public:
  // Starts (again): the verdict is "not confirmed" until it ends.
  void start() {
    phase_ = kWiringWaitHeld;
    count_ = 0;
    fault_ = kFaultWiringTest;
  }
  WiringPhase phase() const { return static_cast<WiringPhase>(phase_); }
  bool running() const { return phase_ != kWiringIdle; }
  // kFaultWiringTest while it runs or when it could not decide, a wiring
  // fault, or kFaultNone once passed (or never run).
  uint8_t fault() const { return fault_; }
  const WheelReaction& reaction(uint8_t wheel) const { return reactions_[wheel]; }
  // The pitch rate's sum over the last finished observation (LSB x samples).
  int32_t last_reaction_sum() const { return sum_; }

  // One control step: the sample, its pitch rate about the calibrated bias
  // (LSB), the wheel positions (encoder counts or steps; the low 16 bits
  // suffice over a pulse). Returns the wheels' command; the caller enables
  // the drivers while a pulse phase runs.
  WheelDrive update(const ImuSample& sample, int16_t pitch_rate, int16_t wheel_left, int16_t wheel_right) {
    WheelDrive drive = {0, 0};
    if (phase_ == kWiringWaitHeld) {
      wait_held(sample, pitch_rate, wheel_left, wheel_right);
    } else if (phase_ != kWiringIdle) {
      const bool left = phase_ == kWiringPulseLeft;
      if (count_ < Limits::kPulseSamples) {
        if (left) {
          drive.left = Limits::kPulseCommand;
        } else {
          drive.right = Limits::kPulseCommand;
        }
      }
      sum_ += pitch_rate;
      if (++count_ >= Limits::kObserveSamples) {
        WheelReaction& r = reactions_[left ? 0 : 1];
        // Forward spin-up pitches the body backward: a negative sum is "forward".
        r.gyro = wiring_sign(-sum_, Limits::kReactionMin);
        r.encoder_left = static_cast<int16_t>(wheel_left - start_left_);
        r.encoder_right = static_cast<int16_t>(wheel_right - start_right_);
        if (left) {
          begin_pulse(kWiringPulseRight, wheel_left, wheel_right);
        } else {
          finish(wiring_verdict(reactions_[0], reactions_[1], Limits::kEncoderMinCounts, Limits::kFeedback));
        }
      }
    }
    return drive;
  }

 private:
  // Gravity's direction in the sensor: up (+z), upside down (-z), or neither.
  enum Orientation : uint8_t { kNeither, kUpright, kUpsideDown };  // kNeither 0: the object starts all zero, in .bss

  static uint8_t orientation(const ImuSample& s) {
    const bool level = s.accel[0] <= Limits::kCrossMaxLsb && s.accel[0] >= -Limits::kCrossMaxLsb &&
                       s.accel[1] <= Limits::kCrossMaxLsb && s.accel[1] >= -Limits::kCrossMaxLsb;
    if (!level) return kNeither;
    if (s.accel[2] >= Limits::kGravityMinLsb) return kUpright;
    if (s.accel[2] <= -Limits::kGravityMinLsb) return kUpsideDown;
    return kNeither;
  }

  // A robot lying on its side or face shows gravity along x or y: it is
  // waited for, not judged (the test asks to be held upright). Upside down
  // along z is judged: nobody holds a two-wheeler on its head to be tested.
  void wait_held(const ImuSample& s, int16_t pitch_rate, int16_t wheel_left, int16_t wheel_right) {
    const uint8_t o = orientation(s);
    const bool still = pitch_rate <= Limits::kStillRateLsb && pitch_rate >= -Limits::kStillRateLsb;
    if (o == kNeither || !still || o != held_) {
      held_ = o;
      count_ = 0;
      return;
    }
    if (++count_ < Limits::kHoldSamples) return;
    if (o == kUpsideDown) {
      finish(kFaultImuMounting);
    } else {
      begin_pulse(kWiringPulseLeft, wheel_left, wheel_right);
    }
  }

  void begin_pulse(uint8_t phase, int16_t wheel_left, int16_t wheel_right) {
    phase_ = phase;
    count_ = 0;
    sum_ = 0;
    start_left_ = wheel_left;
    start_right_ = wheel_right;
  }

  void finish(uint8_t verdict) {
    phase_ = kWiringIdle;
    fault_ = verdict;
  }

  uint8_t phase_ = kWiringIdle;
  uint8_t held_ = kNeither;
  uint8_t fault_ = kFaultNone;
  uint16_t count_ = 0;
  int32_t sum_ = 0;
  int16_t start_left_ = 0;
  int16_t start_right_ = 0;
  WheelReaction reactions_[2] = {{0, 0, 0}, {0, 0, 0}};
};

}}  // namespace upright::fw
