#include "sim_host/planning/plan_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_bound.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/world/platoon_layout.hpp"

namespace gw::sim {

namespace {

// --out's CSV, written whole or not at all: a file beside it (<out>.partial-<pid>) is opened
// before anything is solved — so an unwritable path is refused first, with the OS's reason — and
// renamed over --out once written; on any other way out it is removed.
class CsvOut {
 public:
  ~CsvOut() {
    if (!tmp_.empty()) std::remove(tmp_.c_str());
  }
  // "" or the message.
  std::string open(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return fmt::format("--out {}: is a directory", path);
    path_ = path;
    tmp_ = fmt::format("{}.partial-{}", path, ::getpid());
    errno = 0;
    file_.open(tmp_);
    if (!file_) {
      const std::string why = std::strerror(errno);
      tmp_.clear();
      return fmt::format("--out {}: cannot write: {}", path, why);
    }
    return {};
  }
  std::ostream& stream() { return file_; }
  // "" or the message.
  std::string commit() {
    file_.close();
    if (!file_) return fmt::format("--out {}: write failed: {}", path_, std::strerror(errno));
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
      return fmt::format("--out {}: cannot move {} into place: {}", path_, tmp_, std::strerror(errno));
    tmp_.clear();
    return {};
  }

 private:
  std::string path_, tmp_;
  std::ofstream file_;
};

// Writes `s_m,v_mps,t_s,a_mps2`, one row per point of a motion profile.
void write_profile_csv(const gw::fw::MotionProfile& p, std::ostream& out) {
  out << "s_m,v_mps,t_s,a_mps2\n";
  for (int k = 0; k < p.point_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", p.position(k), p.v_mps[i], p.t_s[i], p.a_mps2[i]);
  }
}

}  // namespace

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
           "greenwave plan plans one vehicle alone (the paper plan). Use greenwave plan --in-platoon (the planning "
           "rounds of the run), greenwave run (its decision lines show each leader's plan) or a scenario with "
           "leader_plan = \"paper\" (docs/platoon_leader.md)\n";
    return 2;
  }
  CsvOut csv;
  if (!out_csv.empty())
    if (const std::string e = csv.open(out_csv); !e.empty()) {
      out << "error: " << e << "\n";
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
  if (index0 > 0)
    out << fmt::format("note: this is vehicle {0}'s plan alone, from its own start with no vehicle ahead. In a run it "
                       "follows vehicle {1}, or, where Condition 1 or 2 makes it a leader, plans behind vehicle {1} "
                       "(no earlier than it at each stop line), which can be another plan: greenwave plan "
                       "--in-platoon shows vehicle {0}'s part of the run's planning\n",
                       vehicle_index1, vehicle_index1 - 1);
  if (plan.status == gw::fw::PlanStatus::invalid_problem) {
    out << "error: the planning problem is outside the planner's limits (grid, steps, accelerations)\n";
    return 2;
  }
  print_plan_summary(plan, scenario, out);
  if (plan.status == gw::fw::PlanStatus::optimal) print_certificate(problem, *planner, out);
  if (!out_csv.empty()) {
    write_plan_csv(plan, csv.stream());
    if (const std::string e = csv.commit(); !e.empty()) {
      out << "error: " << e << "\n";
      return 1;
    }
    out << "wrote " << out_csv << "\n";
  }
  return plan.status == gw::fw::PlanStatus::optimal ? 0 : 1;
}

int run_platoon_plan_command(const Scenario& scenario, int vehicle_index1, const std::string& out_csv, std::ostream& out) {
  const int index0 = vehicle_index1 - 1;
  if (index0 < 0 || static_cast<std::size_t>(index0) >= scenario.platoon.size()) {
    out << fmt::format("error: vehicle {} is not in the platoon (1..{})\n", vehicle_index1, scenario.platoon.size());
    return 2;
  }
  CsvOut csv;
  if (!out_csv.empty())
    if (const std::string e = csv.open(out_csv); !e.empty()) {
      out << "error: " << e << "\n";
      return 2;
    }
  PlatoonPlan platoon;
  try {
    platoon = plan_platoon(scenario);
  } catch (const std::runtime_error& e) {
    out << "error: the platoon's planning failed: " << e.what() << "\n";
    return 1;
  }
  const gw::fw::EcuApp& ecu = *platoon.ecus[static_cast<std::size_t>(index0)];
  out << fmt::format("vehicle {} of scenario {} in its platoon's planning before release, as greenwave run makes it "
                     "(every ECU in platoon order, each behind its predecessor's table; a bus run sends the same "
                     "tables as frames):\n{}\n",
                     vehicle_index1, scenario.name, platoon.decisions[static_cast<std::size_t>(index0)]);
  const bool leader = ecu.decision().leader || index0 == 0;
  if (leader) {
    print_plan_summary(ecu.plan(), scenario, out);
    if (ecu.plan().status == gw::fw::PlanStatus::optimal) print_certificate(ecu.planning_problem(), ecu.planner(), out);
  } else {
    out << fmt::format("vehicle {} follows vehicle {}: it has no DP plan of its own; its profile is the trajectory it "
                       "predicts behind vehicle {}{}\n",
                       vehicle_index1, vehicle_index1 - 1, vehicle_index1 - 1,
                       static_cast<std::size_t>(vehicle_index1) < scenario.platoon.size()
                           ? fmt::format(" (the table it sends on to vehicle {})", vehicle_index1 + 1)
                           : std::string());
  }
  if (!out_csv.empty()) {
    // The profile the vehicle drives by: a leader's plan as its control task tracks it (the
    // terminal speed held, motion_profile.hpp), a follower's prediction.
    write_profile_csv(ecu.own_profile(), csv.stream());
    if (const std::string e = csv.commit(); !e.empty()) {
      out << "error: " << e << "\n";
      return 1;
    }
    out << "wrote " << out_csv << (leader ? " (the plan it tracks)" : " (its predicted trajectory)") << "\n";
  }
  return 0;
}

}  // namespace gw::sim
