#include "sim_host/runner/baseline_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_host/runner/platoon_layout.hpp"

namespace gw::sim {

RunResult run_baseline(const Scenario& s, double horizon_s) {
  PlatoonWorld world = make_platoon_world(s, "BASELINE simple speed profile (no planner, no CACC, lights ignored)");
  RunResult& out = world.out;
  auto& plants = world.plants;
  auto& rec = world.recorders;
  const double tick = s.rates.control_period_s;
  const int substeps = static_cast<int>(s.rates.plant_substeps);
  const std::size_t n = s.platoon.size();
  const auto ticks = static_cast<long>(std::ceil(horizon_s / tick));
  const long record_every = std::max(1L, std::lround(0.1 / tick));
  for (long k = 1; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * tick;
    for (std::size_t i = 0; i < n; ++i) {
      auto& p = plants[i];
      const auto& x = p.state();
      double v_target = s.weights.v_des_mps;
      double gap = std::numeric_limits<double>::infinity();
      if (i > 0) {
        gap = bumper_gap(plants[i - 1], p);
        const double desired = s.cacc.standstill_m + s.cacc.headway_s * x.v_mps;
        v_target = std::min(v_target, plants[i - 1].state().v_mps + kBaselineGapGainPerS * (gap - desired));
      }
      const double u = std::clamp(kBaselineSpeedGainPerS * (v_target - x.v_mps), p.params().accel_min_mps2,
                                  std::min(kBaselineAccelMps2, p.params().accel_max_mps2));
      const double prev_s = x.s_m;
      for (int j = 0; j < substeps; ++j) p.step(u);
      const bool was_finished = rec[i].finished();
      rec[i].observe(t, prev_s, p.state(), i > 0 ? bumper_gap(plants[i - 1], p) : gap, p.energy());
      // Each vehicle's series runs up to its own crossing of the route end, that tick included.
      if (!was_finished && (k % record_every == 0 || rec[i].finished()))
        out.series[i].push_back({t, p.state().s_m, p.state().v_mps, p.state().a_mps2, u, p.energy().total_wh,
                                 i > 0 ? bumper_gap(plants[i - 1], p) : std::nan("")});
    }
    out.simulated_s = t;
    if (std::all_of(rec.begin(), rec.end(), [](const auto& r) { return r.finished(); })) break;
  }
  for (std::size_t i = 0; i < n; ++i) {
    VehicleResult v;
    v.index = static_cast<int>(i) + 1;
    v.vehicle_class = s.classes[static_cast<std::size_t>(s.platoon[i])].name;
    v.role = i == 0 ? Role::leader : Role::follower;
    v.reason = i == 0 ? LeaderReason::initial : LeaderReason::none;
    v.follows = static_cast<int>(i);
    v.decision = "baseline: no strategy";
    rec[i].finish(plants[i].energy(), v);
    out.vehicles.push_back(v);
  }
  return std::move(world.out);
}

}  // namespace gw::sim
