// The target's DP plan against the host's (docs/target.md "Same plan"): the planner image
// (greenwave-plan-m7.elf) boots in QEMU's mps2-an500 with a vehicle's calibration sector and
// plans as the ECU does before release; the same calibration is planned here by the same
// firmware code built for x86-64. Both run EcuApp::plan_step in dp_slice-sized steps, so they
// must reach the same plan: the same status, the same light arrivals within 1e-6 s and the
// same cost within 1e-9 relative (both builds round every double operation the same way: no
// fused multiply-add, -ffp-contract=off; the C libraries' exp/log/pow may differ in the last
// bit, which the tolerances allow). Prints both plans and the target's instruction counts.
// Usage: target_plan_check SCENARIO VEHICLE   (exit 0 pass, 1 differ, 2 cannot run)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "firmware/app/ecu_app.hpp"
#include "firmware/scheduler/task_table.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/target/console_lines.hpp"
#include "sim_host/target/qemu_run.hpp"
#include "sim_host/target/target_image.hpp"

namespace {

constexpr double kArrivalTolS = 1e-6;
constexpr double kCostRelTol = 1e-9;
constexpr double kQemuTimeoutS = 900.0;

bool field_double(const std::string& out, const std::string& prefix, const std::string& key, double& v) {
  return gw::sim::parse_double_bits(gw::sim::console_field(out, prefix, key), v);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: target_plan_check SCENARIO VEHICLE\n");
    return 2;
  }
  const std::string scenario = argv[1];
  const int vehicle = std::atoi(argv[2]);
  gw::sim::Scenario s;
  try {
    s = gw::sim::load_scenario(scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "target_plan_check: scenario %s: %s\n", scenario.c_str(), e.what());
    return 2;
  }
  const std::string elf = gw::sim::find_target_image("greenwave-plan-m7.elf");
  if (elf.empty()) {
    std::fprintf(stderr, "target_plan_check: greenwave-plan-m7.elf not built (cmake --preset cortex-m7 && cmake --build --preset cortex-m7)\n");
    return 2;
  }
  std::string err;
  const auto cal = gw::sim::target_calibration(s, vehicle - 1, false, err);
  char dir_tmpl[] = "/tmp/gw-target-plan-XXXXXX";
  const char* dir = ::mkdtemp(dir_tmpl);
  const std::string cal_path = std::string(dir != nullptr ? dir : "/tmp") + "/vehicle.cal";
  if (cal.empty() || !gw::sim::write_target_calibration(cal_path, cal, err)) {
    std::fprintf(stderr, "target_plan_check: %s\n", err.c_str());
    return 2;
  }
  gw::sim::QemuTarget t;
  t.elf = elf;
  t.calibration = cal_path;
  const gw::sim::CapturedRun run = gw::sim::run_captured(gw::sim::qemu_command(t), kQemuTimeoutS);
  std::remove(cal_path.c_str());
  if (dir != nullptr) std::remove(dir);
  std::printf("--- target console ---\n%s--- end ---\n", run.output.c_str());
  if (!run.error.empty() || run.timed_out || run.exit_code != 0) {
    std::fprintf(stderr, "target_plan_check: QEMU %s (exit %d)\n",
                 !run.error.empty() ? run.error.c_str() : run.timed_out ? "timed out" : "failed", run.exit_code);
    return 2;
  }

  // The host: the same calibration, the same slicing.
  auto app = std::make_unique<gw::fw::EcuApp>();
  app->init(gw::sim::make_ecu_calibration(s, vehicle - 1));
  const int units = static_cast<int>(gw::fw::kDpSliceTask.work_units);
  long slices = 0;
  gw::fw::PlanPhase phase = app->plan_phase();
  while (phase != gw::fw::PlanPhase::ready && phase != gw::fw::PlanPhase::failed) {
    phase = app->plan_step(nullptr, units);
    ++slices;
  }
  const gw::fw::PlanResult& h = app->plan();

  int bad = 0;
  const long t_slices = std::atol(gw::sim::console_field(run.output, "plan solve_ns", "slices").c_str());
  const int t_status = std::atoi(gw::sim::console_field(run.output, "plan phase", "status").c_str());
  std::printf("status: host %d target %d; slices: host %ld target %ld\n", static_cast<int>(h.status), t_status, slices, t_slices);
  if (t_status != static_cast<int>(h.status)) ++bad;
  const char* terms[] = {"total", "energy_wh", "mobility", "comfort", "penalty"};
  const double host_terms[] = {h.cost.total, h.cost.energy_wh, h.cost.mobility, h.cost.comfort, h.cost.penalty};
  for (int i = 0; i < 5; ++i) {
    double v = 0.0;
    if (!field_double(run.output, "plan cost", terms[i], v)) {
      std::printf("cost %s: missing on the target's console\n", terms[i]);
      ++bad;
      continue;
    }
    const double rel = std::fabs(v - host_terms[i]) / std::max(1e-300, std::fabs(host_terms[i]));
    const bool ok = host_terms[i] == v || rel <= kCostRelTol;
    std::printf("cost %-9s host %.17g target %.17g rel %.3g %s\n", terms[i], host_terms[i], v, host_terms[i] == v ? 0.0 : rel,
                ok ? (host_terms[i] == v ? "identical" : "ok") : "DIFFERS");
    if (!ok) ++bad;
  }
  for (std::size_t i = 0; i < h.lights.size(); ++i) {
    double v = 0.0;
    const std::string prefix = "plan light " + std::to_string(i);
    if (!field_double(run.output, prefix, "arrival_s", v)) {
      std::printf("light %zu: missing on the target's console\n", i);
      ++bad;
      continue;
    }
    const double d = std::fabs(v - h.lights[i].arrival_s);
    const bool ok = d <= kArrivalTolS;
    std::printf("light %zu arrival host %.12f s target %.12f s diff %.3g s %s\n", i, h.lights[i].arrival_s, v, d,
                ok ? (d == 0.0 ? "identical" : "ok") : "DIFFERS");
    if (!ok) ++bad;
  }
  std::printf("%s: %s vehicle %d, target plan %s the host's\n", bad == 0 ? "PASS" : "FAIL", s.name.c_str(), vehicle,
              bad == 0 ? "equals" : "differs from");
  return bad == 0 ? 0 : 1;
}
