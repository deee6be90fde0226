#include "sim_host/cli/target_command.hpp"

#include <exception>

#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/target/target_image.hpp"

namespace gw::sim {

int target_calibration_command(const std::string& scenario, int vehicle, const std::string& out, bool deterministic,
                               std::ostream& err) {
  Scenario s;
  try {
    s = load_scenario(scenario);
  } catch (const std::exception& e) {
    err << "greenwave target-calibration: scenario '" << scenario << "': " << e.what() << "\n";
    return 2;
  }
  const int n = static_cast<int>(s.platoon.size());
  if (vehicle < 1 || vehicle > n) {
    err << "greenwave target-calibration: --vehicle " << vehicle << ": scenario '" << s.name << "' has vehicles 1.." << n
        << "\n";
    return 2;
  }
  std::string e;
  const auto bytes = target_calibration(s, vehicle - 1, deterministic, e);
  if (bytes.empty() || !write_target_calibration(out, bytes, e)) {
    err << "greenwave target-calibration: " << e << "\n";
    return bytes.empty() ? 1 : 2;
  }
  return 0;
}

}  // namespace gw::sim
