// Interval reachability (firmware/planner/window_reachability.hpp) against every speed
// sequence of tiny instances: every sequence that meets the windows arrives inside the
// reported range, a combination reported empty has no such sequence, and without windows the
// earliest arrival is the exact minimum over all sequences.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "firmware/planner/route_grid.hpp"
#include "firmware/planner/step_cost.hpp"
#include "firmware/planner/transition_table.hpp"
#include "firmware/planner/window_reachability.hpp"
#include "tests/planner/planner_fixtures.hpp"

namespace gw::fw {
namespace {

struct Sequence {
  std::vector<double> t;  // time at every point
};

// Every grid speed sequence v_1 … v_N within the speed limits and the acceleration limits
// that reaches the route end by t_max, with its times.
std::vector<Sequence> all_sequences(const RouteGrid& g) {
  const PlanningProblem& p = *g.problem;
  std::vector<Sequence> out;
  std::vector<int> idx(static_cast<std::size_t>(g.steps + 1), 0);
  const double limit = std::pow(static_cast<double>(g.nv), g.steps);
  for (double code = 0; code < limit; ++code) {
    double c = code;
    for (int k = 1; k <= g.steps; ++k) {
      idx[static_cast<std::size_t>(k)] = static_cast<int>(std::fmod(c, g.nv));
      c = std::floor(c / g.nv);
    }
    Sequence s;
    s.t.assign(static_cast<std::size_t>(g.steps + 1), p.t0_s);
    bool ok = true;
    double v = p.v0_mps;
    for (int k = 1; k <= g.steps && ok; ++k) {
      const int j = idx[static_cast<std::size_t>(k)];
      const double w = j * g.dv;
      const StepTerms st = step_terms(p, v, w);
      ok = st.valid && j <= g.speed_limit_index(k);
      if (ok) s.t[static_cast<std::size_t>(k)] = s.t[static_cast<std::size_t>(k - 1)] + st.dt_s;
      v = w;
    }
    if (ok && s.t.back() <= p.t_max_s) out.push_back(std::move(s));
  }
  return out;
}

struct Built {
  PlanningProblem p;
  RouteGrid grid;
  std::unique_ptr<TransitionTable> table = std::make_unique<TransitionTable>();
};

void build(Built& b) {
  ASSERT_TRUE(b.grid.build(b.p, nullptr, 0));
  ASSERT_TRUE(b.table->layout(b.p, b.grid.nv, b.grid.dv));
  for (int i = 0; i < b.grid.nv; ++i) b.table->fill_row(b.p, i);
}

TEST(WindowReachability, RangesHoldEverySequenceInTheWindow) {
  std::mt19937 rng(20261216);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int empty = 0;
  int narrowed = 0;
  for (int trial = 0; trial < 24; ++trial) {
    Built b;
    b.p = testing::tiny_problem(rng, 6, true);
    build(b);
    ASSERT_EQ(b.grid.light_count, 1);
    const std::vector<Sequence> seqs = all_sequences(b.grid);
    ASSERT_FALSE(seqs.empty());
    const int point = b.grid.light_point[0];
    double t_lo = 1e300;
    double t_hi = -1e300;
    for (const Sequence& s : seqs) {
      t_lo = std::fmin(t_lo, s.t[static_cast<std::size_t>(point)]);
      t_hi = std::fmax(t_hi, s.t[static_cast<std::size_t>(point)]);
    }
    WindowReachability reach;
    // No window: the earliest arrival is the exact minimum, the latest at or above the maximum.
    const ReachResult free = reach.run(b.grid, *b.table, nullptr, 0);
    ASSERT_TRUE(free.feasible);
    EXPECT_DOUBLE_EQ(free.earliest[0], t_lo) << "trial " << trial;
    EXPECT_GE(free.latest[0], t_hi) << "trial " << trial;
    // A random window inside (and around) the range of arrivals.
    const double a = t_lo + (t_hi - t_lo) * (1.2 * unit(rng) - 0.1);
    const ArrivalWindow w{a, a + (t_hi - t_lo) * 0.3 * unit(rng)};
    const ReachResult r = reach.run(b.grid, *b.table, &w, 1);
    int inside = 0;
    for (const Sequence& s : seqs) {
      const double t = s.t[static_cast<std::size_t>(point)];
      if (!(t >= w.a && t < w.b)) continue;
      ++inside;
      ASSERT_TRUE(r.feasible) << "trial " << trial << ": a sequence meets the window";
      EXPECT_GE(t, r.earliest[0]) << "trial " << trial;
      EXPECT_LE(t, r.latest[0]) << "trial " << trial;
    }
    if (!r.feasible) ++empty;
    if (r.feasible && (r.earliest[0] > w.a || r.latest[0] < w.b)) ++narrowed;
  }
  // The test must exercise both outcomes: some windows hold no sequence, some get narrowed.
  EXPECT_GT(empty, 0);
  EXPECT_GT(narrowed, 0);
}

// Two lights 20 m apart whose windows leave 2 s between them: at ≤ 3 m/s no sequence makes it,
// and the combination is reported empty; one more second of window and it is not.
TEST(WindowReachability, WindowsTooCloseInTimeAreEmpty) {
  std::mt19937 rng(7);
  Built b;
  b.p = testing::tiny_problem(rng, 24, false);
  b.p.t_max_s = 200.0;
  (void)b.p.lights.resize(2);
  b.p.lights[0] = gw::model::SignalTiming{8.0, 50.0, 50.0, 0.0};
  b.p.lights[1] = gw::model::SignalTiming{28.0, 50.0, 50.0, 0.0};
  build(b);
  WindowReachability reach;
  const ReachResult free = reach.run(b.grid, *b.table, nullptr, 0);
  ASSERT_TRUE(free.feasible);
  // 20 m at the top speed of 3 m/s take at least 6.67 s.
  const double t1 = free.earliest[0] + 5.0;
  std::array<ArrivalWindow, 2> w{ArrivalWindow{t1, t1 + 1.0}, ArrivalWindow{t1, t1 + 3.0}};
  EXPECT_FALSE(reach.run(b.grid, *b.table, w.data(), 2).feasible);
  w[1].b = t1 + 9.0;
  const ReachResult r = reach.run(b.grid, *b.table, w.data(), 2);
  ASSERT_TRUE(r.feasible);
  EXPECT_GE(r.earliest[1], t1 + 20.0 / 3.0 - 1e-9);
}

}  // namespace
}  // namespace gw::fw
