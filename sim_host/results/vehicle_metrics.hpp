// Per-vehicle outcome of a run and the recorder that measures it from the plant's state at
// each control tick. These are exactly the fields of summary.json (docs/summary_json.md).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "firmware/model/signal_timing.hpp"
#include "firmware/strategy/role_decision.hpp"
#include "sim_host/plant/vehicle_plant.hpp"

namespace gw::sim {

// The role and its reason are the firmware's own enums (firmware/strategy/role_decision.hpp).
const char* to_string(gw::fw::DriveMode m);
const char* to_string(gw::fw::RoleReason r);

struct VehicleResult {
  int index = 0;                  // 1-based position in the platoon
  std::string vehicle_class;      // "light" / "heavy"
  gw::fw::DriveMode role = gw::fw::DriveMode::follower;
  gw::fw::RoleReason reason = gw::fw::RoleReason::none;
  int follows = 0;                // index of the vehicle tracked, 0 for a leader
  double energy_wh = 0.0;
  double travel_time_s = 0.0;     // from release (t = 0) to crossing the route end
  bool finished = false;
  double avg_motor_eff = 0.0;
  double max_speed_kmh = 0.0;
  double max_abs_accel_mps2 = 0.0;
  double min_gap_m = std::numeric_limits<double>::infinity();       // bumper-to-bumper
  double min_time_gap_s = std::numeric_limits<double>::infinity();  // gap / own speed, v > 1 m/s
  int stops = 0;
  int red_crossings = 0;
  int collisions = 0;
  std::vector<double> light_arrival_s;  // time the front crossed each light
  std::string decision;                 // human-readable reason with its numbers
  // What the plant did to the vehicle beyond its driver's limits ("" when nothing): the
  // baseline's SUMO emergency stops and braking beyond the class's deceleration.
  std::string note;
};

// Speed below which a vehicle that has moved counts as stopped (and above which it is
// moving again), with hysteresis so sensor-level noise is not a stop.
inline constexpr double kStopSpeedMps = 0.1;
inline constexpr double kMoveSpeedMps = 1.0;
// Time gaps are only meaningful while moving; below this speed they are not recorded.
inline constexpr double kTimeGapMinSpeedMps = 1.0;

class MetricsRecorder {
 public:
  MetricsRecorder(const std::vector<gw::model::SignalTiming>& lights, double route_length_m, double tick_s);

  // Called once per control tick after the plant step. `gap_m` is the bumper-to-bumper gap to
  // the predecessor (+inf for the first vehicle).
  // Energy and travel time are counted from release (t = 0) until the front crosses the
  // route end; the energy account is snapshotted at that tick.
  void observe(double t_s, double prev_s_m, const PlantState& x, double gap_m,
               const gw::model::EnergyAccount& energy);
  // Copies the measured quantities into `out` (role fields are left as they are). For a
  // vehicle that never finished, the energy so far is reported.
  void finish(const gw::model::EnergyAccount& energy_now, VehicleResult& out) const;
  bool finished() const { return finished_; }
  // From t_s on, light k is judged by after[k] (one per light; the signal programs changed
  // mid-run, sim_host/world/light_change.hpp). `after` must outlive the recorder.
  void set_light_change(const gw::model::SignalTiming* after, double t_s) {
    after_ = after;
    change_t_s_ = t_s;
  }

 private:
  const std::vector<gw::model::SignalTiming>& lights_;
  double route_length_m_;
  double tick_s_;
  gw::model::EnergyAccount energy_at_finish_{};
  VehicleResult r_;
  bool moving_ = false;
  bool in_collision_ = false;
  bool finished_ = false;
  std::size_t next_light_ = 0;
  const gw::model::SignalTiming* after_ = nullptr;
  double change_t_s_ = 0.0;
};

}  // namespace gw::sim
