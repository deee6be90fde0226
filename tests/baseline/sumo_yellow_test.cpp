// The baseline corridor's yellow is SUMO's default: for a range of speed limits, the yellow
// netconvert (Debian's sumo) writes into a program it builds itself for a one-lane signal
// equals sumo_default_yellow_s; the German-practice values its source names (3 s at 50 km/h,
// 4 s at 60, 5 s at 70) hold.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "sim_host/baseline/sumo_yellow.hpp"

using namespace gw::sim;

namespace {

// The yellow phase netconvert gives a signal on a straight road at this limit [s].
double netconvert_yellow_s(double speed_mps) {
  const auto dir = std::filesystem::temp_directory_path() / ("gw_yellow_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string base = (dir / "n").string();
  std::ofstream(base + ".nod.xml") << "<nodes><node id=\"a\" x=\"0\" y=\"0\"/><node id=\"L\" x=\"600\" y=\"0\" "
                                      "type=\"traffic_light\"/><node id=\"b\" x=\"1200\" y=\"0\"/></nodes>\n";
  std::ofstream(base + ".edg.xml") << fmt::format(
      "<edges><edge id=\"e0\" from=\"a\" to=\"L\" speed=\"{0:.4f}\"/><edge id=\"e1\" from=\"L\" to=\"b\" "
      "speed=\"{0:.4f}\"/></edges>\n",
      speed_mps);
  const std::string cmd = fmt::format(
      "netconvert --xml-validation never --node-files '{0}.nod.xml' --edge-files '{0}.edg.xml' -o '{0}.net.xml' "
      "> '{0}.log' 2>&1",
      base);
  if (std::system(cmd.c_str()) != 0) return -1.0;
  std::ifstream net(base + ".net.xml");
  std::stringstream text;
  text << net.rdbuf();
  std::smatch m;
  const std::string s = text.str();
  const bool found = std::regex_search(s, m, std::regex("<phase duration=\"([0-9.]+)\" +state=\"y\"/>"));
  std::filesystem::remove_all(dir);
  return found ? std::stod(m[1].str()) : -2.0;
}

}  // namespace

TEST(SumoYellow, IsNetconvertsDefault) {
  for (double kmh : {30.0, 50.0, 55.0, 60.0, 65.0, 70.0, 80.0, 100.0, 130.0}) {
    SCOPED_TRACE(fmt::format("{} km/h", kmh));
    EXPECT_EQ(sumo_default_yellow_s(kmh / 3.6), netconvert_yellow_s(kmh / 3.6));
  }
}

TEST(SumoYellow, GermanPracticeBelow70Kmh) {
  EXPECT_EQ(sumo_default_yellow_s(50.0 / 3.6), 3.0);
  EXPECT_EQ(sumo_default_yellow_s(60.0 / 3.6), 4.0);
  EXPECT_EQ(sumo_default_yellow_s(70.0 / 3.6), 5.0);
}
