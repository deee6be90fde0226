// The 10 ms discrete CACC (firmware) against the continuous law of paper eq. (11) on the same
// plant (eq. 8): the leader accelerates from 10 to 15 m/s (u = 2 m/s² for 2.5 s, from t = 1 s),
// the follower starts in equilibrium (gap r + h·v = 9 m, e = 0).
//  - Reference: the continuous closed loop, states (d, v0, a0, v1, a1, u1), RK4 at 0.1 ms, with
//    u_{i−1} and a_{i−1} continuous (no V2V delay).
//  - Under test: CaccController at T = 10 ms (beacon every period, age 0), plant RK4 at 1 ms
//    with the command held between ticks.
// Expected reference: with u_{i−1} undelayed the continuous spacing error is identically 0
// (e = q_{i−1}·(1 − D)/(1 + G·K) with D = 1, see sim_host/analysis/stability_analysis.hpp),
// which the reference reproduces to 1e-12 m, and a1 peaks at 1.93 m/s² (2 m/s² through two lags).
// Tolerances: the deviations come from the 10 ms sampling of the inputs and the ZOH of the
// command, and scale with T. Measured (printed): tuned gains 5.2 mm in e and 0.010 m/s² in
// a1; paper gains 0.9 mm and 0.0044 m/s². Bounds: 1 cm in e and 0.02 m/s² (≈1 % of the peak
// acceleration) in a1, about 2× the worst measured value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware/control/cacc_controller.hpp"
#include "tests/control/lag_plant.hpp"

namespace {

using gw::fw::CaccController;
using gw::fw::CaccGainSet;
using gw::fw::CaccInputs;
using gw::fw::CaccParams;

constexpr double kT = 0.01;
constexpr double kTau = 0.1;
constexpr double kH = 0.7;
constexpr double kR = 2.0;
constexpr double kV0 = 10.0;
constexpr double kDuration = 20.0;
constexpr double kTolE = 0.01;  // [m]
constexpr double kTolA = 0.02;  // [m/s²]

double leader_command(double t) { return (t >= 1.0 - 1e-12 && t < 3.5 - 1e-12) ? 2.0 : 0.0; }

struct Trace {
  std::vector<double> e, a1;
};

// Continuous closed loop, eq. (8) for both vehicles and eq. (11) for the follower.
Trace continuous_reference(const CaccGainSet& k) {
  constexpr double dt = 1e-4;
  constexpr int per_tick = 100;
  using State = std::array<double, 6>;  // d, v0, a0, v1, a1, u1
  State y{kR + kH * kV0, kV0, 0.0, kV0, 0.0, 0.0};
  auto f = [&](const State& x, double u0) {
    const double e = x[0] - kR - kH * x[3];
    const double e_dot = x[1] - x[3] - kH * x[4];
    const double a1_dot = (x[5] - x[4]) / kTau;
    const double e_ddot = x[2] - x[4] - kH * a1_dot;
    const double u_dot = (-x[5] + k.kp * e + k.kd * e_dot + k.ka * e_ddot + u0) / kH;
    return State{x[1] - x[3], x[2], (u0 - x[2]) / kTau, x[4], a1_dot, u_dot};
  };
  Trace tr;
  const int n = static_cast<int>(std::lround(kDuration / dt));
  for (int i = 0; i <= n; ++i) {
    if (i % per_tick == 0) {
      tr.e.push_back(y[0] - kR - kH * y[3]);
      tr.a1.push_back(y[4]);
    }
    const double u0 = leader_command(i * dt);
    auto add = [](const State& a, const State& b, double s) {
      State r{};
      for (std::size_t j = 0; j < a.size(); ++j) r[j] = a[j] + s * b[j];
      return r;
    };
    const State k1 = f(y, u0);
    const State k2 = f(add(y, k1, dt / 2), u0);
    const State k3 = f(add(y, k2, dt / 2), u0);
    const State k4 = f(add(y, k3, dt), u0);
    for (std::size_t j = 0; j < y.size(); ++j)
      y[j] += dt / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return tr;
}

Trace discrete_run(const CaccGainSet& k) {
  CaccParams p{};
  p.gains = k;
  p.headway_s = kH;
  p.standstill_m = kR;
  p.driveline_lag_s = kTau;
  p.predecessor_lag_s = kTau;
  p.period_s = kT;
  CaccController ctl(p);
  ctl.reset_engaged(0.0);
  gw::test::LagPlant lead{kR + kH * kV0, kV0, 0.0, kTau};  // s = gap offset, follower at 0
  gw::test::LagPlant foll{0.0, kV0, 0.0, kTau};
  Trace tr;
  const int ticks = static_cast<int>(std::lround(kDuration / kT));
  for (int i = 0; i <= ticks; ++i) {
    const double t = i * kT;
    CaccInputs in{};
    in.gap_m = lead.s - foll.s;
    in.gap_rate_mps = lead.v - foll.v;
    in.speed_mps = foll.v;
    in.accel_mps2 = foll.a;
    in.beacon_received = true;
    in.beacon_age_s = 0.0;
    in.pred_command_mps2 = leader_command(t);
    in.pred_accel_mps2 = lead.a;
    tr.e.push_back(in.gap_m - kR - kH * foll.v);
    tr.a1.push_back(foll.a);
    const double u = ctl.step(in).command_mps2;
    for (int j = 0; j < 10; ++j) {
      lead.step(leader_command(t + j * 1e-3), 1e-3);
      foll.step(u, 1e-3);
    }
  }
  return tr;
}

struct Deviation {
  double e = 0, a = 0, e_peak = 0, a_peak = 0;
};

Deviation compare(const CaccGainSet& k) {
  const Trace ref = continuous_reference(k);
  const Trace dis = discrete_run(k);
  Deviation d;
  const std::size_t n = std::min(ref.e.size(), dis.e.size());
  for (std::size_t i = 0; i < n; ++i) {
    d.e = std::max(d.e, std::abs(ref.e[i] - dis.e[i]));
    d.a = std::max(d.a, std::abs(ref.a1[i] - dis.a1[i]));
    d.e_peak = std::max(d.e_peak, std::abs(ref.e[i]));
    d.a_peak = std::max(d.a_peak, std::abs(ref.a1[i]));
  }
  std::printf("K=[%g %g %g]: max|de| = %.3e m (peak |e| %.3e m), max|da| = %.3e m/s^2 "
              "(peak |a| %.3f)\n", k.kp, k.kd, k.ka, d.e, d.e_peak, d.a, d.a_peak);
  return d;
}

TEST(CaccDiscreteVsContinuous, TunedGainsLeaderSpeedStep) {
  const Deviation d = compare(gw::fw::kTunedGains);
  // Physics sanity: the follower must accelerate like the leader (peak close to 2 m/s²) and
  // the continuous spacing error must vanish (perfect feed-forward, θ = 0).
  EXPECT_LT(d.e_peak, 1e-9);
  EXPECT_GT(d.a_peak, 1.8);
  EXPECT_LT(d.a_peak, 2.2);
  EXPECT_LT(d.e, kTolE);
  EXPECT_LT(d.a, kTolA);
}

TEST(CaccDiscreteVsContinuous, PaperGainsLeaderSpeedStep) {
  const Deviation d = compare(gw::fw::kPaperGains);
  EXPECT_GT(d.a_peak, 1.8);
  EXPECT_LT(d.a_peak, 2.2);
  EXPECT_LT(d.e, kTolE);
  EXPECT_LT(d.a, kTolA);
}

}  // namespace
