// `greenwave target-calibration`: one vehicle's calibration sector for the target ECU image.
#pragma once

#include <ostream>
#include <string>

namespace gw::sim {

int target_calibration_command(const std::string& scenario, int vehicle, const std::string& out, bool deterministic,
                               std::ostream& err);

}  // namespace gw::sim
