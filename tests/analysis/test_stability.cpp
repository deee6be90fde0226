// Stability analysis against hand-checked answers (derivations in stability_analysis.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include "firmware/control/cacc_params.hpp"
#include "sim_host/analysis/stability_report.hpp"

namespace {

using gw::sim::AnalysisGrid;
using gw::sim::analyse_stability;
using gw::sim::CaccGains;
using gw::sim::FeedForward;
using gw::sim::gamma_response;

CaccGains to_sim(const gw::fw::CaccGainSet& g) { return {g.kp, g.kd, g.ka}; }

bool has_pole(const gw::sim::StabilityReport& r, std::complex<double> s, double tol) {
  return std::any_of(r.poles.begin(), r.poles.end(),
                     [&](const gw::sim::PoleInfo& p) { return std::abs(p.s - s) < tol; });
}

TEST(StabilityPoles, HandFactoredPolynomial) {
  // Characteristic polynomial (1 + h·s)·(τs³ + (1 + k_a)s² + k_d·s + k_p). With τ = 0.1,
  // K = [3 3.1 0]: 0.1·(s³ + 10s² + 31s + 30) = 0.1·(s + 2)(s + 3)(s + 5); h = 0.7 adds −1/0.7.
  const auto r = analyse_stability({3.0, 3.1, 0.0}, 0.7, 0.1, 0.0);
  ASSERT_EQ(r.poles.size(), 4u);
  EXPECT_TRUE(has_pole(r, -2.0, 1e-9));
  EXPECT_TRUE(has_pole(r, -3.0, 1e-9));
  EXPECT_TRUE(has_pole(r, -5.0, 1e-9));
  EXPECT_TRUE(has_pole(r, -1.0 / 0.7, 1e-9));
  EXPECT_TRUE(r.internally_stable);
  EXPECT_NEAR(r.dominant.s.real(), -1.0 / 0.7, 1e-9);  // slowest first
  EXPECT_NEAR(r.dominant.time_constant_s, 0.7, 1e-9);
}

TEST(StabilityPoles, ProportionalOnlyIsUnstable) {
  // k_d = k_a = 0: τs³ + s² + k_p has no s¹ term, so Routh–Hurwitz fails for any k_p > 0.
  const auto r = analyse_stability({0.5, 0.0, 0.0}, 0.7, 0.1, 0.0);
  EXPECT_FALSE(r.internally_stable);
  EXPECT_GT(r.dominant.s.real(), 0.0);
}

TEST(StabilityPoles, PaperGainsAreStableButTheSpacingPoleIsExtremelySlow) {
  // 0.1s³ + 2s² + 10s + 0.001 ≈ 0.1·(s + 10)²·(s + 1e-4): spacing error decays with
  // k_d/k_p = 1e4 s — the paper preset in effect does not correct a gap error.
  const auto r = analyse_stability(to_sim(gw::fw::kPaperGains), 0.7, 0.1, 0.1);
  EXPECT_TRUE(r.internally_stable);
  EXPECT_NEAR(r.dominant.s.real(), -1e-4, 1e-6);
  EXPECT_GT(r.dominant.time_constant_s, 9000.0);
  EXPECT_TRUE(has_pole(r, -10.0, 0.05));  // near-double pole at −10 (−9.968, −10.032)
  EXPECT_NEAR(r.min_damping, 1.0, 1e-9);  // all real
}

TEST(StabilityPoles, TunedPresetIsFastAndWellDamped) {
  // 0.1s³ + s² + 1.5s + 0.6 has the root s = −1 (−0.1 + 1 − 1.5 + 0.6 = 0).
  const auto r = analyse_stability(to_sim(gw::fw::kTunedGains), 0.7, 0.1, 0.1);
  EXPECT_TRUE(r.internally_stable);
  EXPECT_TRUE(has_pole(r, -1.0, 1e-9));
  EXPECT_GE(r.min_damping, 0.7);
  EXPECT_LT(r.dominant.time_constant_s, 1.5);
  for (double theta : {0.0, 0.02, 0.1}) {
    EXPECT_TRUE(analyse_stability(to_sim(gw::fw::kTunedGains), 0.7, 0.1, theta).string_stable)
        << theta;
  }
}

TEST(StabilityPoles, DelayOnlyAddsPadePoles) {
  // Padé [1/1]: Q(s) = 1 + θs/2 → pole −2/θ = −20 for θ = 0.1. The follower poles do not move.
  AnalysisGrid g{};
  g.pade_order = 1;
  const auto r = analyse_stability(to_sim(gw::fw::kTunedGains), 0.7, 0.1, 0.1, g);
  ASSERT_EQ(r.pade_poles.size(), 1u);
  EXPECT_NEAR(r.pade_poles[0].s.real(), -20.0, 1e-9);
  // Padé [3/3] denominator 1 + θs/2 + θ²s²/10 + θ³s³/120 (standard table).
  const auto q = gw::sim::pade_denominator(0.1, 3);
  EXPECT_NEAR(q[1], 0.05, 1e-15);
  EXPECT_NEAR(q[2], 0.001, 1e-15);
  EXPECT_NEAR(q[3], 0.001 / 120.0, 1e-15);
  const auto r3 = analyse_stability(to_sim(gw::fw::kTunedGains), 0.7, 0.1, 0.1);
  ASSERT_EQ(r3.augmented_poles.size(), 7u);
  for (const auto& p : r3.poles) {
    EXPECT_TRUE(std::any_of(r3.augmented_poles.begin(), r3.augmented_poles.end(),
                            [&](const auto& a) { return std::abs(a.s - p.s) < 1e-6; }));
  }
}

TEST(StabilityPoles, DiscreteLoopMatchesContinuousPoles) {
  // At T = 10 ms every discrete pole must sit at e^{sT} of a continuous one (to O(T²)).
  for (const auto& g : {gw::fw::kPaperGains, gw::fw::kTunedGains, gw::fw::kPloeg2011Gains}) {
    const auto r = analyse_stability(to_sim(g), 0.7, 0.1, 0.0);
    ASSERT_TRUE(r.discrete_checked);
    EXPECT_TRUE(r.discrete_stable);
    EXPECT_LT(r.discrete_max_pole_mismatch, 1e-4);
  }
}

TEST(StringStability, GammaAtZeroIsOne) {
  for (auto ff : {FeedForward::cacc, FeedForward::cacc_paper, FeedForward::acc}) {
    EXPECT_NEAR(std::abs(gamma_response(to_sim(gw::fw::kPaperGains), 0.7, 0.1, 0.1, 0.0, ff)),
                1.0, 1e-9);
  }
}

TEST(StringStability, NoDelayGivesFirstOrderRollOff) {
  // θ = 0 ⇒ Γ = 1/(1 + h·s): |Γ(j·1)| = 1/√(1 + 0.49) = 0.8192319.
  for (const auto& g : {gw::fw::kPaperGains, gw::fw::kTunedGains}) {
    EXPECT_NEAR(std::abs(gamma_response(to_sim(g), 0.7, 0.1, 0.0, 1.0)), 0.8192319205, 1e-9);
  }
}

TEST(StringStability, PloegGainsStableAtPointSevenUnstableAtPointTwo) {
  // Ploeg et al. 2011 (k_p = 0.2, k_d = 0.7): string stable at h = 0.7 s even with θ = 0.15;
  // at h = 0.2 s with θ = 0.1 the delayed feed-forward amplifies: independently computed
  // (numpy, 2e5-point grid) ‖Γ‖∞ = 1.047745 at ω = 0.859 rad/s.
  const CaccGains ploeg = to_sim(gw::fw::kPloeg2011Gains);
  const auto ok = analyse_stability(ploeg, 0.7, 0.1, 0.15);
  EXPECT_TRUE(ok.string_stable);
  EXPECT_LE(ok.gamma_peak, 1.0 + 1e-9);  // the sup is approached as ω → 0 (Γ(0) = 1)
  const auto bad = analyse_stability(ploeg, 0.2, 0.1, 0.1);
  EXPECT_FALSE(bad.string_stable);
  EXPECT_NEAR(bad.gamma_peak, 1.047745, 2e-5);
  EXPECT_NEAR(bad.gamma_peak_omega_radps, 0.859, 0.01);
}

TEST(StringStability, ImplementationFormDiffersFromPaperFormOnlyWithDelayAndKa) {
  // Paper gains, h = 0.2, θ = 0.15: delaying a_{i−1} as well (firmware) gives ‖Γ‖∞ ≈ 1.034 at
  // ≈ 2.93 rad/s (numpy), while the form (only u_{i−1} delayed) stays at 1.
  const CaccGains paper = to_sim(gw::fw::kPaperGains);
  const auto impl = analyse_stability(paper, 0.2, 0.1, 0.15);
  AnalysisGrid g{};
  g.feedforward = FeedForward::cacc_paper;
  const auto form = analyse_stability(paper, 0.2, 0.1, 0.15, g);
  EXPECT_NEAR(impl.gamma_peak, 1.034177, 1e-4);
  EXPECT_NEAR(impl.gamma_peak_omega_radps, 2.93, 0.05);
  EXPECT_TRUE(form.string_stable);
  EXPECT_NEAR(std::abs(gamma_response(paper, 0.7, 0.1, 0.0, 2.0, FeedForward::cacc)),
              std::abs(gamma_response(paper, 0.7, 0.1, 0.0, 2.0, FeedForward::cacc_paper)),
              1e-12);
}

TEST(StringStability, AccFallbackNeedsALargerHeadway) {
  // Radar-only ACC, tuned gains: string unstable at 1.4 s, stable from ≈1.85 s (numpy scan).
  AnalysisGrid g{};
  g.feedforward = FeedForward::acc;
  EXPECT_FALSE(analyse_stability(to_sim(gw::fw::kTunedGains), 1.4, 0.1, 0.0, g).string_stable);
  EXPECT_TRUE(analyse_stability(to_sim(gw::fw::kTunedGains), 1.9, 0.1, 0.0, g).string_stable);
}

TEST(StabilityCommand, ReturnCodesTableAndCsv) {
  std::ostringstream out;
  EXPECT_EQ(gw::sim::run_stability_command(to_sim(gw::fw::kTunedGains), 0.7, 0.1, 0.1, "", out), 0);
  EXPECT_NE(out.str().find("STRING STABLE"), std::string::npos);
  std::ostringstream bad;
  EXPECT_EQ(gw::sim::run_stability_command(to_sim(gw::fw::kPloeg2011Gains), 0.2, 0.1, 0.1, "", bad), 1);
  std::ostringstream err;
  EXPECT_EQ(gw::sim::run_stability_command(to_sim(gw::fw::kTunedGains), -1.0, 0.1, 0.1, "", err), 2);
  // CSV: header + one row per grid point.
  const auto r = analyse_stability(to_sim(gw::fw::kTunedGains), 0.7, 0.1, 0.0);
  std::ostringstream csv;
  gw::sim::write_gamma_csv({r}, {"tuned"}, csv);
  const std::string text = csv.str();
  EXPECT_EQ(text.rfind("label,kp,kd,ka,h_s,tau_s,delay_s,mode,omega_radps,gamma_abs\n", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
            r.omega_radps.size() + 1);
}

}  // namespace
