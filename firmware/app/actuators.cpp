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
  stepper_command(step_command(g_left, kStepTimer), step_command(g_right, kStepTimer));
  stepper_enable(enabled);
}

void actuators_wheels(int32_t& left, int32_t& right) { stepper_positions(left, right); }

#endif

int16_t actuators_commanded_left() { return g_left; }
int16_t actuators_commanded_right() { return g_right; }

}}  // namespace upright::fw
