// greenwave's own plant: one VehiclePlant per vehicle (exact ZOH of the lag model,
// sim_host/plant), plant_substeps integration steps per control period, on the scenario's
// empty straight road with its pre-timed lights. Radar sees the platoon predecessor.
#pragma once

#include <vector>

#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/plant.hpp"

namespace gw::sim {

class BuiltinPlant final : public Plant {
 public:
  explicit BuiltinPlant(const Scenario& s);

  std::size_t size() const override { return plants_.size(); }
  const PlantState& state(std::size_t i) const override { return plants_[i].state(); }
  const gw::model::EnergyAccount& energy(std::size_t i) const override { return plants_[i].energy(); }
  void step(CommandFn command) override;
  RadarReading radar(std::size_t i) const override;
  gw::model::SignalTiming light(std::size_t j, double) const override { return s_.lights[j]; }
  std::size_t light_count() const override { return s_.lights.size(); }
  std::string name() const override { return "built-in"; }

 private:
  const Scenario& s_;
  int substeps_;
  std::vector<VehiclePlant> plants_;
};

}  // namespace gw::sim
