// Benchmark of the firmware DP planner: the old (time-price classes) and the new (Lagrangian)
// planner in the same run on the paper leaders (vehicle 1 and every new leader the strategy
// produces) and 50 generated instances: cost, certified lower bound, gap on the
// route-dependent cost, CPU ms, workspace bytes; plus the slice cost. Figures are printed,
// never asserted.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>
#include <memory>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_bound.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "tests/planner/legacy/legacy_dp_planner.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/planner/generated_instances.hpp"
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
    if (planner().advance(kSliceUnits) == gw::fw::SolveState::done) {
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

double cpu_ms(std::clock_t from, std::clock_t to) {
  return 1000.0 * static_cast<double>(to - from) / static_cast<double>(CLOCKS_PER_SEC);
}

// One instance of the comparison table: old (time-price classes) and new planner in the same
// run, the new planner's certified bound, and both gaps on the route-dependent cost.
using Row = gw::fw::testing::GeneratedInstance;

double cpu_of(const std::function<void()>& f, int reps) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const std::clock_t c0 = std::clock();
    f();
    best = std::min(best, cpu_ms(c0, std::clock()));
  }
  return best;
}

struct Stats {
  double worst_gap = 0.0;
  double worst_cpu = 0.0;
  int count = 0;
  int infeasible = 0;
};

// --exact: also solve each selected row with the pruned exact (v, t) reference.
bool g_exact = false;
// --detail: print each selected row's start, lights and the plan's arrivals.
bool g_detail = false;

void print_row(const Row& row, int reps, Stats& st) {
  static auto* legacy = new gw::fw::legacy::TimeClassDpPlanner();
  static auto* bound = new gw::fw::DualBound();
  const gw::fw::PlanningProblem& p = row.problem;
  const double old_ms = cpu_of([&] { legacy->solve(p); }, reps);
  const gw::fw::PlanResult& old_r = legacy->result();
  const double old_cost = old_r.status == gw::fw::PlanStatus::optimal ? old_r.cost.total : NAN;
  const double new_ms = cpu_of([&] { planner().solve(p); }, reps);
  const gw::fw::PlanResult& r = planner().result();
  if (r.status != gw::fw::PlanStatus::optimal) {
    std::printf("%-28s %-14s old %12.4f  new: %s (%d passes)\n", row.name.c_str(), "", old_cost, gw::fw::to_string(r.status),
                planner().passes());
    ++st.infeasible;
    return;
  }
  const std::array<double, gw::fw::kMaxLights> arrivals = planner().light_arrivals();
  const gw::fw::BoundResult& b = bound->compute(p, r.cost.total, planner().multipliers().data(), arrivals.data());
  const double gap = gw::fw::route_dependent_gap(r.cost.total, b.bound, b.fixed_cost);
  const double old_gap = std::isnan(old_cost) ? NAN : gw::fw::route_dependent_gap(old_cost, b.bound, b.fixed_cost);
  std::printf("%-28s route-dep. %10.4f | old %12.4f gap %8.3f %% %6.1f ms | new %12.4f gap %7.3f %% %6.1f ms %2d passes%s | bound %12.4f (%d nodes)\n",
              row.name.c_str(), b.bound - b.fixed_cost, old_cost, 100.0 * old_gap, old_ms, r.cost.total, 100.0 * gap, new_ms,
              planner().passes(), planner().spliced() ? " spliced" : "        ", b.bound, b.nodes);
  if (g_detail) {
    std::printf("%-28s s0 %.1f m, v0 %.2f m/s, t0 %.2f s, t_max %.1f s\n", "", p.s0_m, p.v0_mps, p.t0_s, p.t_max_s);
    for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) {
      const gw::model::SignalTiming& L = p.lights[static_cast<unsigned>(l)];
      const int k = gw::fw::light_point_index(L.position_m, p.s0_m, p.ds_m);
      const double t_min = k >= 1 && k < p.t_min_count ? p.t_min_s[k] : -1e300;
      const std::string t_min_text = t_min > -1e299 ? fmt::format("{:.2f} s", t_min) : std::string("none");
      std::printf("%-28s light at %.0f m: green %.1f s, red %.1f s, offset %.1f s, t_min %s; plan arrives %.2f s at %.2f m/s\n", "",
                  L.position_m, L.green_s, L.red_s, L.offset_s, t_min_text.c_str(), r.t_s[static_cast<unsigned>(k)],
                  r.v_mps[static_cast<unsigned>(k)]);
    }
    std::string weakest;
    for (int l = 0; l < b.weakest_depth; ++l)
      weakest += fmt::format(" [{:.1f}, {:.1f})", b.weakest[static_cast<unsigned>(l)].a, b.weakest[static_cast<unsigned>(l)].b);
    std::printf("%-28s bound's weakest windows:%s\n", "", b.weakest_depth > 0 ? weakest.c_str() : " none (the root)");
  }
  if (g_exact) {
    const std::clock_t c0 = std::clock();
    const gw::fw::reference::GreenVtResult x = gw::fw::reference::green_vt_dp(p, 0.01, r.cost.total);
    std::printf("%-28s exact (v,t) DP, bin 0.01 s: cost %12.4f  plan above it %7.3f %%, bound below it %7.3f %%  %.1e labels (peak %.1e) %.0f ms\n",
                "", x.cost, 100.0 * (r.cost.total - x.cost) / (x.cost - b.fixed_cost), 100.0 * (x.cost - b.bound) / (x.cost - b.fixed_cost),
                static_cast<double>(x.labels), static_cast<double>(x.peak_labels), cpu_ms(c0, std::clock()));
  }
  st.worst_gap = std::max(st.worst_gap, gap);
  st.worst_cpu = std::max(st.worst_cpu, new_ms);
  ++st.count;
}


// --only TEXT: the rows whose name contains TEXT (empty: all).
std::string g_only;
bool wanted(const Row& row) { return g_only.empty() || row.name.find(g_only) != std::string::npos; }

void summary(bool quick) {
  std::printf("\n=== planner_bench summary ===\n");
  std::printf("workspace: new DpPlanner %zu B (budget %zu B), old time-class planner %zu B; EcuNode budget 1 MiB\n",
              sizeof(gw::fw::DpPlanner), gw::fw::kPlannerRamBudget, sizeof(gw::fw::legacy::TimeClassDpPlanner));
  std::printf("gap = (cost - bound) / (bound - fixed part), fixed part = beta*M(v0) of the first step; CPU = best of %d, std::clock\n",
              quick ? 1 : 3);
  const int reps = quick ? 1 : 3;
  std::vector<Row> paper_rows;
  for (const char* name : {"paper-I", "paper-II"}) {
    const gw::sim::Scenario s = gw::sim::load_scenario(name);
    gw::sim::PlatoonPlan plan = gw::sim::plan_platoon(s);
    for (std::size_t i = 0; i < plan.ecus.size(); ++i) {
      const gw::fw::EcuApp& e = *plan.ecus[i];
      if (!e.decision().leader) continue;
      static std::vector<std::unique_ptr<gw::fw::EcuApp>> keep;  // the problems' t_min live in the EcuApp
      paper_rows.push_back({fmt::format("{} vehicle {}", name, i + 1), e.planning_problem()});
      keep.push_back(std::move(plan.ecus[i]));
    }
  }
  Stats leaders;
  for (const Row& row : paper_rows) {
    if (wanted(row)) print_row(row, reps, leaders);
  }
  std::printf("paper leaders: %d plans, worst gap %.3f %%, worst CPU %.1f ms\n", leaders.count, 100.0 * leaders.worst_gap, leaders.worst_cpu);
  Stats gen;
  for (const Row& row : gw::fw::testing::generated_instances(gw::sim::load_scenario("paper-I"), gw::sim::load_scenario("paper-II"))) {
    if (wanted(row)) print_row(row, 1, gen);
  }
  std::printf("generated: %d plans (+%d without a feasible plan found), worst gap %.3f %%, worst CPU %.1f ms\n", gen.count,
              gen.infeasible, 100.0 * gen.worst_gap, gen.worst_cpu);
  // Slice cost on every paper leader: CPU time of advance(kSliceUnits), and the slice count per
  // solve (one slice per 10 ms period: the real-time planning time), old and new planner.
  static auto* legacy = new gw::fw::legacy::TimeClassDpPlanner();
  for (const Row& row : paper_rows) {
    if (!wanted(row)) continue;
    const gw::fw::PlanningProblem& p = row.problem;
    std::vector<double> cpu;
    planner().start(p);
    for (;;) {
      const std::clock_t c0 = std::clock();
      const gw::fw::SolveState st = planner().advance(kSliceUnits);
      cpu.push_back(cpu_ms(c0, std::clock()));
      if (st == gw::fw::SolveState::done) break;
    }
    // The longest single work unit (what bounds a slice's overrun).
    double unit_max = 0.0;
    int unit_at = 0;
    int units = 0;
    planner().start(p);
    for (;;) {
      const auto c0 = Clock::now();
      const gw::fw::SolveState st = planner().advance(1);
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - c0).count();
      if (us > unit_max) {
        unit_max = us;
        unit_at = units;
      }
      ++units;
      if (st == gw::fw::SolveState::done) break;
    }
    std::printf("%-28s longest work unit %.0f us (unit %d of %d, wall clock)\n", row.name.c_str(), unit_max, unit_at, units);
    int old_slices = 1;
    legacy->start(p);
    while (legacy->advance(kSliceUnits) != gw::fw::legacy::LegacySolveState::done) ++old_slices;
    std::sort(cpu.begin(), cpu.end());
    std::printf("%-28s sliced: %zu slices of %d units (%.2f s at one per 10 ms; old planner %d, %.2f s); slice CPU median %.3f ms, max %.3f ms; %d window rounds\n",
                row.name.c_str(), cpu.size(), kSliceUnits, 0.01 * static_cast<double>(cpu.size()), old_slices, 0.01 * old_slices,
                cpu[cpu.size() / 2], cpu.back(), planner().rounds());
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int kept = 1;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[a], "--detail") == 0) {
      g_detail = true;
    } else if (std::strcmp(argv[a], "--exact") == 0) {
      g_exact = true;
    } else if (std::strcmp(argv[a], "--only") == 0 && a + 1 < argc) {
      g_only = argv[++a];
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
