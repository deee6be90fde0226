// The terms of one DP step of eq. (6), shared by the planner's transition table, its cost
// breakdown and the host reference solvers, so all of them price a step identically.
#pragma once

#include "firmware/planner/planning_problem.hpp"

namespace gw::fw {

struct StepTerms {
  bool valid = false;      // a within [a_min, a_max] and the step takes finite time
  double accel_mps2 = 0.0; // a_k = (v_{k+1}² − v_k²)/(2·ds), eq. (6) transition solved for a
  double dt_s = 0.0;       // t_{k+1} − t_k = 2·ds/(v_{k+1} + v_k), eq. (6)
  double energy_wh = 0.0;  // E(v_k, a_k): battery energy of the step (paper eq. 5)
  double mobility = 0.0;   // M(v_k) = (ds/(v_k + 0.01) − ds/v_des)², eq. (6)
  double comfort = 0.0;    // C(a_k) = a_k², eq. (6)
};

// Terms of the step from speed v_from to v_to over ds. The energy is evaluated at the step's
// mean speed (v_k + v_{k+1})/2 with the constant acceleration a_k for Δt: with a constant over
// the step this gives the exact inertial work m·a·ds, where the start speed alone would not.
StepTerms step_terms(const PlanningProblem& p, double v_from, double v_to);

// Whether the step v_from → v_to is allowed (the validity of step_terms, without the energy model).
bool step_valid(const PlanningProblem& p, double v_from, double v_to);

// α·E + β·M + γ·C of eq. (6) (the red-light term is added by the caller at light steps).
inline double weighted_cost(const PlanningWeights& w, const StepTerms& s) {
  return w.alpha * s.energy_wh + w.beta * s.mobility + w.gamma * s.comfort;
}

}  // namespace gw::fw
