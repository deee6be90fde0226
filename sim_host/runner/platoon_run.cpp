#include "sim_host/runner/platoon_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "firmware/app/profile_table.hpp"
#include "firmware/scheduler/task_table.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/runner/platoon_rounds.hpp"
#include "sim_host/world/world.hpp"

namespace gw::sim {

namespace {

struct Beacon {
  bool valid = false;
  double sent_s = 0.0;
  double command = 0.0;
  double accel = 0.0;
  double position_m = 0.0;  // front bumper when sent
  double speed_mps = 0.0;
};

// A DP started during the run (Condition 1 at run time, the retry of a stop-safe fallback, a
// re-plan behind schedule) advances as the ECU node's dp_slice task advances it in lockstep:
// after the control step, at most max_slices slices of work_units DP units per control period.
void run_plan_slices(gw::fw::EcuApp& ecu) {
  const gw::fw::TaskSpec& t = gw::fw::task_spec(gw::fw::TaskId::dp_slice);
  for (int n = 0; n < static_cast<int>(t.max_slices) && ecu.plan_phase() == gw::fw::PlanPhase::planning; ++n)
    (void)ecu.plan_step(nullptr, static_cast<int>(t.work_units));
}

// "; own DP plan: light 1 at 61.20 s, light 2 at 199.80 s, status optimal"
std::string plan_summary(const gw::fw::EcuApp& ecu) {
  const auto& p = ecu.plan();
  std::string out = "; own DP plan:";
  for (std::size_t i = 0; i < p.lights.size(); ++i) out += fmt::format(" light {} at {:.2f} s,", i + 1, p.lights[i].arrival_s);
  return out + fmt::format(" status {}", gw::fw::to_string(p.status));
}
}  // namespace

namespace {
// "; platoon plan: 3 rounds, keeps vehicles 1–20 (lags at the lights 23.4 s, 0.0 s; J …)"
std::string platoon_summary(const Scenario& s, const gw::fw::EcuApp& ecu) {
  const auto& ps = ecu.platoon();
  std::string out;
  if (ps.split_off)
    out += fmt::format("; platoon split: vehicle {}'s platoon ends at vehicle {}", ps.split_by_leader,
                       ecu.calibration().node_index - 1);
  if (!ps.leading) return out;
  const auto& d = ps.last;
  std::string lags;
  for (std::size_t i = 0; i < s.lights.size() && i < gw::fw::kMaxLights; ++i)
    lags += fmt::format("{}{:.1f} s", lags.empty() ? "" : ", ", ps.round.lag_s[i]);
  out += fmt::format("; platoon plan: {} round{}, keeps vehicles {}-{} together (windows shortened by the tail lag: {}); "
                     "J = {:.2f} kept vs {:.2f} paper plan (eq. 6, +P_red per red)",
                     ps.rounds_run, ps.rounds_run == 1 ? "" : "s", ecu.calibration().node_index, ps.committed_tail,
                     lags.empty() ? "no lights" : lags, d.cost_keep, d.cost_paper);
  if (ps.split_seen) {
    const auto& f = ps.first_split;
    out += fmt::format("; SPLIT: {}", gw::fw::to_string(f.why));
    if (f.limiting_light >= 0)
      out += fmt::format(" at light {} ({:.0f} s green less the margins cannot pass the whole platoon)",
                         f.limiting_light + 1, s.lights[static_cast<std::size_t>(f.limiting_light)].green_s);
    out += fmt::format(", vehicle {} leads the rest", ps.committed_tail + 1);
  } else if (ps.committed_tail < ecu.calibration().platoon_size) {
    out += fmt::format("; vehicle {} leads the rest", ps.committed_tail + 1);
  }
  return out;
}
}  // namespace

std::string describe_decision(const Scenario& s, int index0, const gw::fw::EcuApp& ecu) {
  const auto& d = ecu.decision();
  if (index0 == 0) return "vehicle 1: leader (initial)" + plan_summary(ecu) + platoon_summary(s, ecu);
  std::string lights;
  for (int i = 0; i < d.light_count; ++i) {
    const auto& l = s.lights[static_cast<std::size_t>(i)];
    const double t = d.arrival_s[static_cast<std::size_t>(i)];
    // Not "in green" for the strategy means outside the green less the planner's margin: say
    // whether the arrival is in the red itself or within the margin of a green edge.
    std::string verdict_at_light = "in green";
    if (!d.arrival_green[static_cast<std::size_t>(i)]) {
      const double m = s.planner.green_margin_s;
      if (t >= 0 && l.is_green(t)) {
        const double into = l.cycle_time(t);
        verdict_at_light = into < m ? fmt::format("within the {:.1f} s margin after green starts at {:.2f} s", m, t - into)
                                    : fmt::format("within the {:.1f} s margin before red at {:.2f} s", m,
                                                  t - into + l.green_s);
      } else {
        verdict_at_light = fmt::format("in RED (next green at {:.2f} s)", t >= 0 ? l.next_green_start(t) : 0.0);
      }
    }
    lights += fmt::format("{}light {} @{:.0f} m: arrival {:.2f} s {} ", lights.empty() ? "" : "; ", i + 1,
                          l.position_m, t, verdict_at_light);
  }
  const char* verdict = !d.leader ? "follower" : (d.reason == gw::fw::RoleReason::condition1 ? "NEW LEADER (condition 1)"
                                                                                              : "NEW LEADER (condition 2)");
  if (d.leader && ecu.platoon().split_off) verdict = "NEW LEADER (condition 1, platoon split)";
  const bool kept_following = ecu.rejected_leader_plan() != gw::fw::PlanStatus::none;
  if (kept_following) verdict = "follower";
  return fmt::format("vehicle {}: {} — predicted following: {}; Avg(eta_tr) {:.4f} {} threshold {:.4f}{}{}", index0 + 1,
                     verdict, lights, d.avg_motor_eff, d.condition2_ok ? ">=" : "<", d.threshold,
                     d.prediction_finished ? "" : "; prediction does not reach the route end",
                     kept_following ? fmt::format("; condition {} failed but its own DP found no better plan ({}), so it "
                                                  "keeps following",
                                                  d.reason == gw::fw::RoleReason::condition1 ? 1 : 2,
                                                  gw::fw::to_string(ecu.rejected_leader_plan()))
                                    : std::string()) +
         (d.leader ? plan_summary(ecu) : std::string()) + platoon_summary(s, ecu);
}

PlatoonPlan plan_platoon(const Scenario& s) {
  PlatoonPlan plan;
  const int n = static_cast<int>(s.platoon.size());
  if (s.strategy.platoon_leader) {
    // The platoon-aware leader plan iterates over the whole chain (platoon_rounds.hpp).
    for (int i = 0; i < n; ++i) {
      plan.ecus.push_back(std::make_unique<gw::fw::EcuApp>());
      plan.ecus.back()->init(make_ecu_calibration(s, i));
    }
    if (const std::string err = run_platoon_rounds(plan.ecus, kPlanWorkUnitsPerCall); !err.empty())
      throw std::runtime_error(err);
    for (int i = 0; i < n; ++i)
      plan.decisions.push_back(describe_decision(s, i, *plan.ecus[static_cast<std::size_t>(i)]));
    return plan;
  }
  auto received = std::make_unique<gw::fw::MotionProfile>();  // the predecessor's table, as sent
  for (int i = 0; i < n; ++i) {
    plan.ecus.push_back(std::make_unique<gw::fw::EcuApp>());
    plan.ecus.back()->init(make_ecu_calibration(s, i));
    const gw::fw::MotionProfile* pred = nullptr;
    if (i > 0) {
      gw::fw::profile_from_table(*plan.ecus[static_cast<std::size_t>(i - 1)]->active_table(), *received);
      pred = received.get();
    }
    auto& ecu = *plan.ecus.back();
    // Planning, or predicting behind the predecessor (both run in slices).
    for (;;) {
      const gw::fw::PlanPhase phase = ecu.plan_step(pred, kPlanWorkUnitsPerCall);
      if (phase != gw::fw::PlanPhase::planning && !(phase == gw::fw::PlanPhase::waiting_for_predecessor && pred)) break;
    }
    if (ecu.plan_phase() != gw::fw::PlanPhase::ready)
      throw std::runtime_error(fmt::format("vehicle {}: the ECU could not produce a profile (DP status {}); {}", i + 1,
                                           gw::fw::to_string(ecu.plan().status), describe_decision(s, i, ecu)));
    plan.decisions.push_back(describe_decision(s, i, ecu));
  }
  return plan;
}

RunResult run_platoon(const Scenario& s, std::unique_ptr<Plant> plant) {
  PlatoonPlan plan = plan_platoon(s);
  const char* controller = "Eco-CACC (DP leaders, PID-CACC followers)";
  World world = plant ? World(s, std::move(plant), controller) : make_builtin_world(s, controller);
  const double tick = s.rates.control_period_s;
  const std::size_t n = s.platoon.size();
  std::vector<Beacon> beacons(n);
  std::vector<double> commands(n, 0.0);
  // Control periods each ECU drove on its radar alone: a follower in ACC (no usable beacon), a
  // leader held below its plan by its spacing limit (reported with [traffic]).
  std::vector<long> acc_ticks(n, 0), limit_ticks(n, 0);
  const long beacon_every = std::max(1L, std::lround(1.0 / (s.rates.v2v_hz * tick)));
  const auto ticks = static_cast<long>(std::ceil(s.route.t_max_s / tick));
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * tick;
    // Sense and decide on the state at the start of the tick (order-independent).
    for (std::size_t i = 0; i < n; ++i) {
      const auto& x = world.state(i);
      gw::fw::ControlInputs in;
      in.now_s = t;
      in.position_m = x.s_m;
      in.speed_mps = x.v_mps;
      in.accel_mps2 = x.a_mps2;
      // The radar sees whatever is ahead, for the leader too (a vehicle that is not in the
      // platoon); the beacon is the predecessor's.
      const RadarReading r = world.radar(i);
      in.radar_valid = r.valid;
      in.gap_m = r.gap_m;
      in.gap_rate_mps = r.rel_speed_mps;
      if (i > 0) {
        const Beacon& b = beacons[i - 1];
        in.beacon_received = b.valid;
        in.beacon_age_s = t - b.sent_s;
        in.pred_command_mps2 = b.command;
        in.pred_accel_mps2 = b.accel;
        in.pred_position_valid = b.valid;
        in.pred_position_m = b.position_m;
        in.pred_speed_mps = b.speed_mps;
      }
      const gw::fw::ControlOutputs out = plan.ecus[i]->control_step(in);
      commands[i] = out.command_mps2;
      if (out.mode == gw::fw::DriveMode::follower && out.cacc_mode == gw::fw::CaccMode::acc) ++acc_ticks[i];
      if (out.mode == gw::fw::DriveMode::leader && out.safety_override) ++limit_ticks[i];
      run_plan_slices(*plan.ecus[i]);
    }
    if (k % beacon_every == 0)
      for (std::size_t i = 0; i < n; ++i) beacons[i] = {true, t, commands[i], world.state(i).a_mps2, world.state(i).s_m, world.state(i).v_mps};
    world.step(k, commands);
    if (world.all_finished()) break;
  }
  RunResult out = world.take_result();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ecu = *plan.ecus[i];
    VehicleResult v;
    v.index = static_cast<int>(i) + 1;
    v.vehicle_class = s.classes[static_cast<std::size_t>(s.platoon[i])].name;
    v.role = ecu.drive_mode();
    v.reason = v.role == gw::fw::DriveMode::leader ? ecu.decision().reason : gw::fw::RoleReason::none;
    v.follows = v.role == gw::fw::DriveMode::leader ? 0 : v.index - 1;
    v.decision = plan.decisions[i];
    world.finish(i, v);
    out.vehicles.push_back(v);
    if (s.traffic.any())
      out.plant_report.push_back(fmt::format(
          "traffic ecu vehicle {}: ACC {:.2f} s, leader spacing limit {:.2f} s, gap guard {:.2f} s, stop-line guard "
          "{:.2f} s, leader switches {}, lag re-plans {}",
          i + 1, static_cast<double>(acc_ticks[i]) * tick, static_cast<double>(limit_ticks[i]) * tick,
          ecu.gap_guard_ticks() * tick, ecu.spat_guard_ticks() * tick, ecu.leader_switches(), ecu.lag_replans()));
  }
  return out;
}

}  // namespace gw::sim
