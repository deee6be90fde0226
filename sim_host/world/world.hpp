// The World: the plant (built-in or SUMO), the lights as signalled, and the metrics and
// time series recorded from them. Every transport steps it the same way — direct (EcuApps
// stepped without frames), inproc and process bus runs (HostSimulator) and the baseline
// controller — once per control period after the commands of that period are known; the bus
// is only how the commands reach it. The V2V radio stays with the transports that carry
// frames (host_sim/v2v_relay.hpp), the frameless run passes beacons itself.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sim_host/results/run_result.hpp"
#include "sim_host/results/vehicle_metrics.hpp"
#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/light_change.hpp"
#include "sim_host/world/plant.hpp"

namespace gw::sim {

class World {
 public:
  // `s` must outlive the World (the recorders refer to s.lights).
  World(const Scenario& s, std::unique_ptr<Plant> plant, std::string controller);

  std::size_t size() const { return plant_->size(); }
  const Plant& plant() const { return *plant_; }
  const PlantState& state(std::size_t i) const { return plant_->state(i); }
  RadarReading radar(std::size_t i) const { return plant_->radar(i); }
  // Light j's program at t_s (the plant's, or the changed one from a LightChange on).
  gw::model::SignalTiming light(std::size_t j, double t_s) const {
    return change_.active() && t_s >= change_.t_s ? lights_after_[j] : plant_->light(j, t_s);
  }
  // From c.t_s on the lights run their changed programs (light_change.hpp): what light()
  // returns, so the SPaT the host sends, and what the red-crossing count judges by. Only on
  // greenwave's built-in plant (a SUMO plant's lights are SUMO's programs): returns false
  // there and changes nothing.
  bool set_light_change(const LightChange& c);
  const LightChange& light_change() const { return change_; }
  std::size_t light_count() const { return plant_->light_count(); }
  // Bumper-to-bumper gap from vehicle i (> 0) to its platoon predecessor i − 1.
  double platoon_gap(std::size_t i) const;

  // Advances the period [tick·T, (tick+1)·T] with command(i) for vehicle i (see Plant::step
  // for when it is asked), then records every vehicle's metrics, and its time series every
  // 0.1 s and at its own crossing of the route end, at t = (tick+1)·T.
  void step(long tick, CommandFn command);
  void step(long tick, std::span<const double> commands);
  bool all_finished() const;

  // Copies vehicle i's measured quantities into v (role fields are the caller's).
  void finish(std::size_t i, VehicleResult& v) const;
  // The result so far: header, series, simulated_s (vehicles are the caller's).
  RunResult& result() { return out_; }
  RunResult take_result() {
    out_.plant_collisions = plant_->plant_collisions();
    out_.plant_report = plant_->report();
    return std::move(out_);
  }

 private:
  const Scenario& s_;
  std::unique_ptr<Plant> plant_;
  double tick_s_;
  long record_every_;
  std::vector<MetricsRecorder> rec_;
  std::vector<double> prev_s_;
  std::vector<double> applied_;  // the command each vehicle got in the last period
  RunResult out_;
  LightChange change_{};
  std::vector<gw::model::SignalTiming> lights_after_;
};

// The World on greenwave's own plant.
World make_builtin_world(const Scenario& s, std::string controller);

}  // namespace gw::sim
