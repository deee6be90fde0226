// Shared fixtures of the planner tests: the paper's light vehicle (Table 1) with the motor loss
// model of sim_host/scenarios/paper-I.toml, and a random tiny-instance generator.
#pragma once

#include <random>

#include "firmware/model/motor_map.hpp"
#include "firmware/planner/planning_problem.hpp"

namespace gw::fw::testing {

inline gw::model::VehicleParams light_vehicle() {
  gw::model::VehicleParams v;
  v.mass_kg = 1400.0;
  v.drag_coefficient = 0.36;
  v.frontal_area_m2 = 4.5;
  v.rolling_coeff = 0.008;
  v.air_density = 1.2;
  v.gear_ratio = 3.92;
  v.wheel_radius_m = 0.282;
  v.driveline_eff = 0.95;
  v.accel_max_mps2 = 4.0;
  v.accel_min_mps2 = -4.0;
  v.length_m = 4.5;
  v.motor = gw::model::MotorLossModel{0.05, 2.0, 2.0e-6, 150.0, 500.0, 400.0};
  return v;
}

inline const gw::model::MotorMap& light_map() {
  static const gw::model::MotorMap map(light_vehicle().motor);
  return map;
}

// A tiny instance: `steps` steps of ds = 2 m, speeds 0..3 m/s at 0.5 m/s (7 grid points),
// a = ±2 m/s², random weights, start speed (on or off the grid), and optionally one light
// with random timing placed on a random step.
inline PlanningProblem tiny_problem(std::mt19937& rng, int steps, bool with_light) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PlanningProblem p;
  p.ds_m = 2.0;
  p.route_length_m = steps * p.ds_m;
  p.speed_limit_mps = 3.0;
  p.velocity_step_mps = 0.5;
  p.t_max_s = 40.0;  // binds for the slowest sequences (6 steps of 2 m at ≤ 0.5 m/s)
  p.vehicle = light_vehicle();
  p.motor_map = &light_map();
  p.a_min_mps2 = -2.0;
  p.a_max_mps2 = 2.0;
  p.weights = PlanningWeights{0.5 + unit(rng), 0.5 + unit(rng), 0.2 * unit(rng), 50.0, 2.0 + unit(rng)};
  p.v0_mps = unit(rng) < 0.3 ? 0.0 : 0.3 + 2.4 * unit(rng);
  p.time_class_width_s = 0.5;
  if (with_light) {
    (void)p.lights.resize(1);
    const int step = 2 + static_cast<int>(unit(rng) * (steps - 2));
    p.lights[0] = gw::model::SignalTiming{step * p.ds_m, 1.0 + 3.0 * unit(rng), 1.0 + 3.0 * unit(rng), 4.0 * unit(rng)};
  }
  return p;
}

}  // namespace gw::fw::testing
