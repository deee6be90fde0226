// greenwave against the SUMO baseline on the same scenario: energy, travel time, stops, red
// crossings, collisions and max |a| per vehicle class and over the platoon, from the two
// results folders' summary.json.
#pragma once

#include <ostream>
#include <string>

namespace gw::sim {

// Prints the table; returns 0, or 2 (message on err) when a folder has no readable summary,
// or the two runs are not of the same scenario and platoon.
// "" when dir holds a complete greenwave summary of the scenario `name`, else the reason.
std::string check_comparable(const std::string& dir, const std::string& name);

int print_baseline_comparison(const std::string& greenwave_dir, const std::string& baseline_dir, std::ostream& out,
                              std::ostream& err);

}  // namespace gw::sim
