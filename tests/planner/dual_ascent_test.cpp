// The dual ascent (firmware/planner/dual_ascent.hpp) driven pass by pass, as the planner
// drives it: its value never falls, it stays below the cost of every plan in the windows
// (weak duality), and it stops at stop_at or at its pass limit.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_ascent.hpp"
#include "firmware/planner/dual_bound.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/planner/generated_instances.hpp"

namespace gw::fw {
namespace {

struct Driven {
  std::vector<double> values;  // best value after each pass
  int passes = 0;
  bool reached = false;
};

// The windows of the plan's arrivals and an ascent from ν = 0 over them.
Driven drive(const DpPlanner& planner, const PlanResult& plan, double stop_at, int max_passes) {
  const RouteGrid& g = planner.grid();
  std::array<ArrivalWindow, kMaxLights> w{};
  for (int l = 0; l < g.light_count; ++l) {
    const gw::model::SignalTiming& s = g.light(l);
    const double t = plan.t_s[static_cast<unsigned>(g.light_point[static_cast<unsigned>(l)])];
    const double g0 = s.cycle_start(t);
    w[static_cast<unsigned>(l)] = ArrivalWindow{g0, g0 + s.green_s};
  }
  // The planner's own table and grid are private: a second planner object rebuilds them.
  auto table = std::make_unique<TransitionTable>();
  const PlanningProblem& p = *g.problem;
  EXPECT_TRUE(table->layout(p, g.nv, g.dv));
  for (int i = 0; i < g.nv; ++i) table->fill_row(p, i);
  auto pass = std::make_unique<PricedPass>();
  DualAscent ascent;
  DualMultipliers start{};
  start.fill(0.0);
  ascent.begin(g, w.data(), g.light_count, start, stop_at, max_passes);
  Driven d;
  do {
    pass->begin(g, *table, ascent.prices(), nullptr);
    for (int k = 0; k < g.steps; ++k) pass->stage(k);
    ++d.passes;
    const bool more = ascent.update(pass->finish());
    d.values.push_back(ascent.best_value());
    if (!more) break;
  } while (true);
  d.reached = ascent.reached_stop();
  EXPECT_EQ(d.passes, ascent.passes());
  return d;
}

class DualAscentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    all_ = testing::generated_instances(gw::sim::load_scenario("paper-I"), gw::sim::load_scenario("paper-II"));
    planner_ = std::make_unique<DpPlanner>();
  }
  std::vector<testing::GeneratedInstance> all_;
  std::unique_ptr<DpPlanner> planner_;
};

TEST_F(DualAscentTest, ClimbsAndStaysBelowThePlanInItsWindows) {
  for (const std::size_t i : {std::size_t{22}, std::size_t{35}}) {
    const PlanResult& r = planner_->solve(all_[i].problem);
    ASSERT_EQ(r.status, PlanStatus::optimal) << all_[i].name;
    const Driven d = drive(*planner_, r, 1e300, 400);
    ASSERT_FALSE(d.values.empty());
    for (std::size_t k = 1; k < d.values.size(); ++k) EXPECT_GE(d.values[k], d.values[k - 1]) << all_[i].name;
    // The plan reaches each light in these windows, so weak duality puts L below its cost.
    EXPECT_LE(d.values.back(), r.cost.total + 1e-9 * (1.0 + r.cost.total)) << all_[i].name;
    EXPECT_GT(d.values.back(), d.values.front()) << all_[i].name;
    EXPECT_FALSE(d.reached);
  }
}

TEST_F(DualAscentTest, StopsAtItsTargetAndAtItsPassLimit) {
  const PlanResult& r = planner_->solve(all_[35].problem);
  ASSERT_EQ(r.status, PlanStatus::optimal);
  const Driven limited = drive(*planner_, r, 1e300, 5);
  EXPECT_EQ(limited.passes, 5);
  // A target below the first value: one pass, and reached.
  const Driven first = drive(*planner_, r, -1e300, 400);
  EXPECT_EQ(first.passes, 1);
  EXPECT_TRUE(first.reached);
}

}  // namespace
}  // namespace gw::fw
