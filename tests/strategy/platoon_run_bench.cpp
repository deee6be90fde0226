// Wall time of a whole paper scenario run in-process (20 vehicles, DP leaders, CACC
// followers, 10 ms control, plant at 1 ms) and its real-time factor. Target:
// ≤ 2 s per run. Figures are printed, never asserted.
#include <benchmark/benchmark.h>

#include <chrono>

#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace {

void BM_PlatoonRun(benchmark::State& state, const char* name) {
  const gw::sim::Scenario s = gw::sim::load_scenario(name);
  double simulated = 0.0;
  for (auto _ : state) {
    const auto r = gw::sim::run_platoon(s);
    simulated = r.simulated_s;
    benchmark::DoNotOptimize(r.vehicles.data());
  }
  state.counters["simulated_s"] = simulated;
  // Real-time factor = simulated seconds per wall second of one run.
  state.counters["realtime_factor"] =
      benchmark::Counter(simulated * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PlanningPass(benchmark::State& state, const char* name) {
  const gw::sim::Scenario s = gw::sim::load_scenario(name);
  int leaders = 0;
  for (auto _ : state) {
    const auto plan = gw::sim::plan_platoon(s);
    leaders = 0;
    for (const auto& e : plan.ecus) leaders += e->decision().leader;
  }
  state.counters["dp_leaders"] = leaders;
}

}  // namespace

BENCHMARK_CAPTURE(BM_PlatoonRun, paper_I, "paper-I")->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlatoonRun, paper_II, "paper-II")->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK_CAPTURE(BM_PlanningPass, paper_II, "paper-II")->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK_MAIN();
