#include "sim_host/host_sim/frame_router.hpp"

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/host_sim/plan_flow_control.hpp"

namespace gw::sim {

FrameRouter::FrameRouter(std::size_t vehicles, std::size_t reserve) : out_(vehicles) {
  for (auto& q : out_) q.reserve(reserve);
}

void FrameRouter::route(std::size_t k, const hal::CanFrame& f, bool iso_tp) {
  const std::size_t n = out_.size();
  // f on channel `to` under the ID the receiving ECU listens on.
  auto forward = [&](std::size_t to, std::uint32_t id) {
    hal::CanFrame g = f;
    g.id = id;
    out_[to].push_back(g);
  };
  if (f.id == dbc::PlatoonRoundTx::kId && k + 1 < n) {
    forward(k + 1, dbc::PlatoonRoundRx::kId);
  } else if (f.id == dbc::PlatoonReportTx::kId && k > 0) {
    forward(k - 1, dbc::PlatoonReportRx::kId);
  }
  if (!iso_tp) return;
  if (f.id == dbc::IsoTpPlanTx::kId && k + 1 < n) {
    forward(k + 1, dbc::IsoTpPlanRx::kId);
    ++isotp_relayed_;
  } else if (f.id == dbc::IsoTpPlanTx::kId && is_first_frame(f)) {
    out_[k].push_back(plan_flow_control(f));
  } else if (f.id == dbc::IsoTpPlanRxFc::kId && k > 0) {
    forward(k - 1, dbc::IsoTpPlanTxFc::kId);
    ++isotp_relayed_;
  }
}

}  // namespace gw::sim
