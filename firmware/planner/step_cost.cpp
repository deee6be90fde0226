#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
// Grid speeds produce accelerations such as (v_j² − v_i²)/2 that land a few ulps beyond a
// limit that is exactly representable; accept those.
constexpr double kAccelTolerance = 1e-9;
}  // namespace

bool step_valid(const PlanningProblem& p, double v_from, double v_to) {
  if (!(v_from + v_to > 0.0) || v_from < 0.0 || v_to < 0.0) return false;
  const double a = (v_to * v_to - v_from * v_from) / (2.0 * p.ds_m);
  return !(a > p.a_max_mps2 + kAccelTolerance || a < p.a_min_mps2 - kAccelTolerance);
}

StepTerms step_terms(const PlanningProblem& p, double v_from, double v_to) {
  StepTerms s;
  const double v_sum = v_from + v_to;
  if (!(v_sum > 0.0) || v_from < 0.0 || v_to < 0.0) return s;  // standstill → standstill
  s.accel_mps2 = (v_to * v_to - v_from * v_from) / (2.0 * p.ds_m);
  if (s.accel_mps2 > p.a_max_mps2 + kAccelTolerance || s.accel_mps2 < p.a_min_mps2 - kAccelTolerance) {
    return s;
  }
  s.valid = true;
  s.dt_s = 2.0 * p.ds_m / v_sum;
  const double v_mean = 0.5 * v_sum;
  s.energy_wh = gw::model::step_energy(p.vehicle, *p.motor_map, v_mean, s.accel_mps2, s.dt_s,
                                       p.grade_rad, p.recuperation)
                    .battery_wh;
  const double m = p.ds_m / (v_from + 0.01) - p.ds_m / p.weights.v_des_mps;
  s.mobility = m * m;
  s.comfort = s.accel_mps2 * s.accel_mps2;
  return s;
}

}  // namespace gw::fw
