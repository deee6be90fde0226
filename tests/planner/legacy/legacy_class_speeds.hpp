// Target cruise speeds of the DP planner's time-price classes (see dp_planner.hpp, "Time
// handling"). Shared by the planner and the host reference solvers so both price alike.
#pragma once

#include <array>

#include "firmware/planner/planning_problem.hpp"
#include "tests/planner/legacy/legacy_config.hpp"

namespace gw::fw::legacy {

// Class 0 is the free optimum v_star (λ = 0). The other classes first take the average speeds
// that reach a light just inside one of its green windows from the start state (the start of a
// window a little late, its end a little early, for the windows between t0 and t_max, nearest
// to v_star first), then fill up with kClassSpeedFactors·v_star. Speeds are in m/s.
std::array<double, kTimeClasses> class_target_speeds(const PlanningProblem& p, double v_star, double v_top);

}  // namespace gw::fw::legacy
