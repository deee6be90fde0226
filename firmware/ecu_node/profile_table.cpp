#include "firmware/ecu_node/profile_table.hpp"

namespace gw::fw {

TableError table_from_profile(const MotionProfile& p, PlanStatus status, TrajectoryTable& out) {
  if (p.point_count < 1 || p.point_count > kMaxTablePoints) return TableError::kBadLength;
  const std::uint8_t st = p.origin == ProfileOrigin::planned ? static_cast<std::uint8_t>(status)
                                                             : static_cast<std::uint8_t>(PlanStatus::kNone);
  return out.assign(p.s0_m, p.ds_m, p.point_count, p.v_mps.data(), p.t_s.data(), p.a_mps2.data(), st);
}

TableError profile_from_table(const TrajectoryTable& t, MotionProfile& out) {
  if (t.count() < 2) return TableError::kEmpty;
  out.origin = t.status() != static_cast<std::uint8_t>(PlanStatus::kNone) ? ProfileOrigin::planned
                                                                           : ProfileOrigin::predicted;
  out.point_count = t.count();
  out.s0_m = t.s0_m();
  out.ds_m = t.ds_m();
  for (int k = 0; k < t.count(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    out.v_mps[i] = t.v_at(k);
    out.t_s[i] = t.t_at(k);
    out.a_mps2[i] = t.a_at(k);
  }
  return TableError::kOk;
}

}  // namespace gw::fw
