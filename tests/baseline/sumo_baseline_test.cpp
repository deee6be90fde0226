// The SUMO baseline (SUMO's Krauss leader and CACC followers on the scenario's corridor) on
// the short platoon scenario and on paper-I: every vehicle finishes, nothing collides, the
// leader never exceeds the speed limit, every follower keeps a positive gap, and each
// vehicle's energy from greenwave's model lies between physical bounds of its trip. Every
// step beyond a class's limits is named in that vehicle's note. With the corridor's yellow
// (SUMO's default) nobody on paper-I is emergency-stopped or crosses in red; with the paper's
// lights as they are (no yellow) vehicle 13 is, and its row says so.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "sim_host/baseline/sumo_baseline.hpp"
#include "sim_host/baseline/sumo_yellow.hpp"
#include "sim_host/results/summary_writer.hpp"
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

// SUMO's emergency deceleration of the baseline's vehicle types (sumo_baseline.cpp).
double emergency_decel(const gw::model::VehicleParams& p) { return std::max(9.0, -p.accel_min_mps2); }

// A vehicle whose max |a| is beyond its class's limits has a note that says what SUMO did; one
// beyond even SUMO's emergency deceleration was stopped by SUMO within a step.
void expect_excess_noted(const Scenario& s, const VehicleResult& v) {
  const auto& p = s.vehicle(v.index - 1);
  if (v.max_abs_accel_mps2 > std::max(p.accel_max_mps2, -p.accel_min_mps2) + kBaselineLimitToleranceMps2) {
    EXPECT_FALSE(v.note.empty()) << "max |a| " << v.max_abs_accel_mps2;
  }
  if (v.max_abs_accel_mps2 > emergency_decel(p) + kBaselineLimitToleranceMps2) {
    EXPECT_NE(v.note.find("SUMO emergency stop at"), std::string::npos) << v.note;
  }
}

std::string text_of(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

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
    expect_excess_noted(s, v);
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
  const std::string dir = temp_dir("paper-I");
  const RunResult r = run_sumo_baseline(s, {dir});
  check_baseline(s, r);
  // SUMO's drivers do not plan for the lights: at least one vehicle is stopped by a red.
  int stops = 0;
  for (const auto& v : r.vehicles) stops += v.stops;
  EXPECT_GT(stops, 0);
  // The corridor's signals end each green with SUMO's 4 s yellow at 60 km/h; green and yellow
  // are the scenario's green, the red is the scenario's red.
  const std::string tll = text_of(dir + "/corridor.tll.xml");
  EXPECT_NE(tll.find("<phase duration=\"68.000\" state=\"G\"/>\n    <phase duration=\"4.000\" state=\"y\"/>\n"
                     "    <phase duration=\"88.000\" state=\"r\"/>"),
            std::string::npos)
      << tll;
  // With the yellow, every driver can stop for the red or clears the line before it: nobody
  // crosses in red and SUMO stops nobody within a step, so nobody brakes beyond SUMO's
  // emergency deceleration (without it, vehicle 13 met light 1's switch at 15.3 m/s, 5 m before
  // the line: SUMO braked it at 9 m/s², then stopped it on the line from 11.9 m/s within one
  // step, |a| 1192 m/s², and the metrics counted a red crossing).
  for (const auto& v : r.vehicles) {
    SCOPED_TRACE("vehicle " + std::to_string(v.index));
    EXPECT_EQ(v.red_crossings, 0);
    EXPECT_EQ(v.note.find("emergency stop"), std::string::npos) << v.note;
    EXPECT_LE(v.max_abs_accel_mps2, emergency_decel(s.vehicle(v.index - 1)) + kBaselineLimitToleranceMps2);
  }
}

// The paper's lights as they are, without a yellow: SUMO's drivers meet light 1's switch at
// speed, SUMO emergency-stops one of them on the line, and that vehicle's row says so.
TEST(SumoBaseline, PaperIWithoutYellowNamesTheEmergencyStop) {
  const Scenario s = load_scenario("paper-I");
  SumoBaselineOptions o;
  o.work_dir = temp_dir("paper-I-no-yellow");
  o.yellow_s = 0.0;
  const RunResult r = run_sumo_baseline(s, o);
  check_baseline(s, r);
  const VehicleResult* stopped = nullptr;
  for (const auto& v : r.vehicles)
    if (v.note.find("SUMO emergency stop at") != std::string::npos) stopped = &v;
  ASSERT_NE(stopped, nullptr) << "no vehicle noted an emergency stop";
  EXPECT_GT(stopped->max_abs_accel_mps2, emergency_decel(s.vehicle(stopped->index - 1)));
  std::ostringstream table;
  print_summary(r, table);
  const std::string txt = table.str();
  EXPECT_NE(txt.find(" coll note\n"), std::string::npos) << txt;
  const std::string row = fmt::format("{:>3} ", stopped->index);
  bool found = false;
  std::istringstream lines(txt);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind(row, 0) == 0) {
      found = true;
      EXPECT_NE(l.find(stopped->note), std::string::npos) << l;
    }
  EXPECT_TRUE(found) << txt;
}

// A run without notes keeps the table as it was: no note column.
TEST(SumoBaseline, NoNoteColumnWithoutNotes) {
  RunResult r;
  r.vehicles.resize(2);
  std::ostringstream table;
  print_summary(r, table);
  EXPECT_EQ(table.str().find("note"), std::string::npos) << table.str();
}

TEST(SumoBaseline, RefusesAYellowThatDoesNotFitTheGreen) {
  Scenario s = load_scenario(source("tests/strategy/platoon_short.toml"));
  s.lights[0].green_s = sumo_default_yellow_s(s.route.speed_limit_mps);
  EXPECT_NE(yellow_refusal(s, sumo_default_yellow_s(s.route.speed_limit_mps)).find("light 1 has 4 s of green"),
            std::string::npos);
  EXPECT_THROW(run_sumo_baseline(s, {temp_dir("short-green")}), SumoError);
  EXPECT_EQ(yellow_refusal(s, 3.9), "");
}

TEST(SumoBaseline, RefusesABrokenWorkDir) {
  const Scenario s = load_scenario(source("tests/strategy/platoon_short.toml"));
  EXPECT_THROW(run_sumo_baseline(s, {"/proc/greenwave-no-such-dir"}), SumoError);
}
