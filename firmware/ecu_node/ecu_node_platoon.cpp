// EcuNode: the platoon-aware leader plan's frames (docs/platoon_leader.md). PlatoonRound goes
// forward with the plan tables (candidate header before each round's table, the leader's
// commit after the last); PlatoonReport goes back, one frame per light, each follower passing
// the reports from behind it on to its leader. EcuApp holds the rounds' state.
#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/ecu_node/node_signal.hpp"

namespace gw::fw {

void EcuNode::platoon_round_rx(const dbc::PlatoonRoundRx& m) {
  RoundHeader h;
  h.leader_node = m.leader_node;
  h.round = m.round;
  h.tail_node = m.tail_node;
  h.commit = m.command == dbc::PlatoonRoundCommand::commit;
  app_.on_round_header(h, plan_.predecessor());
}

void EcuNode::platoon_report_rx(const dbc::PlatoonReportRx& m) {
  MemberReport part;
  part.node = m.node_id;
  part.round = m.round;
  // The report's lights, at most the ECU's kMaxLights; this frame carries the arrival at one.
  (void)part.arrival_s.resize(m.light_count < kMaxLights ? m.light_count : kMaxLights);
  part.condition1 = m.condition1 != 0;
  part.condition2 = m.condition2 != 0;
  part.end = m.chain_end != 0;
  part.cost = m.cost;
  if (m.light < part.arrival_s.size()) part.arrival_s[m.light] = m.arrival;
  if (app_.on_member_report(part, m.light)) return;
  // Not for us: on to the predecessor, in the order received.
  if (!state_.platoon_fwd.push_back(m)) sat_inc(state_.counters.platoon_fwd_overflows);
}

void EcuNode::send_platoon_report(const dbc::PlatoonReportRx& m) {
  dbc::PlatoonReportTx t;
  t.node_id = m.node_id;
  t.round = m.round;
  t.light = m.light;
  t.light_count = m.light_count;
  t.condition1 = m.condition1;
  t.condition2 = m.condition2;
  t.chain_end = m.chain_end;
  t.arrival = m.arrival;
  t.cost = m.cost;
  send(dbc::saturated(t));
}

void EcuNode::send_platoon_round(const RoundHeader& h) {
  dbc::PlatoonRoundTx t;
  t.leader_node = clamp_node(h.leader_node, dbc::PlatoonRoundTx::kLeaderNodeMin, dbc::PlatoonRoundTx::kLeaderNodeMax);
  t.round = static_cast<std::uint8_t>(h.round & 0xFF);
  t.tail_node = clamp_node(h.tail_node, dbc::PlatoonRoundTx::kTailNodeMin, dbc::PlatoonRoundTx::kTailNodeMax);
  t.command = h.commit ? dbc::PlatoonRoundCommand::commit : dbc::PlatoonRoundCommand::candidate;
  send(t);
}

void EcuNode::platoon_tx() {
  MemberReport r;
  if (app_.take_report(r)) {
    // One frame per light; a route without lights still sends one, the chain end's.
    const std::size_t lights = r.arrival_s.empty() ? 1 : r.arrival_s.size();
    for (std::size_t i = 0; i < lights; ++i) {
      dbc::PlatoonReportRx f;
      f.node_id = node_id<dbc::PlatoonReportRx>(r.node);
      f.round = static_cast<std::uint8_t>(r.round & 0xFF);
      f.light = static_cast<std::uint8_t>(i);
      f.light_count = static_cast<std::uint8_t>(r.arrival_s.size());
      f.condition1 = r.condition1 ? 1 : 0;
      f.condition2 = r.condition2 ? 1 : 0;
      f.chain_end = r.end && i == lights - 1 ? 1 : 0;
      f.arrival = i < r.arrival_s.size() ? r.arrival_s[i] : 0.0;  // saturated into the DBC's range when sent
      f.cost = r.cost;
      send_platoon_report(f);
    }
  }
  for (const dbc::PlatoonReportRx& report : state_.platoon_fwd) send_platoon_report(report);
  state_.platoon_fwd.clear();
  RoundHeader c;
  if (app_.take_commit(c)) send_platoon_round(c);
  // Each newly published table once, after its round's header, before release only (a
  // leader's re-plan after release is its own, as in the paper's plan; nobody waits for it).
  const PlanPhase phase = app_.plan_phase();
  if (!state_.sync.run_seen() && state_.counters.restarts_without_plan == 0 && !plan_.busy() &&
      (phase == PlanPhase::ready || phase == PlanPhase::round) && app_.table_seq() != state_.sent_table_seq) {
    state_.sent_table_seq = app_.table_seq();
    RoundHeader h;
    if (app_.round_header(h)) send_platoon_round(h);
    plan_.send_table(local_time_us(), app_);
  }
}

}  // namespace gw::fw
