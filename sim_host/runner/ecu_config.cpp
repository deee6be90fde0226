#include "sim_host/runner/ecu_config.hpp"

#include <algorithm>
#include <cmath>

#include "sim_host/scenario/secoc_keys.hpp"
#include "sim_host/world/platoon_layout.hpp"

namespace gw::sim {

gw::fw::EcuCalibration make_ecu_calibration(const Scenario& s, int index0) {
  gw::fw::EcuCalibration c;
  c.node_index = index0 + 1;
  c.vehicle = s.vehicle(index0);
  c.predecessor_length_m = index0 > 0 ? s.vehicle(index0 - 1).length_m : 0.0;
  c.route_length_m = s.route.length_m;
  c.ds_m = s.route.step_m;
  c.speed_limit_mps = s.route.speed_limit_mps;
  c.grade_rad = s.route.grade_rad;
  c.t_max_s = s.route.t_max_s;
  for (const gw::model::SignalTiming& light : s.lights) (void)c.lights.push_back(light);  // ≤ kMaxLights: the loader checks
  c.weights = {s.weights.alpha, s.weights.beta, s.weights.gamma, s.weights.red_penalty, s.weights.v_des_mps};
  c.velocity_step_mps = s.planner.velocity_step_mps;
  c.green_margin_s = s.planner.green_margin_s;
  c.departure_bucket_s = s.planner.time_bucket_s;
  c.recuperation = s.recuperation;
  c.s0_m = initial_positions(s)[static_cast<std::size_t>(index0)];
  c.cacc = gw::fw::make_cacc_params({s.cacc.gains.kp, s.cacc.gains.kd, s.cacc.gains.ka}, c.vehicle, s.cacc.headway_s,
                                    s.cacc.standstill_m);
  c.cacc.period_s = s.rates.control_period_s;
  c.cacc.acc_headway_s = s.cacc.acc_headway_s;
  c.cacc.beacon_hold_s = s.cacc.beacon_hold_s;
  c.cacc.beacon_timeout_s = s.cacc.beacon_timeout_s;
  if (index0 > 0) c.cacc.predecessor_lag_s = s.vehicle(index0 - 1).driveline_lag_s;
  c.tracker.accel_min_mps2 = c.vehicle.accel_min_mps2;
  c.tracker.accel_max_mps2 = c.vehicle.accel_max_mps2;
  c.condition2_min_avg_motor_eff = s.strategy.condition2_min_avg_motor_eff;
  c.leader_plan = s.strategy.platoon_leader ? gw::fw::LeaderPlan::platoon : gw::fw::LeaderPlan::paper;
  c.platoon_size = static_cast<int>(s.platoon.size());
  return c;
}

gw::fw::EcuNodeOptions make_ecu_node_options(const Scenario& s, int index0, bool deterministic) {
  gw::fw::EcuNodeOptions o;
  o.measured_fields_on_bus = !deterministic;
  o.plan_fd = s.plan_fd;  // [bus] plan_transfer
  o.beacon_every_ticks = static_cast<int>(std::max(1L, std::lround(1.0 / (s.rates.v2v_hz * s.rates.control_period_s))));
  o.secoc = secoc_provision(s.secoc_keys, s.secoc, index0);  // this image's keys only
  return o;
}

}  // namespace gw::sim
