// A scenario: every parameter of one simulation study, as loaded from a TOML file under
// sim_host/scenarios/. Each field documents its file key; defaults the paper leaves open are
// explained in the scenario files themselves (docs/spec.md §2).
#pragma once

#include <string>
#include <vector>

#include "firmware/model/energy_model.hpp"
#include "firmware/model/signal_timing.hpp"
#include "firmware/model/vehicle_params.hpp"
#include "sim_host/scenario/secoc_keys.hpp"
#include "sim_host/scenario/traffic.hpp"

namespace gw::sim {

struct RouteConfig {
  double length_m = 0.0;          // [route] length_m
  double step_m = 1.0;            // [route] ds_m (paper: 1 m)
  double speed_limit_mps = 0.0;   // [route] speed_limit_kmh (paper: 60 km/h)
  double grade_rad = 0.0;         // [route] grade_rad (paper: θ = 0)
  double t_max_s = 0.0;           // [route] t_max_s (paper: 1000 s)
};

// Cost weights of eq. (6), as written in the file; see [weights] in paper-II.toml for the
// normalisation.
struct CostWeights {
  double alpha = 0.0;          // energy term α·E [per Wh]
  double beta = 0.0;           // mobility term β·M [per s²]
  double gamma = 0.0;          // comfort term γ·C [per (m/s²)²]
  double red_penalty = 0.0;    // P_red: cost of arriving at a light in red
  double v_des_mps = 0.0;      // desired speed in M(v)
};

struct PlannerConfig {
  double velocity_step_mps = 0.1;  // [planner] velocity_step_mps: DP speed grid resolution
  double time_bucket_s = 1.0;      // [planner] departure_time_bucket_s: cache key resolution
  double green_margin_s = 1.0;     // [planner] green_margin_s: planned/predicted arrivals keep
                                   // this far inside the green window (tracking tolerance)
};

struct CaccGains {
  double kp = 0.0, kd = 0.0, ka = 0.0;
};

struct CaccConfig {
  CaccGains gains{};                // [cacc] kp, kd, ka or preset
  double headway_s = 0.0;           // h
  double standstill_m = 0.0;        // r
  double acc_headway_s = 0.0;       // headway of the radar-only ACC fallback
  double beacon_hold_s = 0.0;       // stale V2V: hold + extrapolate up to this age
  double beacon_timeout_s = 0.0;    // beyond it: degrade to ACC
};

struct RatesConfig {
  double control_period_s = 0.01;  // [rates] control_period_ms
  double spat_hz = 10.0;           // [rates] spat_hz
  double v2v_hz = 10.0;            // [rates] v2v_hz
  double plant_substeps = 10;      // [rates] plant_substeps per control period
};

struct StrategyConfig {
  double condition2_min_avg_motor_eff = 0.0;  // [strategy] Condition 2 threshold
  bool platoon_leader = false;  // [strategy] leader_plan = "platoon" (default "paper"), docs/platoon_leader.md
};

struct VehicleClassConfig {
  std::string name;               // "light" / "heavy"
  gw::model::VehicleParams params{};
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_path;  // file it came from
  RouteConfig route{};
  std::vector<gw::model::SignalTiming> lights;  // ordered by position
  CostWeights weights{};
  PlannerConfig planner{};
  CaccConfig cacc{};
  RatesConfig rates{};
  StrategyConfig strategy{};
  gw::model::RecuperationModel recuperation = gw::model::RecuperationModel::fiori2016;
  std::vector<VehicleClassConfig> classes;
  std::vector<int> platoon;        // class index per vehicle, front to back
  double initial_spacing_extra_m = 0.0;  // queue spacing beyond r + L (docs/spec.md §2 default 0)
  // [secoc] key_file (relative to the scenario file): SPaT and V2V beacons authenticated
  // (docs/secoc.md); no [secoc] section: unauthenticated.
  bool secoc = false;
  SecOcKeys secoc_keys;
  // [bus] plan_transfer: the ISO-TP plan hops as classic CAN frames (TX_DL 8, the default) or
  // CAN FD frames (TX_DL 64 with BRS, docs/canfd.md). bus_section: the scenario has a [bus]
  // section, which applies only to runs on a bus (refused by `greenwave run --bus direct`).
  bool plan_fd = false;
  bool bus_section = false;
  // [traffic]: vehicles that are not in the platoon, on a SUMO plant's generated corridor
  // (traffic.hpp; refused with the built-in plant and with a network of one's own).
  TrafficConfig traffic;

  const gw::model::VehicleParams& vehicle(int index0) const {
    return classes[static_cast<std::size_t>(platoon[static_cast<std::size_t>(index0)])].params;
  }
};

}  // namespace gw::sim
