// Table, CSV and command front end of the stability analysis.
#include "sim_host/analysis/stability_report.hpp"

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>

namespace gw::sim {
namespace {

std::string pole_text(std::complex<double> s) {
  return fmt::format("{:+.4e} {:+.4e}j", s.real(), s.imag());
}

std::string case_label(const StabilityReport& r) {
  return fmt::format("K=[{:g} {:g} {:g}] h={:g} tau={:g} theta={:g} {}", r.gains.kp, r.gains.kd,
                     r.gains.ka, r.headway_s, r.lag_s, r.delay_s, to_string(r.feedforward));
}

}  // namespace

const char* to_string(FeedForward ff) {
  switch (ff) {
    case FeedForward::cacc: return "cacc";
    case FeedForward::cacc_paper: return "cacc_paper";
    case FeedForward::acc: return "acc";
  }
  return "?";
}

void print_stability_table(const StabilityReport& r, std::ostream& out) {
  fmt::print(out, "PID-CACC stability: {}\n", case_label(r));
  fmt::print(out, "  internal stability (continuous follower loop, states d, v, a, u):\n");
  fmt::print(out, "    {:<30} {:>7} {:>14} {:>14}\n", "pole s [1/s]", "zeta", "omega_n[rad/s]",
             "time const[s]");
  for (const PoleInfo& p : r.poles) {
    fmt::print(out, "    {:<30} {:>7.3f} {:>14.4g} {:>14.4g}\n", pole_text(p.s), p.damping,
               p.natural_freq_radps, p.time_constant_s);
  }
  fmt::print(out, "    -> {}; dominant pole {} (zeta {:.3f}, time constant {:.4g} s); "
                  "least damping {:.3f}\n",
             r.internally_stable ? "STABLE" : "UNSTABLE", pole_text(r.dominant.s),
             r.dominant.damping, r.dominant.time_constant_s, r.min_damping);
  if (!r.pade_poles.empty()) {
    fmt::print(out, "    V2V delay, Pade [{0}/{0}] poles (feed-forward path only):", r.pade_poles.size());
    for (const PoleInfo& p : r.pade_poles) fmt::print(out, " {}", pole_text(p.s));
    fmt::print(out, "\n    follower + Pade state matrix: {} poles, the union of the two sets\n",
               r.augmented_poles.size());
  }
  if (r.discrete_checked) {
    fmt::print(out, "  discrete loop (ZOH, firmware update): spectral radius {:.6f} -> {}; "
                    "max |z - e^(sT)| = {:.3g}\n",
               r.discrete_spectral_radius, r.discrete_stable ? "STABLE" : "UNSTABLE",
               r.discrete_max_pole_mismatch);
  }
  fmt::print(out, "  string stability: |Gamma(j0)| = {:.6f}, ||Gamma||inf = {:.6f} at "
                  "omega = {:.4g} rad/s -> {}\n"
                  "    (log grid {:.3g}..{:.3g} rad/s, {} pts/decade, refined around the peak)\n",
             r.gamma_at_zero, r.gamma_peak, r.gamma_peak_omega_radps,
             r.string_stable ? "STRING STABLE" : "STRING UNSTABLE", r.omega_min_used_radps,
             r.omega_radps.empty() ? 0.0 : r.omega_radps.back(), r.points_per_decade);
}

void write_gamma_csv(const std::vector<StabilityReport>& reports,
                     const std::vector<std::string>& labels, std::ostream& out) {
  if (labels.size() != reports.size()) throw std::invalid_argument("write_gamma_csv: labels");
  out << "label,kp,kd,ka,h_s,tau_s,delay_s,mode,omega_radps,gamma_abs\n";
  for (std::size_t c = 0; c < reports.size(); ++c) {
    const StabilityReport& r = reports[c];
    for (std::size_t i = 0; i < r.omega_radps.size(); ++i) {
      fmt::print(out, "{},{:g},{:g},{:g},{:g},{:g},{:g},{},{:.9g},{:.9g}\n", labels[c], r.gains.kp,
                 r.gains.kd, r.gains.ka, r.headway_s, r.lag_s, r.delay_s, to_string(r.feedforward),
                 r.omega_radps[i], r.gamma_abs[i]);
    }
  }
}

int run_stability_command(const gw::sim::CaccGains& gains, double h, double tau, double delay_s,
                          const std::string& csv_out_or_empty, std::ostream& out,
                          double acc_headway_s) {
  if (!(h > 0.0) || !(tau > 0.0) || !(delay_s >= 0.0)) {
    fmt::print(out, "stability: h and tau must be > 0 and the delay >= 0\n");
    return 2;
  }
  std::vector<double> delays{delay_s};
  for (double d : {0.0, 0.02, 0.1}) {
    if (d != delay_s) delays.push_back(d);
  }
  std::vector<StabilityReport> reports;
  std::vector<std::string> labels;
  for (double d : delays) {
    reports.push_back(analyse_stability(gains, h, tau, d));
    labels.push_back(fmt::format("cacc theta={:g}s", d));
  }
  if (acc_headway_s > 0.0) {
    AnalysisGrid acc{};
    acc.feedforward = FeedForward::acc;
    reports.push_back(analyse_stability(gains, acc_headway_s, tau, 0.0, acc));
    labels.push_back(fmt::format("acc fallback h={:g}s", acc_headway_s));
  }
  for (const StabilityReport& r : reports) {
    print_stability_table(r, out);
    out << '\n';
  }
  fmt::print(out, "summary ({} = requested case):\n", labels.front());
  fmt::print(out, "  {:<24} {:>9} {:>10} {:>12} {:>14} {:>9}\n", "case", "internal", "zeta_min",
             "slowest tc[s]", "||Gamma||inf", "string");
  for (std::size_t c = 0; c < reports.size(); ++c) {
    const StabilityReport& r = reports[c];
    fmt::print(out, "  {:<24} {:>9} {:>10.3f} {:>12.4g} {:>14.6f} {:>9}\n", labels[c],
               r.internally_stable ? "stable" : "UNSTABLE", r.min_damping,
               r.dominant.time_constant_s, r.gamma_peak, r.string_stable ? "stable" : "UNSTABLE");
  }
  if (!csv_out_or_empty.empty()) {
    std::ofstream f(csv_out_or_empty);
    if (!f) {
      fmt::print(out, "stability: cannot write {}\n", csv_out_or_empty);
      return 2;
    }
    write_gamma_csv(reports, labels, f);
    fmt::print(out, "wrote |Gamma(jw)| to {}\n", csv_out_or_empty);
  }
  const StabilityReport& asked = reports.front();
  return asked.internally_stable && asked.string_stable ? 0 : 1;
}

}  // namespace gw::sim
