#include "sim_host/runner/platoon_rounds.hpp"

#include <fmt/format.h>

#include "firmware/app/profile_table.hpp"

namespace gw::sim {

namespace {

struct Link {
  std::uint32_t delivered_seq = 0;  // the predecessor's table last handed over
  std::unique_ptr<gw::fw::MotionProfile> pred = std::make_unique<gw::fw::MotionProfile>();
  bool have_pred = false;
};

}  // namespace

std::string run_platoon_rounds(std::vector<std::unique_ptr<gw::fw::EcuApp>>& ecus, int work_units) {
  const std::size_t n = ecus.size();
  std::vector<Link> links(n);
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t i = 0; i < n; ++i) {
      gw::fw::EcuApp& ecu = *ecus[i];
      Link& in = links[i];
      if (i > 0) {
        // A newly published table of the predecessor, after its round header.
        const gw::fw::EcuApp& up = *ecus[i - 1];
        const auto phase = up.plan_phase();
        if ((phase == gw::fw::PlanPhase::ready || phase == gw::fw::PlanPhase::round) &&
            up.table_seq() != in.delivered_seq && up.active_table() != nullptr) {
          in.delivered_seq = up.table_seq();
          gw::fw::RoundHeader h;
          if (up.round_header(h)) ecu.on_round_header(h, in.have_pred ? in.pred.get() : nullptr);
          const bool accepts = !in.have_pred || ecu.platoon().in_round;
          if (accepts) {
            gw::fw::profile_from_table(*up.active_table(), *in.pred);
            if (in.have_pred) ecu.on_round_table();
            in.have_pred = true;
          }
          progress = true;
        }
      }
      const gw::fw::MotionProfile* pred = in.have_pred ? in.pred.get() : nullptr;
      for (;;) {
        const auto phase = ecu.plan_phase();
        if (phase != gw::fw::PlanPhase::planning && !(phase == gw::fw::PlanPhase::waiting_for_predecessor && pred))
          break;
        (void)ecu.plan_step(pred, work_units);
        progress = true;
      }
      gw::fw::MemberReport r;
      if (ecu.take_report(r)) {
        progress = true;
        const int lights = r.arrival_s.empty() ? 1 : static_cast<int>(r.arrival_s.size());
        for (int l = 0; l < lights; ++l) {
          gw::fw::MemberReport part = r;
          part.end = r.end && l == lights - 1;
          // Back hop by hop until the ECU that leads the round takes it.
          for (std::size_t j = i; j-- > 0;)
            if (ecus[j]->on_member_report(part, l)) break;
        }
      }
      gw::fw::RoundHeader c;
      if (ecu.take_commit(c) && i + 1 < n) {
        progress = true;
        ecus[i + 1]->on_round_header(c, links[i + 1].have_pred ? links[i + 1].pred.get() : nullptr);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (ecus[i]->plan_phase() != gw::fw::PlanPhase::ready)
      return fmt::format("vehicle {}: planning stalled (phase {})", i + 1, static_cast<int>(ecus[i]->plan_phase()));
  return {};
}

}  // namespace gw::sim
