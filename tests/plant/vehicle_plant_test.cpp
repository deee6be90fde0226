// Plant: exact ZOH step response, step-size independence, limits, energy two ways.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/model/energy_model.hpp"
#include "sim_host/plant/vehicle_plant.hpp"
#include "tests/support/paper_vehicles.hpp"

using namespace gw::sim;
using gw::model::RecuperationModel;

namespace {
VehiclePlant make(double dt, PlantState x0) {
  return VehiclePlant(gw::test::paper_light(), RecuperationModel::fiori2016, dt, 0.0, x0);
}
}  // namespace

TEST(VehiclePlant, StepResponseMatchesAnalyticSolution) {
  // From (s, v, a) = (0, 10, 0), u = 1 m/s² held for 2 s, τ = 0.1 s:
  //   a(t) = u(1 − e^{−t/τ})                       = 1 − e^{−20}            ≈ 1.0
  //   v(t) = v0 + u(t − τ(1 − e^{−t/τ}))           = 10 + 2 − 0.1(1 − e^{−20}) = 11.9
  //   s(t) = v0·t + u(t²/2 − τt + τ²(1 − e^{−t/τ})) = 20 + 2 − 0.2 + 0.01 = 21.81
  auto p = make(0.01, {0.0, 10.0, 0.0});
  for (int k = 0; k < 200; ++k) p.step(1.0);
  const double e = std::exp(-20.0);
  EXPECT_NEAR(p.state().a_mps2, 1.0 - e, 1e-9);
  EXPECT_NEAR(p.state().v_mps, 10.0 + 2.0 - 0.1 * (1.0 - e), 1e-9);
  EXPECT_NEAR(p.state().s_m, 20.0 + 2.0 - 0.2 + 0.01 * (1.0 - e), 1e-9);
  // Part way (t = 0.1 s = τ): a = 1 − e^{−1} = 0.632121.
  auto q = make(0.01, {0.0, 10.0, 0.0});
  for (int k = 0; k < 10; ++k) q.step(1.0);
  EXPECT_NEAR(q.state().a_mps2, 1.0 - std::exp(-1.0), 1e-9);
}

TEST(VehiclePlant, ResultIndependentOfStepSize) {
  // Exact ZOH: a piecewise-constant command gives the same state for any dt that divides
  // its hold intervals — here 1 ms vs 10 ms vs 50 ms over a 0.5 s-segmented profile.
  const double profile[] = {2.0, 2.0, 0.5, -1.0, 0.0, 1.5, -2.0, 0.0};
  PlantState out[3];
  const double dts[3] = {0.001, 0.01, 0.05};
  for (int d = 0; d < 3; ++d) {
    auto p = make(dts[d], {0.0, 5.0, 0.0});
    for (double u : profile)
      for (int k = 0; k < static_cast<int>(std::lround(0.5 / dts[d])); ++k) p.step(u);
    out[d] = p.state();
  }
  for (int d = 1; d < 3; ++d) {
    EXPECT_NEAR(out[d].s_m, out[0].s_m, 1e-9);
    EXPECT_NEAR(out[d].v_mps, out[0].v_mps, 1e-9);
    EXPECT_NEAR(out[d].a_mps2, out[0].a_mps2, 1e-9);
  }
}

TEST(VehiclePlant, CommandClampedAndNoReverse) {
  auto p = make(0.01, {0.0, 1.0, 0.0});
  for (int k = 0; k < 300; ++k) p.step(-50.0);  // far beyond a_min = −4
  EXPECT_DOUBLE_EQ(p.last_command(), -4.0);
  EXPECT_DOUBLE_EQ(p.state().v_mps, 0.0);       // stopped, never reversing
  EXPECT_GE(p.state().a_mps2, 0.0);
  const double s_stop = p.state().s_m;
  // 1 m/s braked with lag: stops within v0²/(2·a) + v0·τ ≈ 0.125 + 0.1 m of the start.
  EXPECT_GT(s_stop, 0.1);
  EXPECT_LT(s_stop, 0.3);
  for (int k = 0; k < 100; ++k) p.step(-1.0);
  EXPECT_DOUBLE_EQ(p.state().s_m, s_stop);
  auto q = make(0.01, {0.0, 10.0, 0.0});
  for (int k = 0; k < 500; ++k) q.step(99.0);
  EXPECT_LE(q.state().a_mps2, 4.0 + 1e-12);
}

// The energy of one trajectory computed two ways: the plant's per-step sum at 10 ms, and a
// much finer integration (0.1 ms) of the same command profile. Agreement < 0.5 %.
TEST(VehiclePlant, EnergyPerStepSumMatchesFineIntegration) {
  auto run = [](double dt) {
    VehiclePlant p(gw::test::paper_light(), RecuperationModel::fiori2016, dt, 0.0, {0.0, 0.0, 0.0});
    const auto hold = [&](double u, double seconds) {
      for (long k = 0; k < std::lround(seconds / dt); ++k) p.step(u);
    };
    hold(2.0, 6.0);   // launch to ~12 m/s
    hold(0.0, 30.0);  // cruise
    hold(-1.5, 4.0);  // regenerative braking
    hold(0.5, 8.0);
    return p.energy();
  };
  const auto coarse = run(0.01), fine = run(0.0001);
  EXPECT_GT(coarse.total_wh, 10.0);
  EXPECT_LT(std::abs(coarse.total_wh - fine.total_wh) / fine.total_wh, 0.005);
  EXPECT_LT(std::abs(coarse.recovered_wh - fine.recovered_wh) / fine.recovered_wh, 0.005);
}

// The DP's distance-based form of the same account: Σ over 1 m steps of E(v_k, a_k) with
// Δt = 2·ds/(v_k + v_{k+1}) (paper eq. 6), against a 1 mm integration of v(s).
TEST(VehiclePlant, DistanceStepEnergyMatchesFineIntegration) {
  const auto p = gw::test::paper_light();
  const gw::model::MotorMap map(p.motor);
  // v(s) = 5 + 8·sin²(π s / 400) m/s over 400 m: smooth speed-ups and slow-downs.
  auto v_of = [](double s) { return 5.0 + 8.0 * std::pow(std::sin(M_PI * s / 400.0), 2); };
  auto sum = [&](double ds) {
    gw::model::EnergyAccount acc;
    for (double s = 0.0; s < 400.0 - 1e-9; s += ds) {
      const double v0 = v_of(s), v1 = v_of(s + ds);
      const double a = (v1 * v1 - v0 * v0) / (2.0 * ds);  // from v_{k+1}² = v_k² + 2·a·ds
      const double dt = 2.0 * ds / (v0 + v1);
      acc.add(gw::model::step_energy(p, map, 0.5 * (v0 + v1), a, dt, 0.0, RecuperationModel::fiori2016));
    }
    return acc.total_wh;
  };
  const double coarse = sum(1.0), fine = sum(0.001);
  EXPECT_LT(std::abs(coarse - fine) / fine, 0.005);
}
