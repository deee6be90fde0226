#include "sim_host/world/sumo_plant.hpp"

namespace gw::sim {

namespace sumo_detail {
std::unique_ptr<Plant> make_libsumo_plant(const Scenario& s, const SumoPlantOptions& o);
std::unique_ptr<Plant> make_libtraci_plant(const Scenario& s, const SumoPlantOptions& o);
}  // namespace sumo_detail

std::unique_ptr<Plant> make_sumo_plant(const Scenario& s, const SumoPlantOptions& o) {
  return o.link == SumoPlantOptions::Link::libsumo ? sumo_detail::make_libsumo_plant(s, o)
                                                   : sumo_detail::make_libtraci_plant(s, o);
}

}  // namespace gw::sim
