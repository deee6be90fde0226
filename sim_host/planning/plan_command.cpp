#include "sim_host/planning/plan_command.hpp"

#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_bound.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/world/platoon_layout.hpp"

namespace gw::sim {

void write_plan_csv(const gw::fw::PlanResult& plan, std::ostream& out) {
  out << "s_m,v_mps,t_s,a_mps2\n";
  for (int k = 0; k < plan.point_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", plan.s0_m + k * plan.ds_m, plan.v_mps[i], plan.t_s[i],
                       plan.a_mps2[i]);
  }
}

void print_plan_summary(const gw::fw::PlanResult& plan, const Scenario& scenario, std::ostream& out) {
  out << fmt::format("status: {}\n", gw::fw::to_string(plan.status));
  const gw::fw::PlanCost& c = plan.optimal_cost;
  out << fmt::format("cost breakdown (DP optimum): energy {:.3f} Wh, mobility {:.4f} s^2, comfort {:.4f} (m/s^2)^2, "
                     "penalty {:.1f} ({} red), total {:.6g}\n",
                     c.energy_wh, c.mobility, c.comfort, c.penalty, c.red_arrivals, c.total);
  out << fmt::format("profile: {} points, travel time {:.2f} s, max speed {:.2f} km/h\n", plan.point_count,
                     plan.travel_time_s(), plan.max_speed_mps() * 3.6);
  for (std::size_t l = 0; l < plan.lights.size(); ++l) {
    const gw::fw::LightPass& p = plan.lights[l];
    if (p.step < 0) {
      out << fmt::format("light {}: not on the planned stretch\n", l + 1);
      continue;
    }
    // The light's own green window around the arrival: the one it falls in, or the next one.
    const auto& light = scenario.lights[static_cast<std::size_t>(l)];
    const double green_start = light.is_green(p.arrival_s) ? light.cycle_start(p.arrival_s)
                                                            : light.next_green_start(p.arrival_s);
    const double green_end = green_start + light.green_s;
    const double m = scenario.planner.green_margin_s;
    out << fmt::format("light {} (step {}): arrival {:.2f} s, {}; green [{:.2f}, {:.2f}) s, planning window "
                       "[{:.2f}, {:.2f}) s (green less the {:.2f} s margin at both ends)\n",
                       l + 1, p.step, p.arrival_s, p.green ? "GREEN" : "RED", green_start, green_end, green_start + m,
                       green_end - m, m);
  }
}

void print_certificate(const gw::fw::PlanningProblem& problem, const gw::fw::DpPlanner& planner, std::ostream& out) {
  const gw::fw::PlanResult& plan = planner.result();
  const std::array<double, gw::fw::kMaxLights> arrivals = planner.light_arrivals();
  auto bound = std::make_unique<gw::fw::DualBound>();
  const gw::fw::BoundResult& b = bound->compute(problem, plan.cost.total, planner.multipliers().data(), arrivals.data());
  const double fixed = b.fixed_cost;
  out << fmt::format("plan cost: {:.6f} ({} DP passes)\n", plan.cost.total, planner.passes());
  out << fmt::format("lower bound: {:.6f} (Lagrangian dual over every green-window combination: {} nodes, {} passes, {} combinations unreachable)\n",
                     b.bound, b.nodes, b.passes, b.empty);
  if (planner.exhaustive()) out << "exhaustive search: the plan is the optimum over every feasible grid plan (short route)\n";
  out << fmt::format("route-dependent cost: {:.6f} = cost - fixed part {:.6f} (beta*M(v0) of the first step, paid by every plan)\n",
                     plan.cost.total - fixed, fixed);
  out << fmt::format("gap: {:.3f} % of the route-dependent cost ((cost - bound) / (bound - fixed part))\n",
                     100.0 * gw::fw::route_dependent_gap(plan.cost.total, b.bound, fixed));
}

int run_plan_command(const Scenario& scenario, int vehicle_index1, const std::string& out_csv, std::ostream& out) {
  const int index0 = vehicle_index1 - 1;
  if (index0 < 0 || static_cast<std::size_t>(index0) >= scenario.platoon.size()) {
    out << fmt::format("error: vehicle {} is not in the platoon (1..{})\n", vehicle_index1, scenario.platoon.size());
    return 2;
  }
  if (scenario.strategy.platoon_leader) {
    // The platoon leader's windows come out of its platoon's planning rounds, which this
    // command (one vehicle alone) does not run: refused rather than printing the paper plan.
    out << "error: [strategy] leader_plan = \"platoon\": a leader's windows depend on its followers' reports; "
           "greenwave plan plans one vehicle alone (the paper plan). Use greenwave run (its decision lines show "
           "each leader's plan) or a scenario with leader_plan = \"paper\" (docs/platoon_leader.md)\n";
    return 2;
  }
  const double s0 = initial_positions(scenario)[static_cast<std::size_t>(index0)];
  const gw::model::MotorMap map(scenario.vehicle(index0).motor);
  gw::fw::PlanningProblem problem;
  try {
    problem = make_planning_problem(scenario, index0, s0, 0.0, 0.0, map);
  } catch (const std::invalid_argument& e) {
    out << "error: " << e.what() << "\n";
    return 2;
  }
  // Fixed workspaces (a static object in the ECU image): on the heap here.
  auto planner = std::make_unique<gw::fw::DpPlanner>();
  const gw::fw::PlanResult& plan = planner->solve(problem);
  out << fmt::format("vehicle {} ({}), start s0 = {:.2f} m, v0 = 0, t0 = 0; scenario {}\n", vehicle_index1,
                     scenario.classes[static_cast<std::size_t>(scenario.platoon[static_cast<std::size_t>(index0)])].name,
                     s0, scenario.name);
  if (plan.status == gw::fw::PlanStatus::invalid_problem) {
    out << "error: the planning problem is outside the planner's limits (grid, steps, accelerations)\n";
    return 2;
  }
  print_plan_summary(plan, scenario, out);
  if (plan.status == gw::fw::PlanStatus::optimal) print_certificate(problem, *planner, out);
  if (!out_csv.empty()) {
    std::ofstream file(out_csv);
    if (!file) {
      out << "error: cannot write " << out_csv << "\n";
      return 2;
    }
    write_plan_csv(plan, file);
    out << "wrote " << out_csv << "\n";
  }
  return plan.status == gw::fw::PlanStatus::optimal ? 0 : 1;
}

}  // namespace gw::sim
