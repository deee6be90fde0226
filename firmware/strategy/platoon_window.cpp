#include "firmware/strategy/platoon_window.hpp"

namespace gw::fw {

namespace {

// A lag that no window fits: the member does not reach the light in its prediction.
constexpr double kNoFit = 1e300;

// The member's predicted arrival at a light; < 0 where it does not reach it.
double arrival_at(const MemberReport& m, std::size_t light) { return light < m.arrival_s.size() ? m.arrival_s[light] : -1.0; }

double member_lag(const MemberReport& m, const RoundInputs& in, std::size_t light) {
  const double t = arrival_at(m, light);
  if (t < 0.0) return kNoFit;
  return t - in.leader_arrival_s[light];
}

// First light at which the member's lag leaves the leader less than kMinLeaderWindowS; −1: fits.
int misfit_light(const RoundInputs& in, const std::array<double, kMaxLights>& lag) {
  for (std::size_t i = 0; i < in.judged.size(); ++i)
    if (leader_window_s(in.judged[i], lag[i]) < kMinLeaderWindowS) return static_cast<int>(i);
  return -1;
}

RoundDecision back_to_paper(RoundDecision d, const RoundInputs& in, RoundWhy why) {
  d.action = RoundAction::replan;
  d.why = why;
  d.next = PlatoonRound{};
  d.next.leader_node = in.round.leader_node;
  d.next.round = in.round.round + 1;
  d.next.final_round = true;
  return d;
}

}  // namespace

const char* to_string(RoundWhy w) {
  switch (w) {
    case RoundWhy::all_green: return "every kept follower passes in green";
    case RoundWhy::tightened: return "a kept follower meets a red: windows tightened by the tail's lag";
    case RoundWhy::split_window: return "the tail's lag leaves too little green: split";
    case RoundWhy::dp_infeasible: return "no all-green DP plan for the tightened windows";
    case RoundWhy::cost: return "keeping together costs more than the split (eq. 6)";
    case RoundWhy::round_limit: return "round limit reached";
    case RoundWhy::final_round: return "paper plan committed";
  }
  return "?";
}

gw::model::SignalTiming tighten_green(const gw::model::SignalTiming& judged, double lag_s) {
  gw::model::SignalTiming r = judged;
  const double lag = lag_s > 0.0 ? lag_s : 0.0;
  r.green_s = judged.green_s - lag;
  r.red_s = judged.red_s + lag;
  return r;
}

int red_arrivals(const MemberReport& m, const RouteLights& judged) {
  int reds = 0;
  for (std::size_t i = 0; i < judged.size(); ++i) {
    const double t = arrival_at(m, i);
    if (t < 0.0 || !judged[i].is_green(t)) ++reds;
  }
  return reds;
}

double member_cost_with_red(const MemberReport& m, const RouteLights& judged, double red_penalty) {
  return m.cost + red_penalty * red_arrivals(m, judged);
}

double route_cost(const MotionProfile& p, const PlanningWeights& w, double energy_wh) {
  double mobility = 0.0;
  double comfort = 0.0;
  const double ds = p.ds_m;
  const double inv_des = w.v_des_mps > 0.0 ? ds / w.v_des_mps : 0.0;
  for (int k = 0; k + 1 < p.point_count; ++k) {
    const auto u = static_cast<unsigned>(k);
    if (k >= 1) {
      const double m = ds / (p.v_mps[u] + 0.01) - inv_des;
      mobility += m * m;
    }
    comfort += p.a_mps2[u] * p.a_mps2[u];
  }
  return w.alpha * energy_wh + w.beta * mobility + w.gamma * comfort;
}

RoundDecision decide_platoon_round(const RoundInputs& in) {
  RoundDecision d;
  // The followers this round keeps: up to the round's tail, and never a Condition-2 vehicle
  // (it leads itself: Condition 2 still applies) or anyone behind it.
  static const MemberReports kNoMembers{};
  static const MemberCosts kNoCosts{};
  const MemberReports& members = in.members != nullptr ? *in.members : kNoMembers;
  const MemberCosts& paper_cost = in.paper_member_cost != nullptr ? *in.paper_member_cost : kNoCosts;
  std::size_t kept = 0;
  for (; kept < members.size(); ++kept) {
    const MemberReport& m = members[kept];
    if (m.condition2 || (in.round.tail_node > 0 && m.node > in.round.tail_node)) break;
  }
  d.tail_node = kept > 0 ? members[kept - 1].node : in.round.leader_node;
  d.cost_keep = in.leader_cost;
  d.cost_paper = in.paper_leader_cost;
  for (std::size_t j = 0; j < kept; ++j) {
    d.cost_keep += member_cost_with_red(members[j], in.judged, in.red_penalty);
    if (j < paper_cost.size()) d.cost_paper += paper_cost[j];
  }
  std::size_t first_c1 = kept;
  for (std::size_t j = 0; j < kept && first_c1 == kept; ++j)
    if (members[j].condition1) first_c1 = j;

  if (in.round.final_round) {
    // The paper plan: the followers up to the first Condition 1 follow, it leads (paper §3.3).
    d.action = RoundAction::commit;
    d.why = RoundWhy::final_round;
    if (first_c1 < kept) {
      d.tail_node = first_c1 > 0 ? members[first_c1 - 1].node : in.round.leader_node;
      // J of the vehicles the paper plan keeps (both sides: this round is the paper plan).
      d.cost_keep = in.leader_cost;
      d.cost_paper = in.paper_leader_cost;
      for (std::size_t j = 0; j < first_c1; ++j) {
        d.cost_keep += member_cost_with_red(members[j], in.judged, in.red_penalty);
        if (j < paper_cost.size()) d.cost_paper += paper_cost[j];
      }
    }
    return d;
  }
  if (!in.plan_ok) return back_to_paper(d, in, RoundWhy::dp_infeasible);
  if (first_c1 == kept) {
    if (in.round.round > 0 && d.cost_keep > d.cost_paper) return back_to_paper(d, in, RoundWhy::cost);
    d.action = RoundAction::commit;
    d.why = RoundWhy::all_green;
    return d;
  }
  if (in.round.round + 1 >= kMaxPlatoonRounds) return back_to_paper(d, in, RoundWhy::round_limit);

  d.action = RoundAction::replan;
  d.next = in.round;
  d.next.round = in.round.round + 1;
  d.next.tail_node = d.tail_node;
  // Tighten the lights where a kept follower meets a red, by the tail's lag there plus the slack.
  std::array<double, kMaxLights> lag = in.round.lag_s;
  for (std::size_t i = 0; i < in.judged.size(); ++i) {
    bool red = false;
    for (std::size_t j = 0; j < kept && !red; ++j) {
      const double t = arrival_at(members[j], i);
      red = t < 0.0 || !in.judged[i].is_green(t);
    }
    if (!red) continue;
    const double slack = kTailSlackS + kTailSlackPerFollowerS * static_cast<double>(kept);
    const double measured = member_lag(members[kept - 1], in, i) + slack;
    lag[i] = measured > lag[i] ? measured : lag[i] + kTailSlackS;
  }
  const int misfit = misfit_light(in, lag);
  if (misfit < 0) {
    d.why = RoundWhy::tightened;
    d.next.lag_s = lag;
    return d;
  }
  // Split: the longest prefix of the kept followers whose measured lags fit every window.
  d.why = RoundWhy::split_window;
  d.limiting_light = misfit;
  for (std::size_t n = kept - 1; n >= 1; --n) {  // keep the first n followers
    const MemberReport& tail = members[n - 1];
    std::array<double, kMaxLights> lj{};
    // Tightened only where this round tightens (the other lights pass everyone already).
    for (std::size_t i = 0; i < in.judged.size(); ++i)
      if (lag[i] > 0.0) lj[i] = member_lag(tail, in, i) + kTailSlackS + kTailSlackPerFollowerS * static_cast<double>(n);
    if (misfit_light(in, lj) < 0) {
      d.next.tail_node = tail.node;
      d.next.lag_s = lj;
      return d;
    }
  }
  // Not even the first follower fits behind the leader at that light.
  RoundDecision back = back_to_paper(d, in, RoundWhy::split_window);
  back.limiting_light = misfit;
  return back;
}

}  // namespace gw::fw
