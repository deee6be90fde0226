// The SUMO plant on libtraci (TraCI to a SUMO or sumo-gui process, libtracicpp).
#include <libsumo/libtraci.h>

#include "sim_host/world/sumo_plant_impl.hpp"

namespace gw::sim::sumo_detail {

struct LibtraciApi {
  static constexpr bool kRemote = true;
  using Simulation = libtraci::Simulation;
  using Vehicle = libtraci::Vehicle;
  using VehicleType = libtraci::VehicleType;
  using Route = libtraci::Route;
  using TrafficLight = libtraci::TrafficLight;
  using Edge = libtraci::Edge;
  using GUI = libtraci::GUI;
};

std::unique_ptr<Plant> make_libtraci_plant(const Scenario& s, const SumoPlantOptions& o) {
  return std::make_unique<SumoPlantT<LibtraciApi>>(s, o);
}

}  // namespace gw::sim::sumo_detail
