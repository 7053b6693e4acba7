#include <gtest/gtest.h>

#include <cmath>

#include "middleway_sim/core/longitudinal_dynamics.h"

using middleway_sim::DynamicsParams;
using middleway_sim::LongitudinalDynamics;

namespace {
DynamicsParams no_drag() {
  DynamicsParams p;
  p.rolling_drag_mps2 = 0.0;
  p.aero_drag_per_m = 0.0;
  return p;
}
}  // namespace

TEST(LongitudinalDynamics, ActuatorLagReaches63PercentAfterOneTimeConstant) {
  DynamicsParams p = no_drag();
  p.actuator_lag_s = 0.5;
  LongitudinalDynamics car(p);
  car.reset(0.0, 20.0);
  for (int i = 0; i < 50; ++i) car.step(1.0, 0.01);  // 0.5 s
  EXPECT_NEAR(car.actuator_accel_mps2(), 1.0 - std::exp(-1.0), 1e-6);
  for (int i = 0; i < 500; ++i) car.step(1.0, 0.01);
  EXPECT_NEAR(car.accel_mps2(), 1.0, 1e-3);
}

TEST(LongitudinalDynamics, RequestsAreClampedToTheCarsLimits) {
  LongitudinalDynamics car(no_drag());
  car.reset(0.0, 20.0);
  for (int i = 0; i < 1000; ++i) car.step(10.0, 0.01);
  EXPECT_NEAR(car.accel_mps2(), 2.0, 1e-3);
  car.reset(0.0, 30.0);
  for (int i = 0; i < 500; ++i) car.step(-10.0, 0.01);
  EXPECT_NEAR(car.accel_mps2(), -3.5, 1e-3);
  EXPECT_GE(car.accel_mps2(), -3.5 - 1e-9);
}

TEST(LongitudinalDynamics, BrakingStopsAndNeverReverses) {
  LongitudinalDynamics car;
  car.reset(100.0, 5.0);
  double last_pos = car.position_m();
  for (int i = 0; i < 2000; ++i) {
    car.step(-3.0, 0.01);
    ASSERT_GE(car.speed_mps(), 0.0);
    ASSERT_GE(car.position_m(), last_pos);
    last_pos = car.position_m();
  }
  EXPECT_EQ(car.speed_mps(), 0.0);
  EXPECT_EQ(car.accel_mps2(), 0.0);
  // Stopping distance from 5 m/s at about -3 m/s^2 with the lag: between v^2/2a and a bit more.
  EXPECT_GT(car.position_m() - 100.0, 25.0 / 6.0);
  EXPECT_LT(car.position_m() - 100.0, 25.0 / 6.0 + 5.0 * 0.4 + 0.5);
  // Standing with a negative request keeps it standing.
  const double stopped_at = car.position_m();
  for (int i = 0; i < 100; ++i) car.step(-1.0, 0.01);
  EXPECT_EQ(car.position_m(), stopped_at);
}

TEST(LongitudinalDynamics, DragSlowsACoastingCar) {
  DynamicsParams p;
  LongitudinalDynamics car(p);
  car.reset(0.0, 30.0);
  car.step(0.0, 0.01);
  EXPECT_NEAR(car.accel_mps2(), -(p.rolling_drag_mps2 + p.aero_drag_per_m * 900.0), 1e-6);
  EXPECT_LT(car.speed_mps(), 30.0);
  EXPECT_EQ(car.drag_mps2(0.0), 0.0);
}

TEST(LongitudinalDynamics, ConstantAccelerationIntegratesExactly) {
  DynamicsParams p = no_drag();
  p.actuator_lag_s = 1e-4;  // effectively no lag
  LongitudinalDynamics car(p);
  car.reset(0.0, 10.0);
  for (int i = 0; i < 1000; ++i) car.step(1.0, 0.01);  // 10 s
  EXPECT_NEAR(car.speed_mps(), 20.0, 1e-3);
  EXPECT_NEAR(car.position_m(), 10.0 * 10.0 + 0.5 * 1.0 * 100.0, 0.05);
}

TEST(LongitudinalDynamics, NonFiniteRequestIsTreatedAsZero) {
  LongitudinalDynamics car(no_drag());
  car.reset(0.0, 10.0);
  car.step(std::nan(""), 0.1);
  EXPECT_TRUE(std::isfinite(car.speed_mps()));
  EXPECT_NEAR(car.speed_mps(), 10.0, 1e-9);
}

TEST(LongitudinalDynamics, RejectsNonsenseParameters) {
  DynamicsParams p;
  p.actuator_lag_s = 0.0;
  EXPECT_THROW(LongitudinalDynamics{p}, std::invalid_argument);
  p = DynamicsParams{};
  p.accel_min_mps2 = 1.0;
  EXPECT_THROW(LongitudinalDynamics{p}, std::invalid_argument);
}
