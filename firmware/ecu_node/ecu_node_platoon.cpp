// EcuNode: the platoon-aware leader plan's frames (docs/platoon_leader.md). PlatoonRound goes
// forward with the plan tables (candidate header before each round's table, the leader's
// commit after the last); PlatoonReport goes back, one frame per light, each follower passing
// the reports from behind it on to its leader. EcuApp holds the rounds' state.
#include "firmware/ecu_node/ecu_node.hpp"

namespace gw::fw {

namespace {

double clamp_arrival(double t) { return t < -1.0 ? -1.0 : (t > 654.35 ? 654.35 : t); }
double clamp_cost(double c) { return c < 0.0 ? 0.0 : (c > 41943.03 ? 41943.03 : c); }
std::uint8_t node_u8(int n) { return static_cast<std::uint8_t>(n < 0 ? 0 : (n > 254 ? 254 : n)); }

}  // namespace

void EcuNode::platoon_round_rx(const dbc::PlatoonRoundRx& m) {
  RoundHeader h;
  h.leader_node = m.leader_node;
  h.round = m.round;
  h.tail_node = m.tail_node;
  h.commit = m.command == dbc::PlatoonRoundRxCommand::kCommit;
  app_.on_round_header(h, have_pred_ ? &pred_profile_ : nullptr);
}

void EcuNode::platoon_report_rx(const dbc::PlatoonReportRx& m) {
  MemberReport part;
  part.node = m.node_id;
  part.round = m.round;
  part.light_count = m.light_count;
  part.condition1 = m.condition1 != 0;
  part.condition2 = m.condition2 != 0;
  part.end = m.chain_end != 0;
  part.cost = m.cost;
  if (m.light < kMaxLights) part.arrival_s[m.light] = m.arrival;
  if (app_.on_member_report(part, m.light)) return;
  // Not for us: on to the predecessor, in the order received.
  if (platoon_fwd_count_ < kPlatoonFwdCapacity) {
    platoon_fwd_[platoon_fwd_count_++] = m;
  } else {
    sat_inc(counters_.platoon_fwd_overflows);
  }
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
  send(t);
}

void EcuNode::send_platoon_round(const RoundHeader& h) {
  dbc::PlatoonRoundTx t;
  t.leader_node = node_u8(h.leader_node);
  t.round = static_cast<std::uint8_t>(h.round & 0xFF);
  t.tail_node = node_u8(h.tail_node);
  t.command = h.commit ? dbc::PlatoonRoundTxCommand::kCommit : dbc::PlatoonRoundTxCommand::kCandidate;
  send(t);
}

void EcuNode::platoon_tx() {
  MemberReport r;
  if (app_.take_report(r)) {
    const int lights = r.light_count > 0 ? r.light_count : 1;
    for (int i = 0; i < lights; ++i) {
      dbc::PlatoonReportRx f;
      f.node_id = node_u8(r.node);
      f.round = static_cast<std::uint8_t>(r.round & 0xFF);
      f.light = static_cast<std::uint8_t>(i);
      f.light_count = static_cast<std::uint8_t>(r.light_count);
      f.condition1 = r.condition1 ? 1 : 0;
      f.condition2 = r.condition2 ? 1 : 0;
      f.chain_end = r.end && i == lights - 1 ? 1 : 0;
      f.arrival = clamp_arrival(r.arrival_s[static_cast<unsigned>(i)]);
      f.cost = clamp_cost(r.cost);
      send_platoon_report(f);
    }
  }
  for (std::size_t i = 0; i < platoon_fwd_count_; ++i) send_platoon_report(platoon_fwd_[i]);
  platoon_fwd_count_ = 0;
  RoundHeader c;
  if (app_.take_commit(c)) send_platoon_round(c);
  // Each newly published table once, after its round's header, before release only (a
  // leader's re-plan after release is its own, as in the paper's plan; nobody waits for it).
  const PlanPhase phase = app_.plan_phase();
  if (!run_seen_ && counters_.restarts_without_plan == 0 && !plan_tx_busy_ &&
      (phase == PlanPhase::ready || phase == PlanPhase::round) && app_.table_seq() != sent_table_seq_) {
    sent_table_seq_ = app_.table_seq();
    RoundHeader h;
    if (app_.round_header(h)) send_platoon_round(h);
    start_plan_tx();
  }
}

}  // namespace gw::fw
