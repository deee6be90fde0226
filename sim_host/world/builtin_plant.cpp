#include "sim_host/world/builtin_plant.hpp"

#include "sim_host/world/platoon_layout.hpp"

namespace gw::sim {

BuiltinPlant::BuiltinPlant(const Scenario& s)
    : s_(s), substeps_(static_cast<int>(s.rates.plant_substeps)), plants_(make_platoon_plants(s)) {}

void BuiltinPlant::step(CommandFn command) {
  for (std::size_t i = 0; i < plants_.size(); ++i) {
    const double u = command(i);
    for (int j = 0; j < substeps_; ++j) plants_[i].step(u);
  }
}

RadarReading BuiltinPlant::radar(std::size_t i) const {
  if (i == 0) return {};
  return {true, bumper_gap(plants_[i - 1], plants_[i]), plants_[i - 1].state().v_mps - plants_[i].state().v_mps};
}

}  // namespace gw::sim
