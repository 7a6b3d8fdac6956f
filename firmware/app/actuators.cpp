#include "app/actuators.hpp"

#include "upright_firmware_config.hpp"

#if UPRIGHT_CONFIG_DC_MOTOR
#include "drivers/dc_motor.hpp"
#else
#include "drivers/stepper.hpp"
#include "motion/step_rate.hpp"
#endif

namespace upright { namespace fw {

namespace {

int16_t g_left;
int16_t g_right;

#if !UPRIGHT_CONFIG_DC_MOTOR
const StepTimerConfig kStepTimer = make_step_timer(config::kStepTimerHz, config::kMaxStepRateHz);

// The step interrupts count pulses in 8 bits, read every control step
// (drivers/stepper.hpp): a quarter of the range per step leaves room for
// late steps.
static_assert(config::kMaxStepRateHz / config::kControlRateHz <= 64,
              "more than 64 steps per control period: widen the step count");

// A wheel's period is converted only when its rate changes (about 250
// cycles a wheel; at a steady speed or on the stand, most steps keep it).
struct WheelCommand {
  int16_t rate;
  StepCommand step;
  // Returns whether the command changed.
  bool update(int16_t new_rate) {
    if (new_rate == rate) return false;
    rate = new_rate;
    step = step_command(new_rate, kStepTimer);
    return true;
  }
};
WheelCommand g_left_command = {0, {0, true, false}};  // step_command(0): stopped
WheelCommand g_right_command = {0, {0, true, false}};
#endif

}  // namespace

#if UPRIGHT_CONFIG_DC_MOTOR

void actuators_init() { dc_motor_init(); }

void actuators_apply(int16_t left, int16_t right, bool enabled) {
  g_left = enabled ? left : 0;
  g_right = enabled ? right : 0;
  dc_motor_command(g_left, g_right);
  dc_motor_enable(enabled);
}

void actuators_wheels(int32_t& left, int32_t& right) {
  left = dc_encoder_left();
  right = dc_encoder_right();
}

#else

void actuators_init() { stepper_init(config::kMs1High, config::kMs2High, config::kMs3High); }

void actuators_apply(int16_t left, int16_t right, bool enabled) {
  // The generated controller limits the forward acceleration; the slew here
  // also bounds what the turn adds, so no command asks for more than the
  // motors can follow without losing steps.
  g_left = enabled ? slew_step_rate(g_left, left, config::kMaxStepRateDelta) : 0;
  g_right = enabled ? slew_step_rate(g_right, right, config::kMaxStepRateDelta) : 0;
  // Only this function commands the drivers: unchanged rates leave them as they are.
  const bool left_changed = g_left_command.update(g_left);
  const bool right_changed = g_right_command.update(g_right);
  if (left_changed || right_changed) stepper_command(g_left_command.step, g_right_command.step);
  stepper_enable(enabled);
}

void actuators_wheels(int32_t& left, int32_t& right) { stepper_positions(left, right); }

#endif

int16_t actuators_commanded_left() { return g_left; }
int16_t actuators_commanded_right() { return g_right; }

}}  // namespace upright::fw
