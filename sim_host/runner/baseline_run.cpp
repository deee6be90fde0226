#include "sim_host/runner/baseline_run.hpp"

#include <algorithm>
#include <cmath>

#include "sim_host/world/world.hpp"

namespace gw::sim {

RunResult run_baseline(const Scenario& s, double horizon_s) {
  World world = make_builtin_world(s, "BASELINE simple speed profile (no planner, no CACC, lights ignored)");
  const double tick = s.rates.control_period_s;
  const std::size_t n = s.platoon.size();
  const auto ticks = static_cast<long>(std::ceil(horizon_s / tick));
  // Vehicle i's command is asked just before it moves, so it sees its predecessor at the end
  // of the period (Plant::step).
  auto command = [&](std::size_t i) {
    const auto& params = s.vehicle(static_cast<int>(i));
    const auto& x = world.state(i);
    double v_target = s.weights.v_des_mps;
    if (i > 0) {
      const double gap = world.platoon_gap(i);
      const double desired = s.cacc.standstill_m + s.cacc.headway_s * x.v_mps;
      v_target = std::min(v_target, world.state(i - 1).v_mps + kBaselineGapGainPerS * (gap - desired));
    }
    return std::clamp(kBaselineSpeedGainPerS * (v_target - x.v_mps), params.accel_min_mps2,
                      std::min(kBaselineAccelMps2, params.accel_max_mps2));
  };
  for (long k = 0; k < ticks; ++k) {
    world.step(k, CommandFn(command));
    if (world.all_finished()) break;
  }
  RunResult out = world.take_result();
  for (std::size_t i = 0; i < n; ++i) {
    VehicleResult v;
    v.index = static_cast<int>(i) + 1;
    v.vehicle_class = s.classes[static_cast<std::size_t>(s.platoon[i])].name;
    v.role = i == 0 ? gw::fw::DriveMode::leader : gw::fw::DriveMode::follower;
    v.reason = i == 0 ? gw::fw::RoleReason::initial : gw::fw::RoleReason::none;
    v.follows = static_cast<int>(i);
    v.decision = "baseline: no strategy";
    world.finish(i, v);
    out.vehicles.push_back(v);
  }
  return out;
}

}  // namespace gw::sim
