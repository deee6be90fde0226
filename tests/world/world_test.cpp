// The World on the built-in plant: it steps each vehicle's VehiclePlant by plant_substeps per
// control period, asks a vehicle's command just before it moves (so a command may read its
// predecessor at the end of the period), records metrics every tick and the series every
// 0.1 s, and its radar is the platoon predecessor.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/world/builtin_plant.hpp"
#include "sim_host/world/platoon_layout.hpp"
#include "sim_host/world/world.hpp"

using namespace gw::sim;

TEST(World, BuiltinPlantStepsLikeTheVehiclePlantsItHolds) {
  const Scenario s = load_scenario("paper-I");
  World w = make_builtin_world(s, "test");
  auto reference = make_platoon_plants(s);
  const std::size_t n = s.platoon.size();
  std::vector<double> u(n);
  for (long k = 0; k < 500; ++k) {
    for (std::size_t i = 0; i < n; ++i) u[i] = std::sin(0.01 * static_cast<double>(k) + static_cast<double>(i)) + 1.0;
    w.step(k, u);
    for (std::size_t i = 0; i < n; ++i)
      for (int j = 0; j < static_cast<int>(s.rates.plant_substeps); ++j) reference[i].step(u[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(w.state(i).s_m, reference[i].state().s_m);
    EXPECT_EQ(w.state(i).v_mps, reference[i].state().v_mps);
    EXPECT_EQ(w.plant().energy(i).total_wh, reference[i].energy().total_wh);
    if (i > 0) {
      const auto r = w.radar(i);
      EXPECT_TRUE(r.valid);
      EXPECT_DOUBLE_EQ(r.gap_m, bumper_gap(reference[i - 1], reference[i]));
      EXPECT_DOUBLE_EQ(r.gap_m, w.platoon_gap(i));
      EXPECT_DOUBLE_EQ(r.rel_speed_mps, reference[i - 1].state().v_mps - reference[i].state().v_mps);
    }
  }
  EXPECT_FALSE(w.radar(0).valid);
  // 500 ticks of 10 ms: a series row every 0.1 s, the last at t = 5 s, with the command given.
  EXPECT_DOUBLE_EQ(w.result().simulated_s, 5.0);
  ASSERT_EQ(w.result().series[3].size(), 50U);
  EXPECT_DOUBLE_EQ(w.result().series[3].back().t_s, 5.0);
  EXPECT_DOUBLE_EQ(w.result().series[3].back().u_mps2, u[3]);
  for (std::size_t j = 0; j < s.lights.size(); ++j) EXPECT_EQ(w.light(j, 12.0).green_s, s.lights[j].green_s);
}

TEST(World, CommandIsAskedJustBeforeTheVehicleMoves) {
  const Scenario s = load_scenario("paper-I");
  World w = make_builtin_world(s, "test");
  std::vector<double> predecessor_s_seen;
  std::vector<double> predecessor_s_before;
  for (std::size_t i = 0; i < s.platoon.size(); ++i) predecessor_s_before.push_back(w.state(i).s_m);
  auto command = [&](std::size_t i) {
    if (i > 0) predecessor_s_seen.push_back(w.state(i - 1).s_m);
    return 2.0;
  };
  w.step(0, CommandFn(command));
  // Vehicle i−1 has moved when vehicle i's command is asked.
  for (std::size_t i = 1; i < s.platoon.size(); ++i) {
    EXPECT_GT(predecessor_s_seen[i - 1], predecessor_s_before[i - 1]);
    EXPECT_EQ(predecessor_s_seen[i - 1], w.state(i - 1).s_m);
  }
}
