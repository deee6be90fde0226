// `greenwave plan`: solve the DP for one vehicle from its start state, write the trajectory
// table as CSV and print the cost breakdown and the light passes; or (--in-platoon) the
// vehicle's part of the platoon's planning, as a run makes it.
#pragma once

#include <iosfwd>
#include <string>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/plan_result.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// Writes `s_m,v_mps,t_s,a_mps2`, one row per point of the plan.
void write_plan_csv(const gw::fw::PlanResult& plan, std::ostream& out);
// Human-readable summary: status, cost breakdown, max speed, travel time, light passes.
// Each light pass shows the green window that contains (or follows) the arrival, and the
// planning window inside it: green less green_margin_s at both ends.
void print_plan_summary(const gw::fw::PlanResult& plan, const Scenario& scenario, std::ostream& out);
// The plan's optimality certificate: its cost, the proven lower bound (dual_bound.hpp), the
// route-dependent cost and the gap on it.
void print_certificate(const gw::fw::PlanningProblem& problem, const gw::fw::DpPlanner& planner, std::ostream& out);

// vehicle_index1 is 1-based (the CLI's numbering). The vehicle starts at its queue position
// (docs/spec.md §2: behind s = 0 at r + L spacing), at rest, at t = 0. Returns 0 on a plan whose
// status is optimal, 1 on a fallback (red unavoidable / infeasible), 2 on invalid input.
// An empty out_csv writes no file. A vehicle behind the first is told that this is its plan
// alone, not the one a run gives it. The CSV is written beside out_csv and renamed into place,
// after a check, before solving, that it can be written (exit 2 with the OS's reason).
int run_plan_command(const Scenario& scenario, int vehicle_index1, const std::string& out_csv, std::ostream& out);

// `greenwave plan --in-platoon`: the platoon's planning pass before release, as a run makes it
// (plan_platoon: every ECU in platoon order behind its predecessor's table, the platoon leader
// plan's rounds included), and vehicle_index1's part of it: its decision line; a leader's plan,
// cost breakdown and certificate; and in out_csv the profile it drives by (a leader's plan as
// tracked, a follower's predicted trajectory). 0 ok, 1 the planning failed, 2 invalid input.
int run_platoon_plan_command(const Scenario& scenario, int vehicle_index1, const std::string& out_csv,
                             std::ostream& out);

}  // namespace gw::sim
