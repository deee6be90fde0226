// EcuApp: the `platoon` leader plan's rounds before release (docs/platoon_leader.md). The rule
// (tightening, split, cost) is firmware/strategy/platoon_window.hpp; this is its sequencing:
//   leader:   plan → publish the table with a round header → collect the followers' reports
//             → decide_platoon_round → replan with tightened windows, or commit;
//   follower: predict on the round's table → report → pass the table on (unless it ends the
//             chain) → on the commit: follow (up to the tail) or lead (the tail's successor).
#include "firmware/app/ecu_app.hpp"

namespace gw::fw {

bool EcuApp::round_header(RoundHeader& out) const {
  if (cal_.leader_plan != LeaderPlan::platoon) return false;
  if (platoon_.leading && !platoon_.committed) {
    out = RoundHeader{cal_.node_index, platoon_.round.round, platoon_.round.tail_node, false};
    return true;
  }
  if (platoon_.in_round) {
    out = platoon_.current;
    out.commit = false;
    return true;
  }
  return false;
}

void EcuApp::member_after_prediction() {
  PlatoonState& ps = platoon_;
  ps.current = ps.pending;
  ps.have_pending = false;
  ps.in_round = true;
  MemberReport& r = ps.own_report;
  r = MemberReport{};
  r.node = cal_.node_index;
  r.round = ps.current.round;
  for (std::size_t i = 0; i < cal_.lights.size(); ++i)
    (void)r.arrival_s.push_back(i < prediction_.arrival_s.size() ? prediction_.arrival_s[i] : -1.0);
  r.condition1 = !decision_.condition1_ok;
  r.condition2 = !decision_.condition2_ok;
  r.end = cal_.node_index >= cal_.platoon_size || r.condition2;
  r.cost = route_cost(own_, cal_.weights, prediction_.energy.total_wh);
  ps.chain_end = r.end;
  ps.report_pending = true;
  // The role is decided by the round's leader at its commit; until then the prediction is
  // passed on as a follower's (a chain end passes nothing on: nobody behind it is in the round).
  const RoleDecision judged = decision_;
  if (!ps.chain_end) {
    decision_.leader = false;
    publish_profile();
  }
  decision_ = judged;
  phase_ = PlanPhase::round;
}

void EcuApp::leader_after_plan() {
  PlatoonState& ps = platoon_;
  if (!ps.leading) {
    ps.leading = true;
    ps.round = PlatoonRound{};
    ps.round.leader_node = cal_.node_index;
  }
  ps.reports.clear();
  ps.reports_complete = false;
  ++ps.rounds_run;
  phase_ = PlanPhase::round;
}

void EcuApp::on_round_table() {
  if (!platoon_.in_round) return;
  platoon_.in_round = false;
  platoon_.chain_end = false;
  phase_ = PlanPhase::waiting_for_predecessor;
  predicting_ = false;  // a new predecessor table: the prediction starts over
}

void EcuApp::on_round_header(const RoundHeader& h, const MotionProfile* pred) {
  if (cal_.leader_plan != LeaderPlan::platoon) return;
  PlatoonState& ps = platoon_;
  if (!h.commit) {
    ps.pending = h;
    ps.have_pending = true;
    return;
  }
  if (!ps.in_round || h.leader_node != ps.current.leader_node || h.round != ps.current.round) return;
  ps.in_round = false;
  if (cal_.node_index <= h.tail_node) {
    // Kept: a follower on the profile it predicted in the committed round.
    decision_.leader = false;
    decision_.reason = RoleReason::none;
    if (ps.chain_end) {
      publish_profile();  // nothing was sent on in the round
    } else {
      phase_ = PlanPhase::ready;
    }
    if (cal_.node_index < cal_.platoon_size && !ps.chain_end) {
      ps.commit = h;
      ps.commit_to_forward = true;
    }
    return;
  }
  if (cal_.node_index != h.tail_node + 1 || pred == nullptr) return;
  // The first vehicle behind the kept platoon leads: by Condition 2 if that is what it
  // predicted, else because its leader's green cannot pass it (Condition 1, platoon split).
  decision_.leader = true;
  decision_.reason = decision_.condition2_ok ? RoleReason::condition1 : RoleReason::condition2;
  ps.split_off = decision_.condition2_ok;
  ps.split_by_leader = h.leader_node;
  begin_new_leader(*pred);
}

bool EcuApp::on_member_report(const MemberReport& part, int light) {
  PlatoonState& ps = platoon_;
  if (!ps.leading || ps.committed) return false;
  if (part.round != ps.round.round || phase_ != PlanPhase::round || ps.reports_complete) {
    ++ps.reports_dropped;
    return true;
  }
  MemberReport* r = nullptr;
  MemberReport* last = ps.reports.empty() ? nullptr : &ps.reports[ps.reports.size() - 1];
  if (last != nullptr && last->node == part.node) {
    r = last;  // another light of the same member
  } else if ((last == nullptr || part.node > last->node) && ps.reports.push_back(part)) {
    r = &ps.reports[ps.reports.size() - 1];
  } else {
    ++ps.reports_dropped;
    return true;
  }
  r->condition1 = r->condition1 || part.condition1;
  r->condition2 = r->condition2 || part.condition2;
  r->cost = part.cost;
  // One frame per light: the report's light count comes with each, its arrival at `light`.
  (void)r->arrival_s.resize(part.arrival_s.size());
  const auto l = static_cast<std::size_t>(light);
  if (light >= 0 && l < r->arrival_s.size()) r->arrival_s[l] = part.arrival_s[l];
  if (part.end && light + 1 >= static_cast<int>(part.arrival_s.size())) {
    r->end = true;
    ps.reports_complete = true;
    finish_round(true);
  }
  return true;
}

void EcuApp::finish_round(bool plan_ok) {
  PlatoonState& ps = platoon_;
  RoundInputs in;
  in.judged = judged_lights();
  in.round = ps.round;
  in.plan_ok = plan_ok;
  const PlanResult& plan = planner_.result();
  for (std::size_t i = 0; i < cal_.lights.size() && i < plan.lights.size(); ++i)
    in.leader_arrival_s[i] = plan.lights[i].arrival_s;
  in.leader_cost = plan_ok ? route_cost(own_, cal_.weights, plan.cost.energy_wh) : 0.0;
  in.members = &ps.reports;
  in.red_penalty = cal_.weights.red_penalty;
  if (ps.round.round == 0 && plan_ok) {
    ps.paper_leader_cost = in.leader_cost;
    ps.paper_cost.clear();
    for (const MemberReport& m : ps.reports)
      (void)ps.paper_cost.push_back(member_cost_with_red(m, in.judged, in.red_penalty));
  }
  in.paper_leader_cost = ps.paper_leader_cost;
  in.paper_member_cost = &ps.paper_cost;
  const RoundDecision d = decide_platoon_round(in);
  ps.last = d;
  if (!ps.split_seen && d.why != RoundWhy::all_green && d.why != RoundWhy::tightened) {
    ps.first_split = d;
    ps.split_seen = true;
  }
  if (d.action == RoundAction::commit) {
    ps.committed = true;
    ps.committed_tail = d.tail_node;
    ps.commit = RoundHeader{cal_.node_index, ps.round.round, d.tail_node, true};
    ps.commit_to_forward = true;
    phase_ = PlanPhase::ready;
    return;
  }
  ps.round = d.next;
  window_lag_ = d.next.lag_s;
  bypass_cache_ = true;
  start_dp(cal_.s0_m, 0.0, 0.0);
}

bool EcuApp::take_report(MemberReport& out) {
  if (!platoon_.report_pending) return false;
  platoon_.report_pending = false;
  out = platoon_.own_report;
  return true;
}

bool EcuApp::take_commit(RoundHeader& out) {
  if (!platoon_.commit_to_forward) return false;
  platoon_.commit_to_forward = false;
  out = platoon_.commit;
  return true;
}

}  // namespace gw::fw
