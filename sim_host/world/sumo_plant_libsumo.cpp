// The SUMO plant on libsumo (SUMO embedded in this process, libsumocpp).
#include <libsumo/libsumo.h>

#include "sim_host/world/sumo_plant_impl.hpp"

namespace gw::sim::sumo_detail {

struct LibsumoApi {
  static constexpr bool kRemote = false;  // no TraCI connection, no GUI
  using Simulation = libsumo::Simulation;
  using Vehicle = libsumo::Vehicle;
  using VehicleType = libsumo::VehicleType;
  using Route = libsumo::Route;
  using TrafficLight = libsumo::TrafficLight;
  using Edge = libsumo::Edge;
};

std::unique_ptr<Plant> make_libsumo_plant(const Scenario& s, const SumoPlantOptions& o) {
  return std::make_unique<SumoPlantT<LibsumoApi>>(s, o);
}

}  // namespace gw::sim::sumo_detail
