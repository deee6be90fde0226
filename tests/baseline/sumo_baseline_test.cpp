// The SUMO baseline (SUMO's Krauss leader and CACC followers on the scenario's corridor) on
// the short platoon scenario and on paper-I: every vehicle finishes, nothing collides, the
// leader never exceeds the speed limit, every follower keeps a positive gap, and each
// vehicle's energy from greenwave's model lies between physical bounds of its trip.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim_host/baseline/sumo_baseline.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/world/sumo_plant.hpp"

using namespace gw::sim;

namespace {

std::string temp_dir(const std::string& tag) {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("gw_baseline_test_" + std::to_string(::getpid()));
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

std::string source(const std::string& rel) {
  const char* d = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(d ? d : ".") + "/" + rel;
}

// Energy bounds of one vehicle's trip over the route [Wh]. Lower: the battery supplies at
// least the rolling resistance over the route (paper eq. 2's μ m g cos θ term on flat ground)
// — recuperation gives back at most kinetic energy it was given. Upper: three times what
// driving at the speed limit over the route costs at the driveline efficiency — rolling and
// aerodynamic drag (paper eq. 2) plus one launch to the limit per start and per stop.
void expect_plausible_energy(const Scenario& s, const VehicleResult& v) {
  const auto& p = s.vehicle(v.index - 1);
  const double vl = s.route.speed_limit_mps, L = s.route.length_m, g = 9.81;
  const double rolling_j = p.rolling_coeff * p.mass_kg * g * L;
  const double aero_j = 0.5 * p.air_density * p.drag_coefficient * p.frontal_area_m2 * vl * vl * L;
  const double launches_j = (1 + v.stops) * 0.5 * p.mass_kg * vl * vl;
  EXPECT_GT(v.energy_wh, rolling_j / 3600.0) << "vehicle " << v.index;
  EXPECT_LT(v.energy_wh, 3.0 * (rolling_j + aero_j + launches_j) / p.driveline_eff / 3600.0) << "vehicle " << v.index;
}

// The corridor's network gives the lane's speed limit to 0.1 mm/s (sumo_corridor.cpp).
constexpr double kLimitRoundingMps = 5e-5;

void check_baseline(const Scenario& s, const RunResult& r) {
  ASSERT_TRUE(r.complete) << r.incomplete_reason;
  ASSERT_EQ(r.vehicles.size(), s.platoon.size());
  ASSERT_EQ(r.series.size(), s.platoon.size());
  EXPECT_EQ(r.plant_collisions, 0);
  const double t_min = s.route.length_m / s.route.speed_limit_mps;
  for (const auto& v : r.vehicles) {
    SCOPED_TRACE("vehicle " + std::to_string(v.index));
    EXPECT_TRUE(v.finished);
    EXPECT_EQ(v.collisions, 0);
    EXPECT_GT(v.travel_time_s, t_min);
    EXPECT_LE(v.max_speed_kmh, (s.route.speed_limit_mps + kLimitRoundingMps) * 3.6);
    expect_plausible_energy(s, v);
    if (v.index > 1) {
      EXPECT_GT(v.min_gap_m, 0.0);
    }
  }
  // The leader (Krauss at the limit) over its whole series, and the followers' gaps sample by sample.
  const TimeSeriesSample* fastest = &r.series[0].front();
  for (const auto& x : r.series[0])
    if (x.v_mps > fastest->v_mps) fastest = &x;
  EXPECT_LE(fastest->v_mps, s.route.speed_limit_mps + kLimitRoundingMps) << "leader at t = " << fastest->t_s;
  for (std::size_t i = 1; i < r.series.size(); ++i)
    for (const auto& x : r.series[i]) ASSERT_GT(x.gap_m, 0.0) << "vehicle " << i + 1 << " t = " << x.t_s;
  // The leader drives at the limit unless a light holds it: it reaches it.
  EXPECT_NEAR(r.vehicles[0].max_speed_kmh, s.route.speed_limit_mps * 3.6, 0.01);
}

}  // namespace

TEST(SumoBaseline, ShortPlatoonScenario) {
  const Scenario s = load_scenario(source("tests/strategy/platoon_short.toml"));
  const RunResult r = run_sumo_baseline(s, {temp_dir("short")});
  check_baseline(s, r);
  // Free at the limit from the start line (full acceleration, then the limit), the Krauss
  // leader would reach the light at 300 m after its 14 s of green: it stops at the red
  // instead of crossing it, and waits for the green.
  const auto& p = s.vehicle(0);
  const double v = s.route.speed_limit_mps, a = p.accel_max_mps2, x = s.lights[0].position_m;
  const double t_free = v / a + (x - v * v / (2 * a)) / v;
  ASSERT_FALSE(s.lights[0].is_green(t_free));
  EXPECT_EQ(r.vehicles[0].stops, 1);
  EXPECT_EQ(r.vehicles[0].red_crossings, 0);
  ASSERT_EQ(r.vehicles[0].light_arrival_s.size(), 1u);
  EXPECT_TRUE(s.lights[0].is_green(r.vehicles[0].light_arrival_s[0]));
}

TEST(SumoBaseline, PaperIWithItsLights) {
  const Scenario s = load_scenario("paper-I");
  const RunResult r = run_sumo_baseline(s, {temp_dir("paper-I")});
  check_baseline(s, r);
  // SUMO's drivers do not plan for the lights: at least one vehicle is stopped by a red.
  int stops = 0;
  for (const auto& v : r.vehicles) stops += v.stops;
  EXPECT_GT(stops, 0);
}

TEST(SumoBaseline, RefusesABrokenWorkDir) {
  const Scenario s = load_scenario(source("tests/strategy/platoon_short.toml"));
  EXPECT_THROW(run_sumo_baseline(s, {"/proc/greenwave-no-such-dir"}), SumoError);
}
