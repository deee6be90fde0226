// The greenwave-against-baseline table from two summary.json files: per class and platoon
// means of energy and time, totals of stops, red crossings and collisions, the largest |a|,
// the change of the baseline against greenwave; runs of different scenarios or platoons, and
// incomplete runs, are refused.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "sim_host/baseline/baseline_compare.hpp"

using namespace gw::sim;

namespace {

struct V {
  const char* cls;
  double energy, time, max_a;
  int stops, red;
  const char* note = nullptr;  // none: the key is left out, as in a summary written before notes
};

std::string write_run(const std::string& tag, const std::string& scenario, std::initializer_list<V> vs,
                      bool complete = true) {
  const auto dir = std::filesystem::temp_directory_path() / ("gw_baseline_compare_" + std::to_string(::getpid())) / tag;
  std::filesystem::create_directories(dir);
  nlohmann::json j;
  j["complete"] = complete;
  j["scenario"] = scenario;
  j["controller"] = tag;
  j["vehicles"] = nlohmann::json::array();
  for (const auto& v : vs) {
    j["vehicles"].push_back({{"class", v.cls}, {"energy_wh", v.energy}, {"finished", true}, {"travel_time_s", v.time},
                             {"max_abs_accel_mps2", v.max_a}, {"stops", v.stops}, {"red_crossings", v.red},
                             {"collisions", 0}});
    if (v.note) j["vehicles"].back()["note"] = v.note;
  }
  std::ofstream(dir / "summary.json") << j.dump();
  return dir.string();
}

std::string line_of(const std::string& text, const std::string& head) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(head, 0) == 0) return l;
  return {};
}

}  // namespace

TEST(BaselineCompare, MeansTotalsAndChangesPerClass) {
  const auto g = write_run("gw", "paper-X", {{"light", 100, 200, 2.0, 0, 0}, {"light", 120, 210, 3.0, 0, 0},
                                             {"heavy", 400, 250, 1.0, 0, 0}});
  const auto b = write_run("bl", "paper-X", {{"light", 150, 180, 4.0, 1, 0}, {"light", 180, 190, 9.0, 2, 1},
                                             {"heavy", 600, 300, 5.0, 1, 0}});
  std::ostringstream out, err;
  ASSERT_EQ(print_baseline_comparison(g, b, out, err), 0) << err.str();
  // light: energy 110 -> 165 (+50 %), time 205 -> 185, stops 0 -> 3, red 0 -> 1, max|a| 3 -> 9.
  EXPECT_EQ(line_of(out.str(), "light"),
            "light       2 |     110.00     165.00  +50.0% |   205.00   185.00   -9.8% |    0    3 |    0    1 |    0    0 "
            "|  3.00  9.00");
  EXPECT_EQ(line_of(out.str(), "heavy"),
            "heavy       1 |     400.00     600.00  +50.0% |   250.00   300.00  +20.0% |    0    1 |    0    0 |    0    0 "
            "|  1.00  5.00");
  // all: energy (100+120+400)/3 = 206.67 -> 310 (+50 %), time 220 -> 223.33.
  EXPECT_EQ(line_of(out.str(), "all"),
            "all         3 |     206.67     310.00  +50.0% |   220.00   223.33   +1.5% |    0    4 |    0    1 |    0    0 "
            "|  3.00  9.00");
}

// A vehicle's note (what SUMO did beyond its driver's limits) is printed under the table with
// the run, vehicle and class it belongs to; an empty note prints nothing.
TEST(BaselineCompare, NamesEachVehicleNote) {
  const auto g = write_run("gw-notes", "paper-X", {{"light", 100, 200, 2.0, 0, 0, ""}, {"light", 100, 200, 2.0, 0, 0}});
  const auto b = write_run("bl-notes", "paper-X", {{"light", 150, 180, 4.0, 1, 0, ""},
                                                   {"light", 180, 190, 1192.5, 2, 1, "SUMO emergency stop at 72.39 s"}});
  std::ostringstream out, err;
  ASSERT_EQ(print_baseline_comparison(g, b, out, err), 0) << err.str();
  EXPECT_EQ(line_of(out.str(), "note:"), "note: baseline vehicle 2 (light): SUMO emergency stop at 72.39 s");
  EXPECT_EQ(out.str().find("note: greenwave"), std::string::npos);
  EXPECT_EQ(out.str().find("vehicle 1 (light)"), std::string::npos);
}

TEST(BaselineCompare, RefusesRunsThatAreNotComparable) {
  const auto g = write_run("gw2", "paper-X", {{"light", 100, 200, 2.0, 0, 0}});
  const auto other = write_run("other", "paper-Y", {{"light", 100, 200, 2.0, 0, 0}});
  const auto bigger = write_run("bigger", "paper-X", {{"light", 100, 200, 2.0, 0, 0}, {"light", 1, 1, 1, 0, 0}});
  const auto partial = write_run("partial", "paper-X", {{"light", 100, 200, 2.0, 0, 0}}, false);
  std::ostringstream out, err;
  EXPECT_EQ(print_baseline_comparison(g, other, out, err), 2);
  EXPECT_NE(err.str().find("not the same scenario and platoon"), std::string::npos) << err.str();
  EXPECT_EQ(print_baseline_comparison(g, bigger, out, err), 2);
  EXPECT_EQ(print_baseline_comparison(g, partial, out, err), 2);
  EXPECT_NE(err.str().find("not complete"), std::string::npos) << err.str();
  EXPECT_EQ(check_comparable(g, "paper-X"), "");
  EXPECT_NE(check_comparable(g, "paper-Y").find("is a run of paper-X, not of paper-Y"), std::string::npos);
  std::filesystem::remove_all(std::filesystem::path(g).parent_path());
}
