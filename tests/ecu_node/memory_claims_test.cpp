// The comments that give the ECU image's size say what sizeof says: each "≈ N KB" (or MB) on
// the named line is within 5 % of the object it describes, so a size claim cannot go stale
// when the layout changes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

#include "firmware/app/ecu_app.hpp"
#include "firmware/ecu_node/ecu_node.hpp"

namespace {

struct Claim {
  const char* file;    // relative to the source tree
  const char* marker;  // text on the claim's line, or on the line before it
  double bytes;        // what the claim describes
};

// The first "≈ N KB|kB|MB" on the marker's line or the next one, in bytes (KB = 1000 B, as
// the comments round); < 0 when there is none.
double claimed_bytes(const std::string& path, const std::string& marker) {
  std::ifstream in(path);
  std::string line, window;
  bool found = false;
  int left = 2;
  while (left > 0 && std::getline(in, line)) {
    if (!found && line.find(marker) != std::string::npos) found = true;
    if (found) {
      window += line + "\n";
      --left;
    }
  }
  std::smatch m;
  if (!std::regex_search(window, m, std::regex(R"(≈ ([0-9.]+) (KB|kB|MB))"))) return -1.0;
  return std::stod(m[1].str()) * (m[2].str() == "MB" ? 1e6 : 1e3);
}

}  // namespace

TEST(MemoryClaims, CommentsGiveTheImageSizesOfToday) {
  const std::string src = std::getenv("GREENWAVE_SOURCE_DIR");
  const double app = static_cast<double>(sizeof(gw::fw::EcuApp));
  const double node = static_cast<double>(sizeof(gw::fw::EcuNode));
  const Claim claims[] = {
      {"firmware/app/ecu_app.hpp", "All memory is inside the object", app},
      {"firmware/ecu_node/ecu_node.hpp", "// EcuApp (", app},
      {"sim_host/ecu_main/main.cpp", "The ECU image's one node", node},
      {"sim_host/bus_run/bus_run.cpp", "In-process ECUs: one EcuNode per vehicle", node},
      {"tests/ecu_node/ecu_node_realtime_test.cpp", "static EcuNode node;", node},
  };
  for (const Claim& c : claims) {
    const double said = claimed_bytes(src + "/" + c.file, c.marker);
    ASSERT_GT(said, 0.0) << c.file << ": no '≈ N KB' at '" << c.marker << "'";
    EXPECT_NEAR(said, c.bytes, 0.05 * c.bytes) << c.file << " says " << said << " B, sizeof is " << c.bytes << " B";
  }
}
