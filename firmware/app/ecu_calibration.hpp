// Everything one ECU knows before it runs — its calibration, as a real ECU would have it
// flashed: its vehicle, its place in the platoon, the route, the cost weights, its control
// parameters. SPaT arrives at run time; the route's signal plan is the planning input.
#pragma once

#include <array>

#include "firmware/control/cacc_params.hpp"
#include "firmware/control/trajectory_tracker.hpp"
#include "firmware/model/energy_model.hpp"
#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planning_problem.hpp"
#include "firmware/strategy/platoon_window.hpp"

namespace gw::fw {

struct EcuCalibration {
  int node_index = 1;  // 1-based position in the platoon; 1 plans from the start (initial leader)
  gw::model::VehicleParams vehicle{};
  double predecessor_length_m = 0.0;
  // Route and its signals.
  double route_length_m = 0.0;
  double ds_m = 1.0;
  double speed_limit_mps = 0.0;
  double grade_rad = 0.0;
  double t_max_s = 0.0;
  RouteLights lights{};
  // Planning.
  PlanningWeights weights{};
  double velocity_step_mps = 0.1;
  double green_margin_s = 0.0;  // arrivals planned/predicted this far inside each green window
  double departure_bucket_s = 1.0;  // trajectory-cache key resolution of the departure time
  gw::model::RecuperationModel recuperation = gw::model::RecuperationModel::fiori2016;
  // Start state at release (t = 0).
  double s0_m = 0.0;
  // Control.
  CaccParams cacc{};
  TrackerParams tracker{};
  double condition2_min_avg_motor_eff = 0.0;
  // How a leader plans (docs/platoon_leader.md): for itself (the paper) or for its platoon.
  LeaderPlan leader_plan = LeaderPlan::paper;
  int platoon_size = 1;  // vehicles in the platoon: the last one has no successor to plan for
};

}  // namespace gw::fw
