#include "upright/step_pulses.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace upright::verify {

namespace {
// firmware/drivers/stepper.cpp: TCCR1B = CS11 (codegen/avr's kStepTimerPrescaler).
constexpr double kStepTimerPrescaler = 8;
constexpr std::int64_t kSlowestPeriodTicks = 0xFFFF;
}  // namespace

StepTimer StepTimer::from_spec(const RobotSpec& spec) {
  StepTimer t;
  t.tick_hz = spec.mcu.clock_hz / kStepTimerPrescaler;
  t.max_rate_hz = std::lround(spec.actuator.stepper_driver.max_step_rate_hz);
  // motion/step_rate.hpp make_step_timer: ceil(tick_hz / (2 x 65535)).
  t.stop_below_hz = static_cast<long>(std::ceil(t.tick_hz / (2.0 * kSlowestPeriodTicks)));
  return t;
}

StepPulseTrain::StepPulseTrain(const StepTimer& timer, long position) : timer_(timer), position_(position) {}

// The timer's count at `time_s`; an instant computed a rounding error short
// of a tick still counts as that tick.
std::int64_t StepPulseTrain::tick_of(double time_s) const {
  return static_cast<std::int64_t>(std::floor(time_s * timer_.tick_hz + 1e-6));
}

void StepPulseTrain::command(double time_s, double rate_hz) {
  position_at(time_s);  // the pulses so far went the old way
  // The controller port rounds to whole steps/s (firmware/app/controller_port.cpp).
  const long rate = std::lround(rate_hz);
  if (rate == rate_) return;  // firmware/app/actuators.cpp: an unchanged rate leaves the timer alone
  rate_ = rate;
  const long magnitude = std::min(std::labs(rate), timer_.max_rate_hz);
  if (magnitude == 0 || magnitude < timer_.stop_below_hz) {
    running_ = false;  // the interrupt is switched off: the pending pulse never comes
    return;
  }
  const std::int64_t period =
      std::min(kSlowestPeriodTicks, static_cast<std::int64_t>(std::llround(timer_.tick_hz / magnitude)));
  // First step one period from now; a running wheel's pending pulse at most
  // one new period from now (firmware/drivers/stepper.cpp pulls it in).
  const std::int64_t soonest = tick_of(time_s) + period;
  next_pulse_tick_ = running_ ? std::min(next_pulse_tick_, soonest) : soonest;
  running_ = true;
  period_ticks_ = period;
  direction_ = rate > 0 ? 1 : -1;
}

long StepPulseTrain::position_at(double time_s) {
  if (!running_) return position_;
  const std::int64_t now = tick_of(time_s);
  if (now >= next_pulse_tick_) {
    const std::int64_t pulses = 1 + (now - next_pulse_tick_) / period_ticks_;
    position_ += direction_ * static_cast<long>(pulses);
    next_pulse_tick_ += pulses * period_ticks_;
  }
  return position_;
}

double StepPulseTrain::next_pulse_s() const {
  if (!running_) return std::numeric_limits<double>::infinity();
  return static_cast<double>(next_pulse_tick_) / timer_.tick_hz;
}

}  // namespace upright::verify
