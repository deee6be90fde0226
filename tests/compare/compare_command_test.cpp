// greenwave compare: each column headed by the run's own description (summary.json), and the
// paper's Scenario I -> II columns only for an Eco-CACC pair paper-I -> paper-II or its
// platoon-leader variant.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim_host/cli/compare_command.hpp"

namespace {

namespace fs = std::filesystem;

constexpr const char* kEco = "Eco-CACC ECUs on the bus (DP leaders, PID-CACC followers)";
constexpr const char* kSumo = "BASELINE SUMO drivers (Krauss leader at the speed limit, SUMO CACC followers; no eco-driving)";

// A results folder with a two-vehicle summary.json; `platoon` = the leader's decision states a
// platoon plan, as the ECU words it.
std::string results(const std::string& name, const std::string& scenario, const char* controller, const std::string& transport,
                    double energy, bool platoon = false) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("gw_compare_" + std::to_string(getpid())) / name;
  fs::create_directories(dir);
  nlohmann::json j;
  j["scenario"] = scenario;
  j["controller"] = controller;
  j["transport"] = transport;
  j["platoon"] = {{"avg_energy_wh", energy}, {"avg_travel_time_s", 250.0}};
  const std::string decision = std::string("vehicle 1: leader (initial); own DP plan: light 1 at 46.10 s") +
                               (platoon ? "; platoon plan: 2 rounds, keeps vehicles 1-2 together" : "");
  j["vehicles"] = {{{"index", 1}, {"class", "light"}, {"role", "leader"}, {"reason", "initial"}, {"max_speed_kmh", 48.0},
                    {"energy_wh", energy}, {"decision", decision}},
                   {{"index", 2}, {"class", "heavy"}, {"role", "follower"}, {"reason", "none"}, {"max_speed_kmh", 47.0},
                    {"energy_wh", energy}, {"decision", "vehicle 2: follower"}}};
  std::ofstream(dir / "summary.json") << j.dump(2);
  return dir.string();
}

std::string compare(const std::string& a, const std::string& b) {
  std::ostringstream out, err;
  EXPECT_EQ(gw::sim::compare_command(a, b, out, err), 0) << err.str();
  return out.str();
}

std::string line_with(const std::string& text, const std::string& start) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind(start, 0) == 0) return l;
  return {};
}

TEST(CompareCommand, ABaselineAgainstARunIsHeadedByWhatEachRunIs) {
  const std::string base = results("base", "paper-II", kSumo, "sumo", 300.0);
  const std::string eco = results("eco", "paper-II", kEco, "ubus", 200.0);
  const std::string out = compare(base, eco);
  EXPECT_EQ(line_with(out, "A: "), "A: " + base + " — paper-II, SUMO baseline (transport sumo)") << out;
  EXPECT_EQ(line_with(out, "B: "), "B: " + eco + " — paper-II, Eco-CACC, paper leader plan (transport ubus)") << out;
  const std::string head = out.substr(out.find('\n', out.find("B: ")) + 1);
  EXPECT_EQ(head.substr(0, head.find('\n')), std::string(31, ' ') + "paper-II SUMO baseline   " + std::string(14, ' ') +
                                                  "paper-II     A -> B")
      << out;
  EXPECT_EQ(line_with(out, "average energy"), "average energy [Wh/veh]        " + std::string(16, ' ') + "300.00   " +
                                                  std::string(16, ' ') + "200.00     -33.3%")
      << out;
  EXPECT_EQ(out.find("paper I"), std::string::npos) << out;  // not a Scenario I -> II pair
  EXPECT_EQ(out.find("paper leaders"), std::string::npos) << out;
}

TEST(CompareCommand, ThePapersColumnsOnlyForItsScenarioPairs) {
  const std::string i = results("i", "paper-I", kEco, "ubus", 240.0);
  const std::string ii = results("ii", "paper-II", kEco, "ubus", 192.0);
  const std::string out = compare(i, ii);
  EXPECT_NE(line_with(out, "average energy").find("-20.0% |      1812.96      1473.99     -18.7%"), std::string::npos) << out;
  EXPECT_NE(out.find("paper leaders I: "), std::string::npos) << out;
  // Reversed, the change is II -> I: the paper's I -> II does not sit beside it.
  EXPECT_EQ(compare(ii, i).find("paper I "), std::string::npos);
  // Platoon leader plan against the paper plan of the same scenario: no paper columns.
  const std::string iip = results("iip", "paper-II-platoon", kEco, "ubus", 235.0, true);
  const std::string plan = compare(ii, iip);
  EXPECT_EQ(plan.find("paper I "), std::string::npos) << plan;
  EXPECT_NE(line_with(plan, "B: ").find("paper-II-platoon, Eco-CACC, platoon leader plan"), std::string::npos) << plan;
  // The platoon variants of both scenarios: the paper's columns, with a note on its plan.
  const std::string ip = results("ip", "paper-I-platoon", kEco, "ubus", 254.0, true);
  const std::string both = compare(ip, iip);
  EXPECT_NE(both.find("A -> B |      paper I     paper II     change"), std::string::npos) << both;
  EXPECT_NE(both.find("the paper columns are the paper's own Scenario I -> II"), std::string::npos) << both;
  // A baseline of paper-I against paper-II: not the paper's Eco-CACC pair.
  const std::string bi = results("bi", "paper-I", kSumo, "sumo", 300.0);
  EXPECT_EQ(compare(bi, ii).find("paper I "), std::string::npos);
}

TEST(CompareCommand, TwoRunsOfOneScenarioAreToldApartByTransport) {
  const std::string a = results("a", "paper-II", kEco, "ubus", 193.5);
  const std::string b = results("b", "paper-II", kEco, "inproc", 193.5);
  const std::string out = compare(a, b);
  EXPECT_NE(out.find("paper-II (ubus)   paper-II (inproc)     A -> B"), std::string::npos) << out;
  // A platoon plan under a name that does not say so is named in the heading.
  const std::string c = results("c", "corridor", kEco, "ubus", 200.0, true);
  const std::string d = results("d", "corridor", kEco, "ubus", 190.0);
  EXPECT_NE(compare(c, d).find("corridor platoon plan"), std::string::npos);
}

}  // namespace
