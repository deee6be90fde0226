// Scenario files: the bundled ones load with the paper's values; malformed ones are rejected
#include <algorithm>
#include <fstream>
#include <sstream>
// with file, line and key.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "sim_host/cli/run_command.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

using namespace gw::sim;

TEST(ScenarioLoader, PaperTwoHasThePapersValues) {
  const Scenario s = load_scenario("paper-II");
  EXPECT_EQ(s.name, "paper-II");
  EXPECT_DOUBLE_EQ(s.route.length_m, 2500.0);
  EXPECT_NEAR(s.route.speed_limit_mps, 60.0 / 3.6, 1e-12);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_DOUBLE_EQ(s.lights[0].position_m, 600.0);
  EXPECT_DOUBLE_EQ(s.lights[0].green_s, 72.0);
  EXPECT_DOUBLE_EQ(s.lights[1].red_s, 95.0);
  ASSERT_EQ(s.platoon.size(), 20u);
  EXPECT_EQ(s.vehicle(15).vehicle_class, gw::model::VehicleClass::heavy);  // 16th is HC
  EXPECT_EQ(s.vehicle(14).vehicle_class, gw::model::VehicleClass::light);
  EXPECT_DOUBLE_EQ(s.vehicle(15).mass_kg, 1900.0);
  EXPECT_DOUBLE_EQ(s.vehicle(15).accel_max_mps2, 2.5);
  EXPECT_DOUBLE_EQ(s.cacc.gains.kp, 0.001);
  EXPECT_DOUBLE_EQ(s.cacc.gains.kd, 10.0);
  EXPECT_GT(s.weights.alpha, 0.0);
  EXPECT_EQ(load_scenario("paper-I").weights.alpha, 0.0);
}

namespace {
std::string paper_text() {
  const Scenario s = load_scenario("paper-II");
  std::ifstream in(s.source_path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "bad.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}
}  // namespace

TEST(ScenarioLoader, UnknownKeyNamesFileLineAndKey) {
  const auto text = replace(paper_text(), "t_max_s = 1000.0", "t_max_s = 1000.0\nt_maxx_s = 3.0");
  EXPECT_EQ(error_of(text), "bad.toml:" + std::to_string(line_of(text, "t_maxx_s")) + ": route.t_maxx_s: unknown key");
}

TEST(ScenarioLoader, WrongTypeNamesTheType) {
  const auto text = replace(paper_text(), "length_m = 2500.0", "length_m = \"long\"");
  EXPECT_EQ(error_of(text), "bad.toml:" + std::to_string(line_of(text, "length_m = \"long\"")) +
                                ": route.length_m: expected a number, got a string");
}

TEST(ScenarioLoader, LightBeyondRouteRejected) {
  const auto text = replace(paper_text(), "position_m = 2000.0", "position_m = 2600.0");
  const auto msg = error_of(text);
  EXPECT_NE(msg.find("bad.toml:" + std::to_string(line_of(text, "2600.0")) + ": lights[1].position_m: light must lie inside"),
            std::string::npos)
      << msg;
}

TEST(ScenarioLoader, MoreLightsThanAnEcuHoldsRejected) {
  // Nine lights where an ECU holds kMaxLights = 8: refused, not cut to eight.
  std::string lights;
  for (int i = 0; i < 9; ++i)
    lights += fmt::format("[[lights]]\nposition_m = {}.0\ngreen_s = 30.0\nred_s = 30.0\n\n", 100 + 200 * i);
  const auto first = paper_text().find("[[lights]]");
  const auto last = paper_text().find("[", paper_text().find("offset_s", paper_text().rfind("[[lights]]")));
  ASSERT_NE(first, std::string::npos);
  ASSERT_NE(last, std::string::npos);
  const std::string text = paper_text().substr(0, first) + lights + paper_text().substr(last);
  EXPECT_EQ(error_of(text), "bad.toml:" + std::to_string(line_of(text, "[[lights]]")) +
                                ": lights: 9 lights, but an ECU holds at most 8 (kMaxLights)");
}

TEST(ScenarioLoader, NegativeDurationRejected) {
  const auto text = replace(paper_text(), "red_s = 88.0", "red_s = -88.0");
  EXPECT_EQ(error_of(text), "bad.toml:" + std::to_string(line_of(text, "-88.0")) +
                                ": lights[0].red_s: duration must be ≥ 0");
}

TEST(ScenarioLoader, UnknownVehicleClassAndSyntaxError) {
  EXPECT_NE(error_of(replace(paper_text(), "\"heavy\", \"light\"", "\"bus\", \"light\"")).find("unknown vehicle class 'bus'"),
            std::string::npos);
  const auto msg = error_of(replace(paper_text(), "[route]", "[route"));
  EXPECT_NE(msg.find("bad.toml:"), std::string::npos);
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos);
}

TEST(ScenarioLoader, MissingFileIsAnError) {
  EXPECT_THROW(load_scenario("/nonexistent/x.toml"), ScenarioError);
  EXPECT_THROW(load_scenario("no-such-scenario"), ScenarioError);
}

TEST(RunCommand, BadScenarioExitsTwoBeforeRunning) {
  const std::string path = ::testing::TempDir() + "/bad_scenario.toml";
  { std::ofstream(path) << replace(paper_text(), "green_s = 72.0", "green_s = -1.0"); }
  std::ostringstream out, err;
  RunOptions opt;
  opt.scenario = path;
  opt.out_dir = ::testing::TempDir() + "/bad_run_out";
  EXPECT_EQ(run_command(opt, out, err), 2);
  EXPECT_NE(err.str().find("lights[0].green_s: duration must be > 0"), std::string::npos) << err.str();
  EXPECT_TRUE(out.str().empty());
}

TEST(ScenarioLoader, MissingKeyNamesTheTypoBesideIt) {
  const std::string text = replace(paper_text(), "length_m = 2500", "lenght_m = 2500");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("route.length_m: missing required number"), std::string::npos) << e;
  EXPECT_NE(e.find(fmt::format("line {} has the unknown key 'lenght_m': a typo of 'length_m'?",
                               line_of(text, "lenght_m"))),
            std::string::npos)
      << e;
}

TEST(ScenarioLoader, UnknownOptionalKeySuggestsTheKnownOne) {
  const std::string text = replace(paper_text(), "offset_s", "ofset_s");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("ofset_s: unknown key (did you mean 'offset_s'?)"), std::string::npos) << e;
}

TEST(ScenarioLoader, InfinityAndNanAreRefusedWhereTheyStand) {
  for (const char* bad : {"inf", "nan", "-inf", "+inf"}) {
    const std::string text = replace(paper_text(), "speed_limit_kmh = 60.0", std::string("speed_limit_kmh = ") + bad);
    const std::string e = error_of(text);
    EXPECT_NE(e.find(fmt::format("bad.toml:{}: route.speed_limit_kmh: must be a finite number",
                                 line_of(text, "speed_limit_kmh"))),
              std::string::npos)
        << bad << ": " << e;
  }
}

TEST(ScenarioLoader, TooShortTimeLimitNamesTheFastestTrip) {
  const std::string text = replace(paper_text(), "t_max_s = ", "t_max_s = 20.0 #");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("route.t_max_s: 20 s is shorter than the fastest possible trip"), std::string::npos) << e;
  EXPECT_NE(e.find("accel_max_mps2 of class"), std::string::npos) << e;
}

TEST(ScenarioLoader, FolderIsNotAScenario) {
  try {
    load_scenario(std::string(std::getenv("GREENWAVE_SOURCE_DIR")) + "/tests");
    FAIL() << "a directory was loaded";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory, not a scenario file"), std::string::npos) << e.what();
  }
}
