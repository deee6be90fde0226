// The SUMO plant (embedded libsumo) on the scenario's generated corridor: SUMO's signal
// programs give the scenario's SPaT at every tick, the platoon stands at its release
// positions with the radar gaps of the built-in plant, a network that disagrees with the
// scenario is refused, and the paper runs on SUMO match the built-in plant's within the
// tolerances docs/sumo.md states.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/world/platoon_layout.hpp"
#include "sim_host/world/sumo_corridor.hpp"
#include "sim_host/world/sumo_plant.hpp"
#include "sim_host/world/world.hpp"

using namespace gw::sim;

namespace {

// A scratch folder per test, removed when the test binary exits.
std::string temp_dir(const std::string& tag) {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("gw_sumo_test_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static Root root;
  const auto d = root.path / tag;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

SumoPlantOptions corridor_options(const std::string& tag) {
  SumoPlantOptions o;
  o.work_dir = temp_dir(tag);
  return o;
}

// Tolerances of SUMO against the built-in plant on the empty corridor (docs/sumo.md).
constexpr double kEnergyRelTol = 1e-4;
constexpr double kTimeTolS = 0.01;

}  // namespace

TEST(SumoPlant, CorridorSignalsAndReleaseStateAreTheScenarios) {
  const Scenario s = load_scenario("paper-II");
  auto plant = make_sumo_plant(s, corridor_options("spat"));
  ASSERT_EQ(plant->light_count(), s.lights.size());
  const auto pos = initial_positions(s);
  for (std::size_t i = 0; i < s.platoon.size(); ++i) {
    EXPECT_NEAR(plant->state(i).s_m, pos[i], 1e-6);
    EXPECT_EQ(plant->state(i).v_mps, 0.0);
    if (i > 0) {
      const auto r = plant->radar(i);
      ASSERT_TRUE(r.valid);
      EXPECT_NEAR(r.gap_m, pos[i - 1] - s.vehicle(static_cast<int>(i) - 1).length_m - pos[i], 1e-6);
    }
  }
  EXPECT_FALSE(plant->radar(0).valid);
  // Every tick over a whole cycle of both lights (stationary platoon).
  const double dt = s.rates.control_period_s;
  auto stand = [](std::size_t) { return 0.0; };
  for (long k = 0; k < 17200; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (std::size_t j = 0; j < s.lights.size(); ++j) {
      const auto got = plant->light(j, t);
      SCOPED_TRACE("light " + std::to_string(j + 1) + " at t = " + std::to_string(t));
      EXPECT_EQ(got.position_m, s.lights[j].position_m);
      EXPECT_EQ(got.green_s, s.lights[j].green_s);
      EXPECT_EQ(got.red_s, s.lights[j].red_s);
      // Away from the switching instants (floating point of k·dt), phase and time to change agree.
      const double ttc = s.lights[j].time_to_change(t);
      if (ttc > 1e-6 && ttc < s.lights[j].cycle_s() - 1e-6) {
        EXPECT_EQ(got.is_green(t), s.lights[j].is_green(t));
        EXPECT_NEAR(got.time_to_change(t), ttc, 1e-6);
      }
    }
    plant->step(CommandFn(stand));
  }
  EXPECT_EQ(plant->plant_collisions(), 0);
}

TEST(SumoPlant, NetworkThatDisagreesWithTheScenarioIsRefused) {
  const Scenario s = load_scenario("paper-II");
  const std::string dir = temp_dir("mismatch");
  const std::string cfg = write_sumo_corridor(s, dir, s.rates.control_period_s);
  Scenario moved = s;
  moved.lights[1].position_m += 50.0;
  SumoPlantOptions o;
  o.sumo_cfg = cfg;
  o.work_dir = dir;
  try {
    (void)make_sumo_plant(moved, o);
    FAIL() << "a light 50 m off was accepted";
  } catch (const SumoError& e) {
    EXPECT_NE(std::string(e.what()).find("is at 2000.00 m"), std::string::npos) << e.what();
  }
  o.route = "nowhere";
  try {
    (void)make_sumo_plant(s, o);
    FAIL() << "an unknown route was accepted";
  } catch (const SumoError& e) {
    EXPECT_NE(std::string(e.what()).find("no route 'nowhere' (routes: platoon)"), std::string::npos) << e.what();
  }
}

TEST(SumoPlant, PaperRunsMatchTheBuiltinPlant) {
  for (const char* name : {"paper-I", "paper-II"}) {
    const Scenario s = load_scenario(name);
    const RunResult ref = run_platoon(s);
    const RunResult sumo = run_platoon(s, make_sumo_plant(s, corridor_options(name)));
    ASSERT_EQ(sumo.vehicles.size(), ref.vehicles.size());
    for (std::size_t i = 0; i < ref.vehicles.size(); ++i) {
      const auto& a = ref.vehicles[i];
      const auto& b = sumo.vehicles[i];
      SCOPED_TRACE(std::string(name) + " vehicle " + std::to_string(i + 1));
      EXPECT_EQ(b.role, a.role);
      EXPECT_EQ(b.reason, a.reason);
      EXPECT_TRUE(b.finished);
      EXPECT_EQ(b.stops, 0);
      EXPECT_EQ(b.red_crossings, 0);
      EXPECT_EQ(b.collisions, 0);
      EXPECT_NEAR(b.energy_wh, a.energy_wh, kEnergyRelTol * a.energy_wh);
      EXPECT_NEAR(b.travel_time_s, a.travel_time_s, kTimeTolS);
      EXPECT_GE(b.min_gap_m, s.cacc.standstill_m - 1e-3);
    }
  }
}
