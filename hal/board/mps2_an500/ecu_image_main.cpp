// The ECU image: the same firmware as a greenwave-ecu process (EcuNode, its task table, SecOC,
// the ISO-TP plan transfer), on the board's clock, with UART0 as its CAN link in SLCAN (the
// adapter side: the host opens it like a CANable, hal/slcan) and lockstep releases from the
// host's SimSync frames (hal/lockstep), exactly as in a greenwave-ecu process. At the host's
// Stop it prints its RAM, stack and task report on the console (docs/target.md "Console")
// and exits 0 through semihosting.
#include <cstdint>

#include "firmware/ecu_node/calibration_image.hpp"
#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/scheduler/task_table.hpp"
#include "hal/board/mps2_an500/board.hpp"
#include "hal/board/mps2_an500/task_stacks.hpp"
#include "hal/lockstep/lockstep_clock.hpp"
#include "hal/slcan/slcan_port.hpp"

namespace {

gw::fw::EcuNode g_node;
gw::fw::CalibrationImage g_image;
gw::board::BoardTaskStacks g_stacks;

// How long one step waits for the next release before looking again (the image has no stop
// flag of its own: it ends at the host's Stop).
constexpr std::uint64_t kStepWaitUs = 50'000;

void report_task(const char* name, const gw::fw::TaskStats& t, std::size_t stack_hwm, std::size_t stack_size) {
  using gw::board::console;
  console().text("task ").text(name).text(" count ").dec(t.count).text(" min_ns ").dec(t.count ? t.min_ns : 0U)
      .text(" mean_ns ").dec(t.mean_ns()).text(" max_ns ").dec(t.max_ns).text(" p50_ns ").dec(t.hist.percentile(0.5))
      .text(" p90_ns ").dec(t.hist.percentile(0.9)).text(" p99_ns ").dec(t.hist.percentile(0.99))
      .text(" p999_ns ").dec(t.hist.percentile(0.999)).text(" clean_count ").dec(t.hist_clean.count())
      .text(" clean_p50_ns ").dec(t.hist_clean.percentile(0.5)).text(" clean_p99_ns ").dec(t.hist_clean.percentile(0.99))
      .text(" clean_max_ns ").dec(t.hist_clean.max()).text(" total_ns ").dec(t.total_ns)
      .text(" preempted ").dec(t.preempted).text(" overruns ").dec(t.overruns)
      .text(" overruns_preempted ").dec(t.overruns_preempted).text(" stack_hwm ").dec(stack_hwm)
      .text(" stack_bytes ").dec(stack_size).end();
}

void report() {
  using gw::board::console;
  const auto& k = g_node.counters();
  console().text("counters ticks ").dec(k.ticks).text(" hold_ticks ").dec(k.hold_ticks).text(" run_ticks ").dec(k.run_ticks)
      .text(" tick_gaps ").dec(k.tick_gaps).text(" host_sync_late ").dec(k.sync_late)
      .text(" dp_releases ").dec(k.dp_releases).text(" dp_slices_max_per_release ").dec(k.dp_slices_max_per_release)
      .text(" plan_rx_ok ").dec(k.plan_rx_ok).text(" plan_rx_bad ").dec(k.plan_rx_bad).text(" plan_tx_ok ").dec(k.plan_tx_ok)
      .text(" plan_tx_retries ").dec(k.plan_tx_retries).text(" plan_tx_failed ").dec(k.plan_tx_failed)
      .text(" tx_failures ").dec(k.tx_failures).text(" rx_drops ").dec(g_node.decoder().total_drops())
      .text(" spat_changes ").dec(k.spat_changes).text(" spat_replans ").dec(g_node.app().spat_replans())
      .text(" spat_guard_ticks ").dec(g_node.app().spat_guard_ticks()).text(" gap_guard_ticks ")
      .dec(g_node.app().gap_guard_ticks()).text(" leader_switches ").dec(g_node.app().leader_switches()).end();
  console().text("drops");
  for (std::size_t i = 0; i < static_cast<std::size_t>(gw::fw::DropReason::count); ++i) {
    const auto r = static_cast<gw::fw::DropReason>(i);
    console().text(" ").text(gw::fw::to_string(r)).text(" ").dec(g_node.decoder().drops(r));
  }
  console().end();
  const auto& sc = g_node.secoc().counters();
  console().text("secoc enabled ").dec(g_node.secoc().enabled() ? 1U : 0U).text(" verified_spat ").dec(sc.verified_spat)
      .text(" verified_beacon ").dec(sc.verified_beacon).text(" mac_fail_spat ").dec(sc.mac_fail_spat)
      .text(" mac_fail_beacon ").dec(sc.mac_fail_beacon).text(" replay_spat ").dec(sc.replay_spat)
      .text(" replay_beacon ").dec(sc.replay_beacon).text(" unpaired ").dec(sc.unpaired)
      .text(" no_reference ").dec(sc.no_reference).text(" malformed ").dec(sc.malformed).end();
  console().text("main_stack hwm ").dec(gw::board::main_stack_high_water()).text(" bytes ")
      .dec(gw::board::main_stack_size()).end();
  for (std::size_t i = 0; i < gw::fw::kTaskCount; ++i) {
    report_task(gw::fw::kTaskTable[i].name, g_node.task_stats(static_cast<gw::fw::TaskId>(i)), g_stacks.high_water(i),
                g_stacks.size(i));
  }
}

}  // namespace

int gw_image_main() {
  using gw::board::console;
  if (!gw::board::read_calibration(g_image)) return 2;
  static gw::hal::SlcanPort port(gw::board::can_uart(), gw::hal::SlcanConfig{.role = gw::hal::SlcanRole::device});
  static gw::hal::LockstepClock clock(port, gw::board::clock(), std::uint64_t{gw::fw::kBasePeriodUs} * 1000U);
  g_stacks.paint();
  gw::fw::EcuNodeOptions opt = g_image.options;
  opt.stacks = &g_stacks;
  g_node.init(g_image.cal, clock.port(), clock, opt);
  console().text("ecu-image node ").dec(static_cast<std::uint64_t>(g_image.cal.node_index))
      .text(" ram ecu_node ").dec(sizeof(gw::fw::EcuNode)).text(" ecu_node_budget ").dec(gw::fw::kEcuNodeRamBudget)
      .text(" ecu_app ").dec(sizeof(gw::fw::EcuApp)).end();

  while (!g_node.stop_requested()) (void)g_node.step(kStepWaitUs);

  report();
  const auto s = port.stats();
  console().text("slcan lines ").dec(s.lines).text(" frames_received ").dec(s.frames_received)
      .text(" frames_sent ").dec(s.frames_sent).text(" garbage ").dec(s.garbage).text(" truncated ").dec(s.truncated)
      .text(" overlong ").dec(s.overlong).text(" fd_refused ").dec(s.fd_refused).text(" rx_overruns ").dec(s.rx_overruns)
      .text(" uart_overruns ").dec(gw::board::can_uart().overruns()).text(" uart_ring_drops ")
      .dec(gw::board::can_uart().ring_full_drops()).end();
  const gw::fw::PlanResult& r = g_node.app().plan();
  console().text("plan status ").dec(static_cast<std::uint64_t>(r.status)).text(" total ").bits(r.cost.total)
      .text(" energy_wh ").bits(r.cost.energy_wh).end();
  console().text("ecu-image done").end();
  return 0;
}
