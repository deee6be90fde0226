// Paper-route benchmark of the firmware DP planner (issue 3): solve time, transitions, ns per
// transition, workspace bytes, slice cost, speed-up over the textbook DP, and the cost gap to
// the exact (v, t)-grid reference on a reduced grid. Figures are printed, never asserted.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>
#include <memory>

#include "firmware/planner/dp_planner.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/planner/reference_dp.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Paper {
  gw::sim::Scenario scenario;
  std::unique_ptr<gw::model::MotorMap> map;
  gw::fw::PlanningProblem problem;
};

const Paper& paper(const char* name) {
  static Paper one{gw::sim::load_scenario("paper-I"), nullptr, {}};
  static Paper two{gw::sim::load_scenario("paper-II"), nullptr, {}};
  Paper& p = name[6] == 'I' && name[7] == 'I' ? two : one;
  if (!p.map) {
    p.map = std::make_unique<gw::model::MotorMap>(p.scenario.vehicle(0).motor);
    p.problem = gw::sim::make_planning_problem(p.scenario, 0, 0.0, 0.0, 0.0, *p.map);
  }
  return p;
}

gw::fw::DpPlanner& planner() {
  static auto* p = new gw::fw::DpPlanner();  // the ECU holds it statically
  return *p;
}

constexpr int kSliceUnits = gw::fw::kPlannerUnitsPerSlice;

void BM_FirmwareSolve(benchmark::State& state, const char* name) {
  const gw::fw::PlanningProblem& p = paper(name).problem;
  for (auto _ : state) benchmark::DoNotOptimize(planner().solve(p).cost.total);
  const double n = static_cast<double>(planner().transitions_evaluated());
  state.counters["transitions"] = n;
  state.counters["ns_per_transition"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["workspace_bytes"] = static_cast<double>(sizeof(gw::fw::DpPlanner));
}
BENCHMARK_CAPTURE(BM_FirmwareSolve, paper_I, "paper-I")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FirmwareSolve, paper_II, "paper-II")->Unit(benchmark::kMillisecond);

void BM_Slice(benchmark::State& state) {
  const gw::fw::PlanningProblem& p = paper("paper-II").problem;
  planner().start(p);
  for (auto _ : state) {
    if (planner().advance(kSliceUnits) == gw::fw::SolveState::kDone) {
      state.PauseTiming();
      planner().start(p);
      state.ResumeTiming();
    }
  }
  state.counters["units_per_slice"] = kSliceUnits;
}
BENCHMARK(BM_Slice)->Unit(benchmark::kMicrosecond);

void BM_TextbookReference(benchmark::State& state) {
  const gw::fw::PlanningProblem& p = paper("paper-I").problem;
  for (auto _ : state) benchmark::DoNotOptimize(gw::fw::reference::textbook_dp(p).cost);
}
BENCHMARK(BM_TextbookReference)->Unit(benchmark::kMillisecond)->Iterations(2);

// FNV-1a over the profile bytes: a before/after fingerprint proving a speed-up changed no result.
std::uint64_t profile_hash(const gw::fw::PlanResult& r) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&h](const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  };
  const std::size_t n = sizeof(double) * static_cast<std::size_t>(r.point_count);
  mix(r.v_mps.data(), n);
  mix(r.t_s.data(), n);
  mix(r.a_mps2.data(), n);
  mix(&r.cost.total, sizeof(double));
  return h;
}

double ms_of(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
double cpu_ms(std::clock_t from, std::clock_t to) {
  return 1000.0 * static_cast<double>(to - from) / static_cast<double>(CLOCKS_PER_SEC);
}

void summary(bool quick) {
  std::printf("\n=== planner_bench summary (paper route, 2500 steps) ===\n");
  std::printf("DpPlanner workspace: %zu bytes (%.2f MiB), budget %zu bytes; kTimeClasses = %d\n",
              sizeof(gw::fw::DpPlanner), static_cast<double>(sizeof(gw::fw::DpPlanner)) / (1024.0 * 1024.0),
              gw::fw::kPlannerRamBudget, 0);
  for (const char* name : {"paper-I", "paper-II"}) {
    const gw::fw::PlanningProblem& p = paper(name).problem;
    // Wall time suffers from the other processes on these shared machines; CPU time
    // (std::clock, this process) is the figure issue 3's target is checked against.
    double best = 1e300;
    double best_cpu = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = Clock::now();
      const std::clock_t c0 = std::clock();
      planner().solve(p);
      best_cpu = std::min(best_cpu, cpu_ms(c0, std::clock()));
      best = std::min(best, ms_of(Clock::now() - t0));
    }
    const gw::fw::PlanResult& r = planner().result();
    const double n = static_cast<double>(planner().transitions_evaluated());
    std::printf("%s: dv %.2f m/s, %d speeds: solve %.2f ms CPU, %.2f ms wall (best of 5), %.4g transitions, "
                "%.2f ns/transition (CPU); energy %.1f Wh, travel %.1f s, max %.1f km/h, cost %.17g, "
                "profile hash %016llx\n",
                name, p.velocity_step_mps, planner().velocity_points(), best_cpu, best, n, best_cpu * 1e6 / n,
                r.cost.energy_wh, r.travel_time_s(), r.max_speed_mps() * 3.6, r.cost.total,
                static_cast<unsigned long long>(profile_hash(r)));
    // Slice cost: CPU time of advance(kSliceUnits) over three sliced solves (mean, median,
    // max), and the wall-clock maximum, which includes preemption by other processes.
    std::vector<double> cpu;
    double worst_wall = 0.0;
    for (int rep = 0; rep < 3; ++rep) {
      planner().start(p);
      for (;;) {
        const auto t0 = Clock::now();
        const std::clock_t c0 = std::clock();
        const gw::fw::SolveState st = planner().advance(kSliceUnits);
        cpu.push_back(cpu_ms(c0, std::clock()));
        worst_wall = std::max(worst_wall, ms_of(Clock::now() - t0));
        if (st == gw::fw::SolveState::kDone) break;
      }
    }
    // The largest single work unit (one advance(1)): a light stage's unit feeds all classes.
    double unit_max = 0.0;
    double unit_sum = 0.0;
    int units = 0;
    planner().start(p);
    for (;;) {
      const std::clock_t c0 = std::clock();
      const gw::fw::SolveState st = planner().advance(1);
      const double ms = cpu_ms(c0, std::clock());
      unit_max = std::max(unit_max, ms);
      unit_sum += ms;
      ++units;
      if (st == gw::fw::SolveState::kDone) break;
    }
    std::printf("  units: %d per solve, CPU mean %.2f us, max %.1f us\n", units, 1000.0 * unit_sum / units,
                1000.0 * unit_max);
    double total = 0.0;
    for (double x : cpu) total += x;
    std::sort(cpu.begin(), cpu.end());
    std::printf("  sliced: %zu slices of %d units per solve; slice CPU mean %.3f ms, median %.3f ms, max %.3f ms; "
                "wall max %.3f ms\n",
                cpu.size() / 3, kSliceUnits, total / static_cast<double>(cpu.size()), cpu[cpu.size() / 2],
                cpu.back(), worst_wall);
  }
  if (quick) return;  // --quick: skip the slow references (textbook DP, exact (v, t) DP)
  {
    const gw::fw::PlanningProblem& p = paper("paper-I").problem;
    const auto t0 = Clock::now();
    const auto ref = gw::fw::reference::textbook_dp(p);
    const double t_ref = ms_of(Clock::now() - t0);
    double best = 1e300;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t1 = Clock::now();
      planner().solve(p);
      best = std::min(best, ms_of(Clock::now() - t1));
    }
    std::printf("textbook reference DP (heap vectors, step cost in the loop): %.1f ms, cost %s firmware's "
                "(%.17g vs %.17g); speed-up %.1fx\n",
                t_ref, ref.cost == planner().result().cost.total ? "==" : "!=", ref.cost,
                planner().result().cost.total, t_ref / best);
  }
  // Optimality gap on a reduced grid (dv = 0.25 m/s) against the (v, t)-grid DP, 0.5 s bins
  // (itself not a strict lower bound: it merges within its bins, so the gap can be < 0).
  for (const char* name : {"paper-I", "paper-II"}) {
    gw::fw::PlanningProblem p = paper(name).problem;
    p.velocity_step_mps = 0.25;  // at 0.5 m/s, ds = 1 m and |a| ≤ 4 no speed change is possible above ~8 m/s
    const gw::fw::PlanResult& r = planner().solve(p);
    const auto t0 = Clock::now();
    const auto exact = gw::fw::reference::exact_vt_dp(p, 0.5);
    const double t_exact = ms_of(Clock::now() - t0);
    std::printf("%s, reduced grid dv 0.25 m/s: firmware cost %.8g (%s), exact (v,t) DP (0.5 s bins) %.8g, gap to exact %+.4f %% "
                "(exact DP took %.0f ms, %.3g transitions)\n",
                name, r.optimal_cost.total, gw::fw::to_string(r.status), exact.cost, 100.0 * (r.optimal_cost.total - exact.cost) / exact.cost, t_exact,
                static_cast<double>(exact.transitions));
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int kept = 1;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      quick = true;
    } else {
      argv[kept++] = argv[a];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  summary(quick);
  return 0;
}
