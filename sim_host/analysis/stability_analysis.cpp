// Internal and string stability of the PID-CACC; derivations in stability_analysis.hpp.
#include "sim_host/analysis/stability_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace gw::sim {
namespace {

using Complex = std::complex<double>;

// Row F of the measured part of the controller input w' (cacc_controller.hpp) acting on the
// follower state (δd, δv, a), predecessor at constant speed: e = δd − h·δv, ė = −δv − h·a,
// ë without its −h·u/τ part = −a + h·a/τ.
Eigen::RowVector3d measured_feedback(const CaccGains& k, double h, double tau) {
  return {k.kp, -k.kp * h - k.kd, -k.kd * h + k.ka * (h / tau - 1.0)};
}

void check_inputs(double h, double tau) {
  if (!(h > 0.0) || !(tau > 0.0)) throw std::invalid_argument("stability: h and tau must be > 0");
}

}  // namespace

PoleInfo describe_pole(Complex s) {
  PoleInfo p{};
  p.s = s;
  p.natural_freq_radps = std::abs(s);
  p.damping = p.natural_freq_radps > 0.0 ? -s.real() / p.natural_freq_radps : 1.0;
  p.time_constant_s = s.real() < 0.0 ? -1.0 / s.real() : std::numeric_limits<double>::infinity();
  return p;
}

std::vector<Complex> polynomial_roots(const std::vector<double>& ascending) {
  std::vector<double> c = ascending;
  while (!c.empty() && c.back() == 0.0) c.pop_back();
  if (c.size() < 2) return {};
  const int n = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) companion(i, n - 1) = -c[static_cast<std::size_t>(i)] / c.back();
  const Eigen::VectorXcd ev = companion.eigenvalues();
  return {ev.data(), ev.data() + ev.size()};
}

std::vector<double> pade_denominator(double delay_s, int order) {
  // Padé [n/n] of e^{−θs}: Q(s) = Σ_k c_k·(θs)^k, c_k = (2n−k)!·n! / ((2n)!·k!·(n−k)!);
  // the numerator is Q(−s). c_k computed by the ratio c_{k+1}/c_k = (n−k)/((2n−k)(k+1)).
  std::vector<double> q(static_cast<std::size_t>(order) + 1, 0.0);
  double ck = 1.0;
  double theta_pow = 1.0;
  for (int k = 0; k <= order; ++k) {
    q[static_cast<std::size_t>(k)] = ck * theta_pow;
    ck *= static_cast<double>(order - k) / (static_cast<double>(2 * order - k) * (k + 1.0));
    theta_pow *= delay_s;
  }
  return q;
}

Eigen::Matrix4d follower_closed_loop(const CaccGains& k, double h, double tau) {
  check_inputs(h, tau);
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a(0, 1) = -1.0;               // δḋ = v_{i−1} − v_i = −δv
  a(1, 2) = 1.0;                // v̇ = a
  a(2, 2) = -1.0 / tau;         // ȧ = (u − a)/τ      (eq. 8)
  a(2, 3) = 1.0 / tau;
  a.block<1, 3>(3, 0) = measured_feedback(k, h, tau) / h;   // eq. (11)
  a(3, 3) = -(1.0 + k.ka * h / tau) / h;
  return a;
}

Eigen::Matrix4d follower_discrete_loop(const CaccGains& k, double h, double tau, double T) {
  check_inputs(h, tau);
  // Plant (δd, δv, a) with ZOH input u: exact discretisation via the augmented exponential.
  Eigen::Matrix4d aug = Eigen::Matrix4d::Zero();
  aug(0, 1) = -1.0;
  aug(1, 2) = 1.0;
  aug(2, 2) = -1.0 / tau;
  aug(2, 3) = 1.0 / tau;
  const Eigen::Matrix4d e = (aug * T).exp();
  const Eigen::Matrix3d ad = e.topLeftCorner<3, 3>();
  const Eigen::Vector3d bd = e.topRightCorner<3, 1>();
  // Controller exactly as the firmware: u_k = α·u_{k−1} + β·F·x_k, commanded over [kT,(k+1)T).
  const double lambda = (1.0 + k.ka * h / tau) / h;
  const double alpha = std::exp(-lambda * T);
  const double beta = (1.0 - alpha) / (lambda * h);
  const Eigen::RowVector3d f = measured_feedback(k, h, tau);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = ad + bd * beta * f;
  m.topRightCorner<3, 1>() = bd * alpha;
  m.bottomLeftCorner<1, 3>() = beta * f;
  m(3, 3) = alpha;
  return m;
}

Complex gamma_response(const CaccGains& k, double h, double tau, double delay_s, double omega,
                       FeedForward ff) {
  const double w = omega == 0.0 ? 1e-9 : omega;  // Γ(0) as a limit (0/0 at s = 0 exactly)
  const Complex s(0.0, w);
  const Complex g_inv = s * s * (tau * s + 1.0);           // G⁻¹ = s²(τs + 1)
  const Complex kpd = k.kp + k.kd * s;
  const Complex ka_s2 = k.ka * s * s;
  const Complex d = std::exp(Complex(0.0, -w * delay_s));  // e^{−jωθ}, exact
  const Complex hs = 1.0 + h * s;
  Complex num;
  switch (ff) {
    case FeedForward::cacc: num = d * g_inv + kpd + d * ka_s2; break;
    case FeedForward::cacc_paper: num = d * g_inv + kpd + ka_s2; break;
    case FeedForward::acc: num = kpd; break;
  }
  return num / (hs * (g_inv + kpd + ka_s2));
}

StabilityReport analyse_stability(const CaccGains& gains, double h, double tau, double delay_s,
                                  const AnalysisGrid& grid) {
  check_inputs(h, tau);
  StabilityReport r{};
  r.gains = gains;
  r.headway_s = h;
  r.lag_s = tau;
  r.delay_s = delay_s;
  r.feedforward = grid.feedforward;

  // (a) Internal stability.
  const Eigen::Matrix4d a = follower_closed_loop(gains, h, tau);
  const Eigen::Vector4cd ev = a.eigenvalues();
  auto slowest_first = [](const PoleInfo& x, const PoleInfo& y) { return x.s.real() > y.s.real(); };
  for (int i = 0; i < 4; ++i) r.poles.push_back(describe_pole(ev(i)));
  std::sort(r.poles.begin(), r.poles.end(), slowest_first);
  r.internally_stable = std::all_of(r.poles.begin(), r.poles.end(),
                                    [](const PoleInfo& p) { return p.s.real() < 0.0; });
  r.dominant = r.poles.front();
  for (const PoleInfo& p : r.poles) r.min_damping = std::min(r.min_damping, p.damping);

  // Delay by Padé: the approximation's poles, and the follower augmented with it (the
  // feed-forward channel u_{i−1} → u̇/h), to show the union structure numerically.
  if (delay_s > 0.0 && grid.pade_order > 0) {
    const std::vector<double> q = pade_denominator(delay_s, grid.pade_order);
    for (const Complex& p : polynomial_roots(q)) r.pade_poles.push_back(describe_pole(p));
    std::sort(r.pade_poles.begin(), r.pade_poles.end(), slowest_first);
    const int n = grid.pade_order;
    Eigen::MatrixXd big = Eigen::MatrixXd::Zero(4 + n, 4 + n);
    big.topLeftCorner<4, 4>() = a;
    const double qn = q.back();
    for (int i = 0; i + 1 < n; ++i) big(4 + i, 4 + i + 1) = 1.0;  // controllable canonical
    for (int j = 0; j < n; ++j) big(4 + n - 1, 4 + j) = -q[static_cast<std::size_t>(j)] / qn;
    // Output of the Padé filter (numerator Q(−s)) drives u̇ by 1/h: strictly proper part.
    const double feedthrough = (n % 2 == 0 ? 1.0 : -1.0);  // p_n/q_n = (−1)^n
    for (int j = 0; j < n; ++j) {
      const double pj = ((j % 2 == 0) ? 1.0 : -1.0) * q[static_cast<std::size_t>(j)];
      big(3, 4 + j) = (pj - feedthrough * q[static_cast<std::size_t>(j)]) / qn / h;
    }
    const Eigen::VectorXcd evb = big.eigenvalues();
    for (int i = 0; i < evb.size(); ++i) r.augmented_poles.push_back(describe_pole(evb(i)));
    std::sort(r.augmented_poles.begin(), r.augmented_poles.end(), slowest_first);
  }

  // Discrete loop at the control period.
  if (grid.control_period_s > 0.0) {
    const double T = grid.control_period_s;
    const Eigen::Vector4cd zd = follower_discrete_loop(gains, h, tau, T).eigenvalues();
    r.discrete_checked = true;
    for (int i = 0; i < 4; ++i) {
      r.discrete_poles.push_back(zd(i));
      r.discrete_spectral_radius = std::max(r.discrete_spectral_radius, std::abs(zd(i)));
    }
    r.discrete_stable = r.discrete_spectral_radius < 1.0;
    for (const PoleInfo& p : r.poles) {
      const Complex target = std::exp(p.s * T);
      double best = std::numeric_limits<double>::infinity();
      for (const Complex& z : r.discrete_poles) best = std::min(best, std::abs(z - target));
      r.discrete_max_pole_mismatch = std::max(r.discrete_max_pole_mismatch, best);
    }
  }

  // (b) String stability on the log grid, then refined around the maximum. The grid starts at
  // least two decades below the slowest pole: a low-frequency hump of |Γ| sits near it (the
  // paper's gains put that pole at −k_p/k_d = −1e-4 /s, far below a fixed 1e-3 rad/s).
  double omega_min = grid.omega_min_radps;
  for (const PoleInfo& p : r.poles) {
    if (p.natural_freq_radps > 0.0) omega_min = std::min(omega_min, 0.01 * p.natural_freq_radps);
  }
  r.omega_min_used_radps = omega_min;
  r.points_per_decade = grid.points_per_decade;
  const double decades = std::log10(grid.omega_max_radps / omega_min);
  const int n = std::max(2, static_cast<int>(std::ceil(decades * grid.points_per_decade)) + 1);
  r.omega_radps.reserve(static_cast<std::size_t>(n));
  r.gamma_abs.reserve(static_cast<std::size_t>(n));
  std::size_t imax = 0;
  for (int i = 0; i < n; ++i) {
    const double w = omega_min * std::pow(10.0, decades * i / (n - 1));
    const double mag = std::abs(gamma_response(gains, h, tau, delay_s, w, grid.feedforward));
    r.omega_radps.push_back(w);
    r.gamma_abs.push_back(mag);
    if (mag > r.gamma_abs[imax]) imax = r.gamma_abs.size() - 1;
  }
  r.gamma_peak = r.gamma_abs[imax];
  r.gamma_peak_omega_radps = r.omega_radps[imax];
  const double lo = r.omega_radps[imax == 0 ? 0 : imax - 1];
  const double hi = r.omega_radps[std::min(imax + 1, r.omega_radps.size() - 1)];
  for (int i = 0; i <= grid.refine_points; ++i) {
    const double w = lo + (hi - lo) * i / std::max(grid.refine_points, 1);
    const double mag = std::abs(gamma_response(gains, h, tau, delay_s, w, grid.feedforward));
    if (mag > r.gamma_peak) {
      r.gamma_peak = mag;
      r.gamma_peak_omega_radps = w;
    }
  }
  r.gamma_at_zero = std::abs(gamma_response(gains, h, tau, delay_s, 0.0, grid.feedforward));
  r.string_stable = r.gamma_peak <= 1.0 + 1e-9;
  return r;
}

}  // namespace gw::sim
