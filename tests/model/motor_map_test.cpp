// Motor map lookup: exact at grid points, bilinear between them, clamped outside.
#include <gtest/gtest.h>

#include "firmware/model/motor_map.hpp"
#include "tests/support/paper_vehicles.hpp"

using namespace gw::model;

TEST(MotorMap, GridPointsEqualLossModel) {
  const auto loss = gw::test::paper_light().motor;
  const MotorMap map(loss);
  // Grid steps: 500/100 = 5 N·m and 400/40 = 10 rad/s. Point (i=20, j=15) = (100 N·m, 150 rad/s):
  // η = 15000 / (15000 + 0.05·10⁴ + 1·150 + 2e-6·150³ + 60) = 15000 / 15716.75 = 0.954396.
  EXPECT_NEAR(map.efficiency(100.0, 150.0), 0.954396, 1e-6);
  EXPECT_NEAR(map.efficiency(100.0, 150.0), loss_model_efficiency(loss, 100.0, 150.0), 1e-6);
}

TEST(MotorMap, BilinearBetweenGridPoints) {
  const auto loss = gw::test::paper_light().motor;
  const MotorMap map(loss);
  // Midway in both axes between (100, 150) and (105, 160): the mean of the four corners.
  const double c00 = map.at(20, 15), c01 = map.at(20, 16), c10 = map.at(21, 15), c11 = map.at(21, 16);
  EXPECT_NEAR(map.efficiency(102.5, 155.0), 0.25 * (c00 + c01 + c10 + c11), 1e-9);
  // A quarter along torque, on a speed grid line: 0.75·c00 + 0.25·c10.
  EXPECT_NEAR(map.efficiency(101.25, 150.0), 0.75 * c00 + 0.25 * c10, 1e-9);
}

TEST(MotorMap, ClampedOutsideAndFloored) {
  const auto loss = gw::test::paper_light().motor;
  const MotorMap map(loss);
  // Beyond T_max and ω_max the edge value is used; negative torque uses |T|.
  EXPECT_DOUBLE_EQ(map.efficiency(900.0, 150.0), map.efficiency(500.0, 150.0));
  EXPECT_DOUBLE_EQ(map.efficiency(100.0, 1000.0), map.efficiency(100.0, 400.0));
  EXPECT_DOUBLE_EQ(map.efficiency(-100.0, 150.0), map.efficiency(100.0, 150.0));
  // At the origin the loss model gives 0; the lookup never returns below the floor.
  EXPECT_DOUBLE_EQ(map.efficiency(0.0, 0.0), MotorMap::kMinEfficiency);
}

TEST(MotorMap, HeavyMapLessEfficientAtHighTorque) {
  const MotorMap light(gw::test::paper_light().motor), heavy(gw::test::paper_heavy().motor);
  // 400 N·m, 100 rad/s: light 40000/(40000+8000+100+2+60) = 0.8305; heavy
  // 40000/(40000+22400+400+4+400) = 0.6329 — the heavy car's motor works hard near its limit.
  EXPECT_NEAR(light.efficiency(400.0, 100.0), 0.8305, 1e-4);
  EXPECT_NEAR(heavy.efficiency(400.0, 100.0), 0.6329, 1e-4);
}
