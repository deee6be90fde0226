// Output that does not mislead: each vehicle's time series ends at its own crossing of the
// route end (that sample included), with the energy summary.json reports for it; the role
// decision says whether an arrival is in the red or only inside the green margin.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim_host/cli/run_command.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell == "nan" ? 0.0 : std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(Outputs, TimeSeriesEndAtEachVehiclesOwnCrossing) {
  const fs::path dir = fs::path(::testing::TempDir()) / fmt::format("gw_outputs_{}", ::getpid());
  fs::remove_all(dir);
  gw::sim::RunOptions o;
  o.scenario = std::string(std::getenv("GREENWAVE_SOURCE_DIR")) + "/tests/bus_run/short.toml";
  o.out_dir = dir.string();
  o.bus = "direct";
  o.plots = false;
  std::ostringstream out, err;
  ASSERT_EQ(gw::sim::run_command(o, out, err), 0) << err.str();
  nlohmann::json j;
  std::ifstream(dir / "summary.json") >> j;
  EXPECT_TRUE(j["complete"].get<bool>());
  const double length = j["route_length_m"].get<double>();
  for (const auto& v : j["vehicles"]) {
    ASSERT_TRUE(v["finished"].get<bool>());
    const auto rows = read_csv(dir / "timeseries" / fmt::format("vehicle_{:02d}.csv", v["index"].get<int>()));
    ASSERT_GE(rows.size(), 2U);
    for (std::size_t k = 0; k + 1 < rows.size(); ++k) EXPECT_LT(rows[k][1], length) << "row " << k;
    EXPECT_GE(rows.back()[1], length) << "vehicle " << v["index"] << ": the crossing sample is missing";
    EXPECT_NEAR(rows.back()[5], v["energy_wh"].get<double>(), 1e-5) << "vehicle " << v["index"];
    EXPECT_NEAR(rows.back()[0], v["travel_time_s"].get<double>(), 0.011) << "vehicle " << v["index"];
  }
  // The short scenario's tail meets the light in red: the decision says in the red or in
  // the margin, with the next green to two decimals — never a rounded "next green".
  const std::string text = out.str();
  const std::regex rounded(R"(next green at [0-9]+ s)");
  EXPECT_FALSE(std::regex_search(text, rounded)) << text;
  fs::remove_all(dir);
}
