// Host glue: a scenario (sim_host/scenario) → the firmware planner's PlanningProblem.
#pragma once

#include "firmware/model/motor_map.hpp"
#include "firmware/planner/planning_problem.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// The planning problem of vehicle `vehicle_index0` (0-based) starting from (s0, v0, t0).
// `map` must outlive the solve. Throws std::invalid_argument if the scenario does not fit
// the planner's compile-time capacities (lights, steps).
gw::fw::PlanningProblem make_planning_problem(const Scenario& scenario, int vehicle_index0, double s0_m,
                                              double v0_mps, double t0_s, const gw::model::MotorMap& map);

}  // namespace gw::sim
