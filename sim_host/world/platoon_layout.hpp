// Initial platoon (docs/spec.md §2): at standstill, queued behind s = 0 with bumper-to-bumper spacing
// r + extra, the first vehicle's front at s = 0, all released at t = 0.
#pragma once

#include <vector>

#include "sim_host/plant/vehicle_plant.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// Front position of each vehicle at release.
std::vector<double> initial_positions(const Scenario& s);
// One plant per vehicle at its initial position, stepping at control_period / plant_substeps.
std::vector<VehiclePlant> make_platoon_plants(const Scenario& s);

// Bumper-to-bumper gap from follower's front to predecessor's rear.
double bumper_gap(const VehiclePlant& predecessor, const VehiclePlant& follower);

}  // namespace gw::sim
