// Every input at its extremes and in random walks for 10^6 steps through
// one robot's generated controller, built with -fsanitize=undefined
// -fno-sanitize-recover: no signed overflow, no wrapping narrowing, every
// state inside the range the plan proved, saturation only at declared sites.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <random>

#include "controller.hpp"
#include "test_support.hpp"

unsigned long upright_saturations[32];
void upright_narrowing_overflow(long long value) {
  std::fprintf(stderr, "narrowing of %lld would wrap\n", value);
  std::abort();
}

namespace {

using namespace upright;
using namespace upright::fixedpoint;
namespace gen = UPRIGHT_GENERATED_NAMESPACE;

struct RangeCheck {
  const FixedPointPlan& plan;
  int violations = 0;
  void operator()(const char* name, int32_t raw) {
    const Signal& s = plan.signal(name);
    const double v = raw * s.format.lsb();
    if (v < s.lo - s.format.lsb() || v > s.hi + s.format.lsb()) {
      if (violations++ < 5) std::cerr << name << " = " << v << " outside [" << s.lo << ", " << s.hi << "]\n";
    }
  }
};

TEST(Overflow, MillionStepsOfExtremesAndRandomWalks) {
  const auto r = test::robot(UPRIGHT_GENERATED_ROBOT);
  const FixedPointPlan plan = analyse(r.spec, r.design);
  ASSERT_LE(plan.saturation_sites.size(), 32u);
  const int32_t delta = input_domain(r.design).encoder_delta_limit;
  std::mt19937_64 rng(2024);
  auto pick = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  gen::State s;
  gen::Inputs in = gen::Inputs();
  RangeCheck check{plan};
  const int16_t extremes[] = {-32768, 32767, 0, -1, 1};
  int32_t walk[3] = {0, 8192, 0};
  // Counters start near the wrap so that they wrap during the run.
  in.wheel_counts_left = INT32_MAX - 1000;
  in.wheel_counts_right = INT32_MIN + 1000;
  for (long step = 0; step < 1000000; ++step) {
    if (step % 20000 == 0) {
      const int32_t bias = static_cast<int32_t>(pick(0, 2)) == 0 ? INT32_MAX : static_cast<int32_t>(pick(INT32_MIN / 2, INT32_MAX / 2));
      gen::reset(s, step % 40000 == 0 ? -bias : bias);
      // Run-time gains anywhere in their settable range (and beyond: clamped).
      auto percent = [&] { return static_cast<uint8_t>(pick(0, 3) == 0 ? pick(0, 255) : gen::kMaxGainPercent); };
      gen::GainPercents p;
      p.speed_kp = percent();
      p.speed_ki = percent();
      p.angle_kp = percent();
      p.angle_ki = percent();
      p.angle_kd = percent();
      gen::set_gains(s, gen::gains_from_percent(p));
    }
    const int mode = static_cast<int>((step / 5000) % 3);
    int16_t* fields[] = {&in.accel_x, &in.accel_z, &in.gyro_y};
    for (int k = 0; k < 3; ++k) {
      if (mode == 0) {
        *fields[k] = extremes[pick(0, 4)];
      } else {
        walk[k] = std::clamp<int32_t>(walk[k] + static_cast<int32_t>(pick(-2000, 2000)), -32768, 32767);
        *fields[k] = static_cast<int16_t>(mode == 1 ? walk[k] : pick(-32768, 32767));
      }
    }
    const int64_t d = delta > 0 ? (mode == 0 ? (pick(0, 1) ? delta * 3 : -delta * 3) : pick(-delta, delta)) : pick(-50, 50);
    in.wheel_counts_left = static_cast<int32_t>(static_cast<uint32_t>(in.wheel_counts_left) + static_cast<uint32_t>(d));
    in.wheel_counts_right = static_cast<int32_t>(static_cast<uint32_t>(in.wheel_counts_right) - static_cast<uint32_t>(d));
    in.command_received = pick(0, 9) == 0;
    in.speed_command_mm_s = mode == 0 ? extremes[pick(0, 4)] : static_cast<int16_t>(pick(-32768, 32767));
    in.turn_command_dps = mode == 0 ? extremes[pick(0, 4)] : static_cast<int16_t>(pick(-32768, 32767));
    const gen::Outputs out = gen::step(s, in);
    check("tilt", s.tilt);
    check("tilt_rate", s.tilt_rate);
    check("speed_integral", s.speed_integral);
    check("angle_integral", s.angle_integral);
    check("wheel_speed", s.wheel_speed);
    check("speed_command", s.speed_command);
    check("turn_command", s.turn_command);
    check("tilt_setpoint", out.tilt_setpoint);
#if UPRIGHT_GENERATED_DC_MOTOR
    check("wheel_speed_left", s.wheel_speed_left);
    check("wheel_speed_right", s.wheel_speed_right);
    check("motor_integral_left", s.motor_integral_left);
    check("motor_error_left", s.motor_error_left);
    check("motor_error_right", s.motor_error_right);
    check("duty_left", out.duty_left);
    check("duty_right", out.duty_right);
#else
    check("step_rate_left", out.step_rate_left);
    check("step_rate_right", out.step_rate_right);
#endif
  }
  EXPECT_EQ(check.violations, 0);
  unsigned long total = 0;
  for (size_t i = 0; i < plan.saturation_sites.size(); ++i) {
    std::cout << "  saturations at " << plan.saturation_sites[i] << ": " << upright_saturations[i] << "\n";
    total += upright_saturations[i];
  }
  for (size_t i = plan.saturation_sites.size(); i < 32; ++i) EXPECT_EQ(upright_saturations[i], 0u);
  EXPECT_GT(total, 0u);  // the extremes did reach the clamps
  EXPECT_GT(upright_saturations[plan.saturation_site("GyroBias")], 0u);
}

}  // namespace
