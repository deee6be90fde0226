#include "sim_host/world/platoon_layout.hpp"

namespace gw::sim {

std::vector<double> initial_positions(const Scenario& s) {
  std::vector<double> pos(s.platoon.size());
  double front = 0.0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    if (i > 0) front -= s.vehicle(static_cast<int>(i) - 1).length_m + s.cacc.standstill_m + s.initial_spacing_extra_m;
    pos[i] = front;
  }
  return pos;
}

std::vector<VehiclePlant> make_platoon_plants(const Scenario& s) {
  const auto pos = initial_positions(s);
  const double dt = s.rates.control_period_s / s.rates.plant_substeps;
  std::vector<VehiclePlant> plants;
  plants.reserve(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i)
    plants.emplace_back(s.vehicle(static_cast<int>(i)), s.recuperation, dt, s.route.grade_rad,
                        PlantState{pos[i], 0.0, 0.0});
  return plants;
}

double bumper_gap(const VehiclePlant& predecessor, const VehiclePlant& follower) {
  return predecessor.state().s_m - predecessor.params().length_m - follower.state().s_m;
}

}  // namespace gw::sim
