// One DP planning problem (paper §3.1, eq. 6) as plain data: what the ECU knows when it plans.
// Filled by the host glue (sim_host/planning) or by the firmware's planning task.
#pragma once

#include <array>

#include "firmware/model/energy_model.hpp"
#include "firmware/model/motor_map.hpp"
#include "firmware/model/signal_timing.hpp"
#include "firmware/model/vehicle_params.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/route_lights.hpp"

namespace gw::fw {

// From start_m on (until the next zone), the speed limit is limit_mps.
struct SpeedZone {
  double start_m = 0.0;
  double limit_mps = 0.0;
};

// Weights of eq. (6): Σ α·E + β·M + γ·C + μ·P_red, with M(v) = (ds/(v+0.01) − ds/v_des)².
struct PlanningWeights {
  double alpha = 0.0;        // per Wh of battery energy
  double beta = 0.0;         // per s² of M
  double gamma = 0.0;        // per (m/s²)² of C = a²
  double red_penalty = 0.0;  // P_red, per light reached in red
  double v_des_mps = 0.0;
};

struct PlanningProblem {
  // Route [0, route_length_m], divided into steps of ds_m from the start position s0_m.
  double route_length_m = 0.0;
  double ds_m = 1.0;
  double speed_limit_mps = 0.0;  // route limit where no zone applies
  std::array<SpeedZone, kMaxSpeedZones> zones{};
  int zone_count = 0;
  double grade_rad = 0.0;  // one grade for the route (the paper: 0)
  double t_max_s = 0.0;    // arrival at the route end no later than this (absolute time)
  RouteLights lights{};
  PlanningWeights weights{};
  gw::model::VehicleParams vehicle{};
  const gw::model::MotorMap* motor_map = nullptr;  // not owned; must outlive the solve
  gw::model::RecuperationModel recuperation = gw::model::RecuperationModel::fiori2016;
  // Start state: a new leader plans mid-route from its predicted state.
  double s0_m = 0.0;
  double v0_mps = 0.0;
  double t0_s = 0.0;
  double a_min_mps2 = 0.0;  // < 0
  double a_max_mps2 = 0.0;  // > 0
  // Discretisation.
  double velocity_step_mps = 0.1;
  double time_class_width_s = 20.0;  // unused since the time-price classes (kept for the cache key)
  // Per-point minimum arrival time (paper eq. 6: t_k ≥ t_min,k). Entry k bounds the arrival
  // at point k (position s0 + k·ds) for 1 ≤ k < t_min_count (entry 0 is ignored: the start
  // time is given); points at and beyond t_min_count are unconstrained. The array is
  // caller-owned and is read (copied into the planner) only inside DpPlanner::start(), so it
  // need not outlive that call. A queued new leader passes t_pred(s_k + L_pred + r) + margin.
  const double* t_min_s = nullptr;
  int t_min_count = 0;

  // Speed limit in force at position s_m.
  double speed_limit_at(double s_m) const {
    double limit = speed_limit_mps;
    double best_start = -1e300;
    for (int z = 0; z < zone_count; ++z) {
      const SpeedZone& zone = zones[static_cast<unsigned>(z)];
      if (zone.start_m <= s_m && zone.start_m >= best_start) {
        best_start = zone.start_m;
        limit = zone.limit_mps;
      }
    }
    return limit;
  }
};

}  // namespace gw::fw
