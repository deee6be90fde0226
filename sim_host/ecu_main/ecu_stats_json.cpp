#include "sim_host/ecu_main/ecu_stats_json.hpp"

#include <cstddef>

namespace gw::sim {

nlohmann::json ecu_stats_json(const gw::fw::EcuNode& node, std::uint64_t skipped_releases) {
  using gw::fw::kTaskTable;
  nlohmann::json tasks = nlohmann::json::object();
  for (std::size_t i = 0; i < gw::fw::kTaskCount; ++i) {
    const auto& spec = kTaskTable[i];
    const auto& t = node.task_stats(static_cast<gw::fw::TaskId>(i));
    tasks[spec.name] = {
        {"count", t.count},
        {"exec_us", {{"min", t.count ? t.min_ns / 1e3 : 0.0}, {"mean", t.mean_ns() / 1e3}, {"max", t.max_ns / 1e3}}},
        {"budget_us", spec.budget_us},
        {"overruns", t.overruns},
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
  for (std::size_t i = 0; i < static_cast<std::size_t>(gw::fw::DropReason::kCount); ++i) {
    const auto reason = static_cast<gw::fw::DropReason>(i);
    by_reason[gw::fw::to_string(reason)] = node.decoder().drops(reason);
  }
  return {
      {"tasks", tasks},
      {"skipped_releases", skipped_releases},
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
        {"plan_tx_failed", k.plan_tx_failed},
        {"tx_failures", k.tx_failures},
        {"rx_drops", node.decoder().total_drops()},
        {"rx_drops_by_reason", by_reason},
        {"restarts_without_plan", k.restarts_without_plan}}},
  };
}

}  // namespace gw::sim
