// The planner image: the ECU's EcuApp, flashed with a vehicle's calibration, plans its DP from
// the start as the ECU does before release (EcuApp::plan_step in dp_slice-sized steps), and
// prints the plan (status, cost terms and light arrivals as exact double bits) and the
// cycles of every slice and of the whole solve (docs/target.md). The host compares the plan
// with its own solve of the same calibration (tests/target/).
#include <cstdint>

#include "firmware/app/ecu_app.hpp"
#include "firmware/ecu_node/calibration_image.hpp"
#include "firmware/scheduler/exec_histogram.hpp"
#include "firmware/scheduler/task_table.hpp"
#include "hal/board/mps2_an500/board.hpp"

namespace {
gw::fw::EcuApp g_app;
gw::fw::ExecHistogram g_slices;
gw::fw::CalibrationImage g_image;
}  // namespace

int gw_image_main() {
  using gw::board::console;
  if (!gw::board::read_calibration(g_image)) return 2;
  console().text("plan-image node ").dec(static_cast<std::uint64_t>(g_image.cal.node_index)).end();
  const std::uint64_t t0 = gw::board::SysTickClock::cycles();
  g_app.init(g_image.cal);
  const std::uint64_t t_init = gw::board::SysTickClock::cycles();
  std::uint64_t slices = 0;
  gw::fw::PlanPhase phase = g_app.plan_phase();
  const int units = static_cast<int>(gw::fw::kDpSliceTask.work_units);
  while (phase != gw::fw::PlanPhase::ready && phase != gw::fw::PlanPhase::failed) {
    const std::uint64_t s = gw::board::SysTickClock::cycles();
    phase = g_app.plan_step(nullptr, units);
    g_slices.add(gw::board::SysTickClock::cycles_to_ns(gw::board::SysTickClock::cycles() - s));
    ++slices;
  }
  const std::uint64_t t1 = gw::board::SysTickClock::cycles();
  const gw::fw::PlanResult& r = g_app.plan();
  console().text("plan phase ").dec(static_cast<std::uint64_t>(phase)).text(" status ").dec(static_cast<std::uint64_t>(r.status)).end();
  console().text("plan init_ns ").dec(gw::board::SysTickClock::cycles_to_ns(t_init - t0)).end();
  console().text("plan solve_ns ").dec(gw::board::SysTickClock::cycles_to_ns(t1 - t_init)).text(" slices ").dec(slices)
      .text(" units_per_slice ").dec(static_cast<std::uint64_t>(units)).end();
  console().text("plan slice_ns min ").dec(g_slices.min()).text(" p50 ").dec(g_slices.percentile(0.5))
      .text(" p99 ").dec(g_slices.percentile(0.99)).text(" max ").dec(g_slices.max()).end();
  console().text("plan cost total ").bits(r.cost.total).text(" energy_wh ").bits(r.cost.energy_wh)
      .text(" mobility ").bits(r.cost.mobility).text(" comfort ").bits(r.cost.comfort)
      .text(" penalty ").bits(r.cost.penalty).text(" red_arrivals ").sdec(r.cost.red_arrivals).end();
  console().text("plan points ").sdec(r.point_count).text(" travel_time_s ").bits(r.travel_time_s()).end();
  for (std::size_t i = 0; i < r.lights.size(); ++i) {
    console().text("plan light ").dec(i).text(" step ").sdec(r.lights[i].step).text(" arrival_s ")
        .bits(r.lights[i].arrival_s).text(" green ").dec(r.lights[i].green ? 1U : 0U).end();
  }
  console().text("main_stack hwm ").dec(gw::board::main_stack_high_water()).text(" bytes ")
      .dec(gw::board::main_stack_size()).end();
  console().text("plan done").end();
  return 0;
}
