// Stability of the PID-CACC of paper eq. (11) (after Ploeg et al. 2011) for any gain set,
// headway h, driveline lag τ and V2V delay θ.
//
// Derivation of Γ(s) = a_i(s)/a_{i−1}(s) (homogeneous string, deviations from steady state,
// Laplace variable s, q = position):
//   plant (eq. 8):       q_i = G(s)·u_i,          G(s) = 1/(s²(τs + 1))
//   spacing error (eq. 9): e_i = q_{i−1} − H(s)·q_i,  H(s) = 1 + h·s   (r, L are constants)
//   controller (eq. 11): H(s)·u_i = K(s)·e_i + D(s)·u_{i−1},  K(s) = k_p + k_d·s + k_a·s²,
//                        D(s) = e^{−θs} (u_{i−1} arrives by V2V)
//   with u_{i−1} = G⁻¹·q_{i−1}:  H·(G⁻¹ + K)·q_i = (K + D·G⁻¹)·q_{i−1}
//   ⇒ Γ(s) = q_i/q_{i−1} = a_i/a_{i−1} = (D + G·K) / (H·(1 + G·K))              (Γ_paper)
// That is the formula, and it matches eq. (11) when ë is formed from undelayed
// accelerations. The firmware (cacc_controller.hpp) forms ë = a_{i−1} − a_i − h·ȧ_i with a_{i−1}
// taken from the SAME V2V beacon as u_{i−1}, so the k_a·s² part of K acting on q_{i−1} is
// delayed too (radar gives e and ė undelayed):
//   Γ(s) = (D·G⁻¹ + k_p + k_d·s + D·k_a·s²) / (H·(G⁻¹ + K))                   (Γ_impl, default)
// Both coincide for θ = 0 or k_a = 0. For θ = 0: Γ = 1/H(s), so |Γ(jω)| = 1/√(1 + h²ω²) ≤ 1
// for ANY stabilising gains — the reason eq. (11) carries the 1/h filter.
// Radar-only ACC fallback (u_{i−1} and a_{i−1} dropped): Γ_acc = (k_p + k_d·s)/(H·(G⁻¹ + K)).
// Γ(0) = 1 in all forms whenever k_p ≠ 0 (or k_p = 0, k_d ≠ 0), i.e. steady speed changes
// propagate unchanged.
//
// Internal stability: the characteristic polynomial is H(s)·(G⁻¹ + K)·(…) =
//   (1 + h·s)·(τs³ + (1 + k_a)·s² + k_d·s + k_p),
// the same in every mode. The V2V delay enters only the feed-forward from the predecessor,
// an exogenous input of the single follower, so it cannot move these poles; a Padé [n/n]
// approximation of e^{−θs} (order AnalysisGrid::pade_order) only ADDS its own, always
// stable, poles. The report lists both so that this is visible, not assumed.
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

enum class FeedForward {
  cacc,       // Γ_impl: u_{i−1} and a_{i−1} both by V2V (what the firmware does)
  cacc_paper, // Γ_paper: only u_{i−1} delayed (the issue's / Ploeg's form)
  acc,        // radar-only fallback
};

struct AnalysisGrid {
  // |Γ(jω)| on a log grid [omega_min, omega_max] with points_per_decade points, then refined
  // around the grid maximum with refine_points on the neighbouring interval. omega_min is
  // lowered automatically to 0.01 × the slowest pole's |s| when that is smaller (the hump of
  // |Γ| sits near that pole); 1e3 rad/s is two decades above the driveline (1/τ = 10 rad/s),
  // where |Γ| has long rolled off (~1/(hω)).
  double omega_min_radps = 1e-3;
  double omega_max_radps = 1e3;
  int points_per_decade = 200;
  int refine_points = 200;
  int pade_order = 3;             // Padé [n/n] of e^{−θs} for the pole listing
  double control_period_s = 0.01; // discrete-loop check (0: skip)
  FeedForward feedforward = FeedForward::cacc;
};

struct PoleInfo {
  std::complex<double> s;
  double damping = 1.0;           // ζ = −Re(s)/|s|
  double natural_freq_radps = 0;  // |s|
  double time_constant_s = 0;     // −1/Re(s) (inf for Re ≥ 0)
};

struct StabilityReport {
  CaccGains gains{};
  double headway_s = 0, lag_s = 0, delay_s = 0;
  FeedForward feedforward = FeedForward::cacc;
  // Internal stability of the continuous follower loop (states d, v, a, u).
  std::vector<PoleInfo> poles;      // sorted: slowest (largest real part) first
  std::vector<PoleInfo> pade_poles; // of the delay approximation (feed-forward path)
  std::vector<PoleInfo> augmented_poles;  // follower + Padé, from one state matrix
  bool internally_stable = false;
  PoleInfo dominant{};              // slowest pole
  double min_damping = 1.0;         // least damping ratio over all follower poles
  // Discrete loop at control_period_s (ZOH plant, the firmware's exact-ZOH controller).
  bool discrete_checked = false;
  std::vector<std::complex<double>> discrete_poles;
  double discrete_spectral_radius = 0;
  bool discrete_stable = false;
  double discrete_max_pole_mismatch = 0;  // max over poles of min |z − e^{sT}|
  // String stability.
  double omega_min_used_radps = 0;  // grid start actually used
  int points_per_decade = 0;
  double gamma_at_zero = 0;
  double gamma_peak = 0;
  double gamma_peak_omega_radps = 0;
  bool string_stable = false;       // ‖Γ‖∞ ≤ 1 (+1e-9 for rounding)
  std::vector<double> omega_radps, gamma_abs;  // the grid, for plotting
};

StabilityReport analyse_stability(const CaccGains& gains, double h, double tau, double delay_s,
                                  const AnalysisGrid& grid = {});

// Γ(jω) of the chosen form (see the derivation above).
std::complex<double> gamma_response(const CaccGains& gains, double h, double tau, double delay_s,
                                    double omega_radps, FeedForward ff = FeedForward::cacc);

// Continuous closed loop ẋ = A·x, x = (δd, δv, a, u), predecessor at constant speed.
Eigen::Matrix4d follower_closed_loop(const CaccGains& gains, double h, double tau);

// Discrete closed loop z_{k+1} = M·z_k, z = (δd, δv, a, u_{k−1}) at period T.
Eigen::Matrix4d follower_discrete_loop(const CaccGains& gains, double h, double tau, double T);

// Denominator coefficients (ascending powers of s) of the Padé [n/n] approximation of e^{−θs}.
std::vector<double> pade_denominator(double delay_s, int order);

// Roots of a polynomial given by ascending coefficients (companion-matrix eigenvalues).
std::vector<std::complex<double>> polynomial_roots(const std::vector<double>& ascending);

PoleInfo describe_pole(std::complex<double> s);

}  // namespace gw::sim
