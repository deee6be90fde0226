#include "sim_host/ecu_main/ecu_loop.hpp"

#include <fmt/format.h>

namespace gw::sim {

namespace {
// While a plan transfer runs: poll every 1 ms so that CFs leave at the 2 ms STmin the
// receiver announced (a 2 ms poll would often miss by a hair and wait for the next one).
constexpr std::uint64_t kTransportPollNs = 1'000'000;
constexpr std::uint64_t kWaitSliceUs = 50'000;         // stop flag / host timeout checked this often
}  // namespace

LoopResult run_ecu(gw::fw::EcuNode& node, hal::Clock& clock, double host_timeout_s, const std::atomic<bool>& stop) {
  LoopResult r;
  const auto timeout_ns = static_cast<std::uint64_t>(host_timeout_s * 1e9);
  std::uint64_t last_heard = clock.monotonic_raw_ns();
  std::uint32_t frames_seen = node.frames_received();
  while (!node.stop_requested()) {
    if (stop.load()) {
      r.exit = EcuExit::signalled;
      return r;
    }
    (void)node.step(kWaitSliceUs);
    const std::uint64_t now = clock.monotonic_raw_ns();
    if (node.frames_received() != frames_seen) {
      frames_seen = node.frames_received();
      last_heard = now;
    } else if (now - last_heard > timeout_ns) {
      r.exit = EcuExit::host_gone;
      return r;
    }
    // Between releases: plan-transfer frames at STmin (only while a transfer runs, and only
    // where the clock has idle time before the next release).
    for (std::uint64_t t = clock.now_ns() + kTransportPollNs;
         node.transport_busy() && clock.idle_until_ns(t, kTransportPollNs / 2); t += kTransportPollNs) {
      node.poll_transport();
    }
  }
  r.exit = EcuExit::stopped;
  return r;
}

std::string stats_summary(const gw::fw::EcuNode& node, const LoopResult& r) {
  using gw::fw::TaskId;
  const auto& c = node.task_stats(TaskId::control);
  const auto& p = node.task_stats(TaskId::planning);
  const auto& d = node.task_stats(TaskId::dp_slice);
  const auto& k = node.counters();
  const std::uint64_t misses = c.deadline_misses + p.deadline_misses + d.deadline_misses;
  const std::uint64_t late_start = c.late_start_misses + p.late_start_misses + d.late_start_misses;
  const std::uint64_t long_exec = c.long_exec_misses + p.long_exec_misses + d.long_exec_misses;
  return fmt::format(
      "greenwave-ecu node {}: ticks {} (hold {}, run {}), control exec min/mean/max {:.1f}/{:.1f}/{:.1f} us, "
      "control p50/p90/p99/p99.9 {:.1f}/{:.1f}/{:.1f}/{:.1f} us of {}, not preempted p99/max {:.1f}/{:.1f} us ({} preempted), "
      "overruns {} ({} preempted), deadline misses {} (late start {}, long execution {}, host sync late {}), skipped releases {}, jitter mean/max {:.1f}/{:.1f} us, planning max {:.1f} us, "
      "dp slices {} in {} releases (max {} per release, mean/max {:.1f}/{:.1f} us), E2E drops {}, rx drops {}, plan rx ok {} bad {}, plan tx ok {} retries {} failed {}, "
      "spat changes {}",
      node.app().calibration().node_index, k.ticks, k.hold_ticks, k.run_ticks, c.count ? c.min_ns / 1e3 : 0.0,
      c.mean_ns() / 1e3, c.max_ns / 1e3, c.hist.percentile(0.5) / 1e3, c.hist.percentile(0.9) / 1e3,
      c.hist.percentile(0.99) / 1e3, c.hist.percentile(0.999) / 1e3, c.hist.count(), c.hist_clean.percentile(0.99) / 1e3,
      c.hist_clean.max() / 1e3, c.preempted, c.overruns + p.overruns + d.overruns,
      c.overruns_preempted + p.overruns_preempted + d.overruns_preempted, misses, late_start, long_exec, k.sync_late,
      r.skipped_releases, c.jitter_mean_ns() / 1e3, c.jitter_max_ns / 1e3, p.max_ns / 1e3, d.count, k.dp_releases, k.dp_slices_max_per_release, d.mean_ns() / 1e3, d.max_ns / 1e3,
      node.decoder().drops(gw::fw::DropReason::bad_crc) + node.decoder().drops(gw::fw::DropReason::bad_sequence),
      node.decoder().total_drops(), k.plan_rx_ok, k.plan_rx_bad, k.plan_tx_ok, k.plan_tx_retries, k.plan_tx_failed,
      k.spat_changes);
}

std::string ram_report() {
  using gw::fw::kTaskTable;
  std::string stacks;
  std::size_t total = 0;
  for (const auto& t : kTaskTable) {
    stacks += fmt::format("{}{} {} B", stacks.empty() ? "" : ", ", t.name, t.stack_bytes);
    total += t.stack_bytes;
  }
  return fmt::format("RAM: EcuNode {} B (static; EcuApp {} B), budget {} B; stack budget {} (total {} B)",
                     sizeof(gw::fw::EcuNode), sizeof(gw::fw::EcuApp), gw::fw::kEcuNodeRamBudget, stacks, total);
}

}  // namespace gw::sim
