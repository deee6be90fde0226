#include "sim_host/planning/planning_problem_builder.hpp"

#include <stdexcept>
#include <string>

namespace gw::sim {

gw::fw::PlanningProblem make_planning_problem(const Scenario& scenario, int vehicle_index0, double s0_m,
                                              double v0_mps, double t0_s, const gw::model::MotorMap& map) {
  if (vehicle_index0 < 0 || static_cast<std::size_t>(vehicle_index0) >= scenario.platoon.size()) {
    throw std::invalid_argument("vehicle index " + std::to_string(vehicle_index0 + 1) + " is not in the platoon");
  }
  if (scenario.lights.size() > static_cast<std::size_t>(gw::fw::kMaxLights)) {
    throw std::invalid_argument("scenario has more lights than the planner's capacity kMaxLights");
  }
  gw::fw::PlanningProblem p;
  p.route_length_m = scenario.route.length_m;
  p.ds_m = scenario.route.step_m;
  p.speed_limit_mps = scenario.route.speed_limit_mps;
  p.grade_rad = scenario.route.grade_rad;
  p.t_max_s = scenario.route.t_max_s;
  // As on the ECU (EcuApp::start_dp): the plan aims green_margin_s inside each green window.
  for (const gw::model::SignalTiming& light : scenario.lights)
    (void)p.lights.push_back(gw::model::shrink_green(light, scenario.planner.green_margin_s));
  p.weights = gw::fw::PlanningWeights{scenario.weights.alpha, scenario.weights.beta, scenario.weights.gamma,
                                      scenario.weights.red_penalty, scenario.weights.v_des_mps};
  const gw::model::VehicleParams& vehicle = scenario.vehicle(vehicle_index0);
  p.vehicle = vehicle;
  p.motor_map = &map;
  p.recuperation = scenario.recuperation;
  p.s0_m = s0_m;
  p.v0_mps = v0_mps;
  p.t0_s = t0_s;
  p.a_min_mps2 = vehicle.accel_min_mps2;
  p.a_max_mps2 = vehicle.accel_max_mps2;
  p.velocity_step_mps = scenario.planner.velocity_step_mps;
  if ((p.route_length_m - s0_m) / p.ds_m > gw::fw::kMaxSteps) {
    throw std::invalid_argument("route from s0 has more steps than the planner's capacity kMaxSteps");
  }
  return p;
}

}  // namespace gw::sim
