// State of the platoon-aware leader's planning rounds in one ECU (docs/platoon_leader.md;
// the rule is firmware/strategy/platoon_window.hpp, the EcuApp side ecu_app_platoon.cpp).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/strategy/platoon_window.hpp"
#include "firmware/util/fixed_vector.hpp"

namespace gw::fw {

// The PlatoonRound frame's content (can_dbc/greenwave.dbc).
struct RoundHeader {
  int leader_node = 0;
  int round = 0;
  int tail_node = 0;
  bool commit = false;
};

struct PlatoonState {
  // Follower side: the round the next (or last) predecessor table belongs to.
  RoundHeader pending{};
  bool have_pending = false;
  RoundHeader current{};
  bool in_round = false;    // predicted for a round whose leader has not committed yet
  bool chain_end = false;   // this vehicle ended the round's chain (last, or Condition 2)
  bool report_pending = false;
  MemberReport own_report{};
  bool commit_to_forward = false;
  RoundHeader commit{};
  // This vehicle leads because its leader's platoon ended at its predecessor.
  bool split_off = false;
  int split_by_leader = 0;

  // Leader side.
  bool leading = false;       // plans rounds for followers
  PlatoonRound round{};
  bool announce_pending = false;  // a round table is published: send its header before it
  MemberReports reports{};  // in node order
  bool reports_complete = false;
  std::uint32_t reports_dropped = 0;  // stale round, out of order, or beyond kMaxPlatoonMembers
  MemberCosts paper_cost{};  // round 0's J per member, like reports
  double paper_leader_cost = 0.0;
  RoundDecision last{};
  RoundDecision first_split{};  // the decision that split or went back, for the decision line
  bool split_seen = false;
  int rounds_run = 0;
  bool committed = false;
  int committed_tail = 0;
};

}  // namespace gw::fw
