// The World's plant seam: the physics of the platoon's vehicles and what their sensors see.
// The built-in plant (builtin_plant.hpp) integrates greenwave's own vehicle model; the SUMO
// plant (sumo_plant.hpp) drives the same vehicles inside SUMO. The World, and through it every
// transport, sees only this interface.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "firmware/model/energy_model.hpp"
#include "firmware/model/signal_timing.hpp"
#include "sim_host/plant/vehicle_plant.hpp"

namespace gw::sim {

// What one vehicle's forward radar reports: the nearest vehicle ahead in its lane, which
// need not be its platoon predecessor.
struct RadarReading {
  bool valid = false;        // false: no target in range
  double gap_m = 0.0;        // bumper to bumper
  double rel_speed_mps = 0.0;  // target speed − own speed
};

// A non-owning reference to "the command of vehicle i" (no allocation per call).
class CommandFn {
 public:
  template <class F>
  explicit CommandFn(F& f) : ctx_(&f), call_([](void* c, std::size_t i) { return (*static_cast<F*>(c))(i); }) {}
  double operator()(std::size_t i) const { return call_(ctx_, i); }

 private:
  void* ctx_;
  double (*call_)(void*, std::size_t);
};

class Plant {
 public:
  virtual ~Plant() = default;

  // Vehicles in platoon order (index 0 = the first vehicle).
  virtual std::size_t size() const = 0;
  // Vehicle i's state: s is the front's distance along the route from the start line.
  virtual const PlantState& state(std::size_t i) const = 0;
  // Energy vehicle i has drawn since release (greenwave's energy model, paper eq. 1–4).
  virtual const gw::model::EnergyAccount& energy(std::size_t i) const = 0;
  // Advances one control period; `command(i)` is vehicle i's commanded acceleration [m/s²],
  // held over the period. Asked in platoon order, each just before that vehicle moves when
  // the plant moves vehicles one by one (then command(i) may read vehicles 0..i−1 at the end
  // of the period); a plant that moves all vehicles at once asks for every command first.
  virtual void step(CommandFn command) = 0;
  // Vehicle i's radar at the current state.
  virtual RadarReading radar(std::size_t i) const = 0;
  // Light j's signal program at time t, as the SPaT broadcast describes it: the phase at t
  // and the time to the next change are those of the plant's own signal controller.
  virtual gw::model::SignalTiming light(std::size_t j, double t_s) const = 0;
  virtual std::size_t light_count() const = 0;
  // Collision reports of the plant so far: vehicles colliding, summed over steps (0 for a plant
  // that does not detect them;
  // the World's metrics count platoon collisions from the gaps in any case).
  virtual int plant_collisions() const { return 0; }
  // Lines the plant reports after a run (SUMO's background traffic: what it did); none for a
  // plant without traffic.
  virtual std::vector<std::string> report() const { return {}; }
  // "built-in", "sumo", "traci:HOST:PORT".
  virtual std::string name() const = 0;
};

}  // namespace gw::sim
