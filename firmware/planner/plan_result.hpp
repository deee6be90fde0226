// Output of one DP solve: the speed/time/acceleration profile per distance step, its cost
// breakdown, and what happens at each light.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"
#include "firmware/util/fixed_vector.hpp"

namespace gw::fw {

enum class PlanStatus : std::uint8_t {
  none = 0,            // no solve finished yet
  optimal = 1,         // the DP plan; every light on the route is reached in green
  red_unavoidable = 2,  // the cheapest plan still reaches a light in red: the profile is the
                        // stop-safe fallback that stops before that light
  infeasible = 3,      // no profile reaches the route end within the limits and t_max: the
                        // profile is the stop-safe fallback (stop before the next light)
  invalid_problem = 4,  // inputs out of range or beyond the compile-time capacities: empty
};

const char* to_string(PlanStatus s);

struct PlanCost {
  double energy_wh = 0.0;  // Σ E (battery, Wh)
  double mobility = 0.0;   // Σ M (s²), unweighted
  double comfort = 0.0;    // Σ a² ((m/s²)²), unweighted
  double penalty = 0.0;    // Σ μ·P_red
  double total = 0.0;      // Σ α·E + β·M + γ·C + μ·P_red (the DP's objective)
  int red_arrivals = 0;
};

struct LightPass {
  int step = -1;  // state index of the light (−1: behind the start or beyond the end)
  double arrival_s = 0.0;
  bool green = false;
  double green_start_s = 0.0;  // the green window that contains (or follows) the arrival
  double green_end_s = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::none;
  int point_count = 0;  // states s0, s0+ds, …; steps = point_count − 1
  double s0_m = 0.0;
  double ds_m = 1.0;
  std::array<double, kMaxSteps + 1> v_mps{};
  std::array<double, kMaxSteps + 1> t_s{};
  std::array<double, kMaxSteps + 1> a_mps2{};  // a_k of the step leaving point k; last: 0
  PlanCost cost{};
  PlanCost optimal_cost{};  // the DP optimum's cost, also when a fallback replaced its profile
  FixedVector<LightPass, kMaxLights> lights{};  // per light of the problem

  double max_speed_mps() const;
  double travel_time_s() const { return point_count > 0 ? t_s[static_cast<unsigned>(point_count - 1)] - t_s[0] : 0.0; }
};

}  // namespace gw::fw
