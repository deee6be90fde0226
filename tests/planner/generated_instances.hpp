// The planner bench's 50 generated instances, shared by the bench and the certificate test
// (which checks the bound on the ones that once exposed a weak branch and bound).
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "firmware/planner/planning_problem.hpp"
#include "firmware/planner/route_grid.hpp"
#include "firmware/model/motor_map.hpp"
#include "firmware/model/signal_timing.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::fw::testing {

struct GeneratedInstance {
  std::string name;
  PlanningProblem problem;  // t_min (if any) points into storage that lives for the process
};

// Generated instances: 1–4 lights at random positions with random cycles and offsets, both
// vehicle classes, α = 0 and α > 0 with the motor maps, half of them starting mid-route with a
// t_min at each light (a predecessor ahead at a random speed). Seeded: the same 50 every run.
inline std::vector<GeneratedInstance> generated_instances(const gw::sim::Scenario& s1, const gw::sim::Scenario& s2) {
  static gw::model::MotorMap light_map(s2.vehicle(0).motor);
  static gw::model::MotorMap heavy_map(s2.vehicle(15).motor);
  static std::vector<std::vector<double>> t_mins;
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<GeneratedInstance> rows;
  t_mins.reserve(50);
  for (int i = 0; i < 50; ++i) {
    const bool heavy = i % 2 == 1;
    const gw::sim::Scenario& s = i % 4 < 2 ? s1 : s2;  // α = 0 / α > 0
    gw::fw::PlanningProblem p = gw::sim::make_planning_problem(s, heavy ? 15 : 0, 0.0, 0.0, 0.0, heavy ? heavy_map : light_map);
    (void)p.lights.resize(static_cast<std::size_t>(1 + static_cast<int>(u(rng) * 4.0)));
    const bool mid = i % 5 >= 3;
    if (mid) {
      p.s0_m = 200.0 + 600.0 * u(rng);
      p.v0_mps = 12.0 * u(rng);
      p.t0_s = 20.0 + 60.0 * u(rng);
    }
    std::vector<double> pos;
    for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) pos.push_back(p.s0_m + 100.0 + (p.route_length_m - p.s0_m - 200.0) * u(rng));
    std::sort(pos.begin(), pos.end());
    for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) {
      const double green = 25.0 + 60.0 * u(rng);
      const double red = 25.0 + 70.0 * u(rng);
      const gw::model::SignalTiming raw{pos[static_cast<std::size_t>(l)], green, red, (green + red) * u(rng)};
      p.lights[static_cast<std::size_t>(l)] = gw::model::shrink_green(raw, 1.0);
    }
    t_mins.emplace_back();
    if (mid) {
      // A predecessor 30 m ahead at the start, at a constant 6–12 m/s: t_min at each light.
      std::vector<double>& t = t_mins.back();
      t.assign(gw::fw::kMaxSteps + 1, -1e300);
      const double v_pred = 6.0 + 6.0 * u(rng);
      int count = 0;
      for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) {
        const int k = gw::fw::light_point_index(pos[static_cast<std::size_t>(l)], p.s0_m, p.ds_m);
        if (k < 1 || k > gw::fw::kMaxSteps) continue;
        t[static_cast<std::size_t>(k)] = p.t0_s + (pos[static_cast<std::size_t>(l)] - p.s0_m - 30.0) / v_pred + 1.0;
        count = std::max(count, k + 1);
      }
      p.t_min_s = t.data();
      p.t_min_count = count;
    }
    rows.push_back({fmt::format("gen{:02d} {} {} L{}{}", i, heavy ? "HC" : "LC", &s == &s1 ? "a=0" : "a>0", static_cast<int>(p.lights.size()), mid ? " mid" : ""), p});
  }
  return rows;
}

}  // namespace gw::fw::testing
