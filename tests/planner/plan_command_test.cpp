// `greenwave plan` (sim_host/planning/plan_command.hpp): an unwritable --out is refused before
// anything is solved, with the OS's reason, and an existing CSV is replaced only by a whole one;
// a vehicle behind the first is told that its plan alone is not the run's; --in-platoon gives
// the plan the run's planning gives it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "sim_host/planning/plan_command.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace fs = std::filesystem;

namespace {

gw::sim::Scenario short_scenario() {
  return gw::sim::load_scenario(std::string(std::getenv("GREENWAVE_SOURCE_DIR")) + "/tests/bus_run/short.toml");
}

// The light-1 arrival the plan summary prints ("light 1 (step N): arrival T s"), or -1.
double light1_arrival(const std::string& text) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(R"(light 1 \(step [0-9]+\): arrival ([0-9.]+) s)"))) return -1.0;
  return std::stod(m[1].str());
}

fs::path scratch(const char* name) {
  const fs::path d = fs::path(::testing::TempDir()) / fmt::format("gw_plan_{}_{}", ::getpid(), name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(PlanCommand, AnUnwritableOutIsRefusedBeforeSolving) {
  const auto s = short_scenario();
  for (const auto& fn : {gw::sim::run_plan_command, gw::sim::run_platoon_plan_command}) {
    std::ostringstream out;
    EXPECT_EQ(fn(s, 1, "/proc/x.csv", out), 2);
    EXPECT_NE(out.str().find("error: --out /proc/x.csv: cannot write: No such file or directory"), std::string::npos)
        << out.str();
    EXPECT_EQ(out.str().find("status:"), std::string::npos) << "solved before the check:\n" << out.str();
    EXPECT_EQ(out.str().find("decision"), std::string::npos) << out.str();
  }
  const fs::path d = scratch("dir");
  std::ostringstream out;
  EXPECT_EQ(gw::sim::run_plan_command(s, 1, d.string(), out), 2);
  EXPECT_NE(out.str().find("is a directory"), std::string::npos) << out.str();
  fs::remove_all(d);
}

TEST(PlanCommand, TheCsvIsWrittenWholeAndNothingIsLeftBeside) {
  const auto s = short_scenario();
  const fs::path d = scratch("csv");
  const fs::path csv = d / "p.csv";
  std::ofstream(csv) << "old\n";
  std::ostringstream out;
  ASSERT_EQ(gw::sim::run_plan_command(s, 1, csv.string(), out), 0) << out.str();
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "s_m,v_mps,t_s,a_mps2");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(d)) entries += e.path() == csv ? 1 : 100;
  EXPECT_EQ(entries, 1) << "a temporary file is left beside the CSV";
  fs::remove_all(d);
}

TEST(PlanCommand, APlanAloneSaysSoAndInPlatoonGivesTheRunsPlan) {
  const fs::path d = scratch("roles");
  // paper-II vehicle 13 becomes a leader by Condition 1 and plans behind vehicle 12: the run's
  // decision line says "own DP plan: light 1 at 162.27 s"; alone it would reach light 1 at
  // 63.92 s.
  const auto s = gw::sim::load_scenario("paper-II");
  std::ostringstream alone, inside;
  ASSERT_EQ(gw::sim::run_plan_command(s, 13, (d / "alone.csv").string(), alone), 0) << alone.str();
  EXPECT_NE(alone.str().find("note: this is vehicle 13's plan alone"), std::string::npos) << alone.str();
  EXPECT_NE(alone.str().find("--in-platoon"), std::string::npos);
  ASSERT_EQ(gw::sim::run_platoon_plan_command(s, 13, (d / "run.csv").string(), inside), 0) << inside.str();
  EXPECT_NE(inside.str().find("vehicle 13: NEW LEADER (condition 1)"), std::string::npos) << inside.str();
  EXPECT_NE(inside.str().find("own DP plan: light 1 at 162.27 s"), std::string::npos) << inside.str();
  EXPECT_NEAR(light1_arrival(inside.str()), 162.27, 0.005) << inside.str();
  EXPECT_NEAR(light1_arrival(alone.str()), 63.92, 0.005) << alone.str();
  EXPECT_NE(inside.str().find("lower bound:"), std::string::npos) << "a leader's plan comes with its certificate";
  // Vehicle 1's plan alone is the run's: no note.
  const auto sh = short_scenario();
  std::ostringstream first;
  ASSERT_EQ(gw::sim::run_plan_command(sh, 1, "", first), 0);
  EXPECT_EQ(first.str().find("note:"), std::string::npos) << first.str();
  // A follower has no plan of its own: its predicted trajectory is written.
  std::ostringstream follower;
  ASSERT_EQ(gw::sim::run_platoon_plan_command(sh, 5, (d / "f.csv").string(), follower), 0) << follower.str();
  EXPECT_NE(follower.str().find("vehicle 5 follows vehicle 4: it has no DP plan of its own"), std::string::npos)
      << follower.str();
  EXPECT_GT(fs::file_size(d / "f.csv"), 100U);
  fs::remove_all(d);
}
