// tools/plot_stability.py turns the analysis CSV into a PNG (file starts with the PNG magic).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "sim_host/analysis/stability_report.hpp"

namespace {

TEST(PlotStability, WritesPngFromCsv) {
  const std::string dir = GW_TEST_OUT_DIR;
  const std::string csv = dir + "/plot_stability_test.csv";
  const std::string png = dir + "/plot_stability_test.png";
  {
    std::ofstream f(csv);
    const auto paper = gw::sim::analyse_stability({0.001, 10.0, 1.0}, 0.7, 0.1, 0.1);
    const auto tuned = gw::sim::analyse_stability({0.6, 1.5, 0.0}, 0.7, 0.1, 0.1);
    gw::sim::write_gamma_csv({paper, tuned}, {"paper", "tuned"}, f);
  }
  std::remove(png.c_str());
  const std::string cmd = std::string(GW_SYSTEM_PYTHON) + " " + GW_SOURCE_DIR +
                          "/tools/plot_stability.py " + csv + " -o " + png + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(png, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

}  // namespace
