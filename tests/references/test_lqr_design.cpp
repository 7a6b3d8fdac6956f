// The LQR reference's design on the linear model: the steady drift it tracks
// a speed command along, and its loop against the augmented model it was
// designed on (one period of delay, the held input as controller state).
#include <gtest/gtest.h>

#include <cmath>

#include "upright/lqr_reference.hpp"
#include "upright/spec_loader.hpp"

namespace {

using namespace upright;
using namespace upright::references;

const LqrPlantModel& seed_plant() {
  static const LqrPlantModel p = make_lqr_plant_model(load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml"));
  return p;
}

const LqrPlantModel& dc_plant() {
  static const LqrPlantModel p =
      make_lqr_plant_model(load_spec(std::string(UPRIGHT_MODELS_DIR) + "/dc-encoder-robot.yaml"));
  return p;
}

TEST(LqrDesign, SpeedDriftIsASteadyStateOfTheLinearPlant) {
  for (const LqrPlantModel* p : {&seed_plant(), &dc_plant()}) {
    const Eigen::VectorXd residual = p->model.A * p->drift_offset + p->model.B * p->drift_input - p->drift_rate;
    EXPECT_LT(residual.norm(), 1e-6 * p->drift_rate.norm()) << p->spec.name;
    const int rate = p->model.state_index("wheel_rate_left_rad_s");
    EXPECT_NEAR(p->drift_offset[rate], 1 / 0.030, 1e-9);  // 1 m/s on 60 mm wheels
  }
  // The stepper's commanded rotor speed is the wheel's at steady speed.
  EXPECT_NEAR(seed_plant().drift_input[0], 1 / 0.030, 1e-6);
  // The dc motor's duty is mostly back-EMF: 1 m/s is 33.3 rad/s of a wheel
  // whose no-load speed is 11.1 V / 0.011 V s / 30 = 33.6 rad/s.
  EXPECT_NEAR(dc_plant().drift_input[0], (1 / 0.030) / (11.1 / 0.011 / 30), 0.01);
}

TEST(LqrDesign, StepperInputLimitsAreTheSpecs) {
  const LqrPlantModel& p = seed_plant();
  EXPECT_NEAR(p.input_limit, 20000 * 2 * pi / 3200, 1e-9);  // 20 k steps/s at 1/16 of 200 steps
  EXPECT_EQ(p.accel_limit_rad_s2, 300);
  EXPECT_EQ(dc_plant().input_limit, 1.0);
}

// Away from the limits the loop is the linear closed loop it was designed on:
// z+ = (Az - Bz K) z with the held input as the last two states.
TEST(LqrDesign, LoopMatchesTheAugmentedModelAndDelaysByOnePeriod) {
  for (const LqrPlantModel* p : {&seed_plant(), &dc_plant()}) {
    const LqrDesign d = design_lqr(*p, LqrReferenceWeights{});
    EXPECT_LT(d.spectral_radius, 1.0) << p->spec.name;
    const int n = p->states();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    x[p->model.state_index("tilt_rad")] = 1e-4;
    LqrLoop loop(*p, d);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n + 2);
    z.head(n) = x;
    const Eigen::VectorXd u0 = loop.applied();
    EXPECT_EQ(u0.norm(), 0.0);  // nothing held before the first output
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d held = loop.applied();
      const Eigen::Vector2d next = loop.step(x, k);
      x = p->Ad * x + p->Bd * held;
      Eigen::VectorXd zn(n + 2);
      zn.head(n) = p->Ad * z.head(n) + p->Bd * z.tail(2);
      const Eigen::Vector2d feedback = -d.K * z;
      zn.tail(2) = p->actuator == ActuatorType::stepper ? Eigen::Vector2d(z.tail(2) + p->period_s * feedback)
                                                        : feedback;
      z = zn;
      EXPECT_NEAR((next - z.tail(2)).norm(), 0.0, 1e-9 * (1 + next.norm())) << p->spec.name << " k=" << k;
    }
    EXPECT_NEAR((x - z.head(n)).norm(), 0.0, 1e-9) << p->spec.name;
  }
}

}  // namespace
