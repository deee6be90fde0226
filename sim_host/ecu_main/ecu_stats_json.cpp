#include "sim_host/ecu_main/ecu_stats_json.hpp"

#include <cstddef>

#include "sim_host/results/histogram_json.hpp"

namespace gw::sim {


nlohmann::json ecu_stats_json(const gw::fw::EcuNode& node, std::uint64_t skipped_releases) {
  using gw::fw::kTaskTable;
  nlohmann::json tasks = nlohmann::json::object();
  const std::uint64_t span = node.scheduler().measured_span_ns();
  std::uint64_t busy = 0;
  for (std::size_t i = 0; i < gw::fw::kTaskCount; ++i) {
    const auto& spec = kTaskTable[i];
    const auto& t = node.task_stats(static_cast<gw::fw::TaskId>(i));
    busy += t.total_ns;
    tasks[spec.name] = {
        {"count", t.count},
        {"exec_us", {{"min", t.count ? t.min_ns / 1e3 : 0.0}, {"mean", t.mean_ns() / 1e3}, {"max", t.max_ns / 1e3}}},
        {"budget_us", spec.budget_us},
        {"overruns", t.overruns},
        {"overruns_preempted", t.overruns_preempted},
        {"preempted", t.preempted},
        {"exec_pct_us", percentiles_us(t.hist)},
        {"exec_clean_pct_us", percentiles_us(t.hist_clean)},
        {"hist_us", buckets_us(t.hist)},
        {"hist_clean_us", buckets_us(t.hist_clean)},
        {"total_exec_us", t.total_ns / 1e3},
        {"cpu_load_pct", span > 0 ? 100.0 * static_cast<double>(t.total_ns) / static_cast<double>(span) : 0.0},
        {"deadline_misses",
         {{"total", t.deadline_misses},
          {"late_start", t.late_start_misses},
          {"long_execution", t.long_exec_misses},
          {"input_late", t.input_late_misses}}},
        {"jitter_us", {{"mean", t.jitter_mean_ns() / 1e3}, {"max", t.jitter_max_ns / 1e3}}},
    };
  }
  const auto& k = node.counters();
  nlohmann::json by_reason = nlohmann::json::object();
  for (std::size_t i = 0; i < static_cast<std::size_t>(gw::fw::DropReason::count); ++i) {
    const auto reason = static_cast<gw::fw::DropReason>(i);
    by_reason[gw::fw::to_string(reason)] = node.decoder().drops(reason);
  }
  nlohmann::json j = {
      {"tasks", tasks},
      {"skipped_releases", skipped_releases},
      // Static RAM of the image's parts (sizeof, bytes) against the compile-time budgets.
      {"ram",
       {{"ecu_node", sizeof(gw::fw::EcuNode)},
        {"ecu_node_budget", gw::fw::kEcuNodeRamBudget},
        {"ecu_app", sizeof(gw::fw::EcuApp)},
        {"scheduler", sizeof(gw::fw::Scheduler)},
        {"scheduler_budget", gw::fw::kSchedulerBudgetBytes},
        {"frame_decoder", sizeof(gw::fw::FrameDecoder)},
        {"frame_encoder", sizeof(gw::fw::FrameEncoder)},
        {"isotp_channel", sizeof(gw::fw::isotp::Channel)},
        {"trajectory_table", sizeof(gw::fw::TrajectoryTable)},
        {"motion_profile", sizeof(gw::fw::MotionProfile)}}},
      // VehicleState read → its SpeedCommand sent, host clock (EcuNode::input_to_command_latency).
      {"latency",
       {{"vehicle_state_to_speed_command_us", percentiles_us(node.input_to_command_latency())},
        {"hist_us", buckets_us(node.input_to_command_latency())}}},
      {"measured_span_s", span / 1e9},
      {"cpu_load_pct", span > 0 ? 100.0 * static_cast<double>(busy) / static_cast<double>(span) : 0.0},
      {"counters",
       {{"ticks", k.ticks},
        {"hold_ticks", k.hold_ticks},
        {"run_ticks", k.run_ticks},
        {"tick_gaps", k.tick_gaps},
        {"host_sync_late", k.sync_late},
        {"dp_releases", k.dp_releases},
        {"dp_slices_max_per_release", k.dp_slices_max_per_release},
        {"plan_rx_ok", k.plan_rx_ok},
        {"plan_rx_bad", k.plan_rx_bad},
        {"plan_tx_ok", k.plan_tx_ok},
        {"plan_tx_retries", k.plan_tx_retries},
        {"plan_tx_failed", k.plan_tx_failed},
        {"plan_rx_isotp_errors", k.plan_rx_isotp_errors},
        {"last_plan_tx_result", gw::fw::isotp::to_string(k.last_plan_tx_result)},
        {"tx_failures", k.tx_failures},
        {"rx_drops", node.decoder().total_drops()},
        {"rx_drops_by_reason", by_reason},
        {"restarts_without_plan", k.restarts_without_plan},
        {"spat_changes", k.spat_changes},
        {"spat_replans", node.app().spat_replans()},
        {"spat_guard_ticks", node.app().spat_guard_ticks()},
        {"gap_guard_ticks", node.app().gap_guard_ticks()},
        {"leader_switches", node.app().leader_switches()},
        {"lag_replans", node.app().lag_replans()}}},
  };
  // SecOC verdicts (docs/secoc.md); spat_changes / beacons_received: what the node acted on.
  const auto& s = node.secoc().counters();
  j["secoc"] = {{"enabled", node.secoc().enabled()},
                {"verified_spat", s.verified_spat},
                {"verified_beacon", s.verified_beacon},
                {"mac_fail_spat", s.mac_fail_spat},
                {"mac_fail_beacon", s.mac_fail_beacon},
                {"replay_spat", s.replay_spat},
                {"replay_beacon", s.replay_beacon},
                {"unpaired", s.unpaired},
                {"no_reference", s.no_reference},
                {"malformed", s.malformed},
                {"spat_alarms", s.spat_alarms},
                {"beacon_alarms", s.beacon_alarms},
                {"spat_alarm_now", node.secoc().spat_alarm()},
                {"beacon_alarm_now", node.secoc().beacon_alarm()},
                {"spat_changes", k.spat_changes},
                {"beacons_received", k.beacons_received}};
  return j;
}

}  // namespace gw::sim
