// PlanResult (firmware/planner) → TrajectoryTable.
#pragma once

#include "firmware/planner/plan_result.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"

namespace gw::fw {

inline TableError table_from_plan(const PlanResult& plan, TrajectoryTable* table) {
  return table->assign(plan.s0_m, plan.ds_m, plan.point_count, plan.v_mps.data(), plan.t_s.data(),
                       plan.a_mps2.data(), static_cast<std::uint8_t>(plan.status));
}

}  // namespace gw::fw
