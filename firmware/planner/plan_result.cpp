#include "firmware/planner/plan_result.hpp"

namespace gw::fw {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::none: return "none";
    case PlanStatus::optimal: return "optimal";
    case PlanStatus::red_unavoidable: return "red-unavoidable (stop-safe fallback)";
    case PlanStatus::infeasible: return "infeasible (stop-safe fallback)";
    case PlanStatus::invalid_problem: return "invalid-problem";
  }
  return "?";
}

double PlanResult::max_speed_mps() const {
  double m = 0.0;
  for (int k = 0; k < point_count; ++k) {
    if (v_mps[static_cast<unsigned>(k)] > m) m = v_mps[static_cast<unsigned>(k)];
  }
  return m;
}

}  // namespace gw::fw
