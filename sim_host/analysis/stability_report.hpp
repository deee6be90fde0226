// Human-readable table, plotting CSV and the `greenwave stability` command for the PID-CACC
// stability analysis (stability_analysis.hpp). Plot the CSV with tools/plot_stability.py.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "sim_host/analysis/stability_analysis.hpp"

namespace gw::sim {

const char* to_string(FeedForward ff);

// Poles (ζ, ω_n, time constant), discrete check and ‖Γ‖∞ with its frequency.
void print_stability_table(const StabilityReport& report, std::ostream& out);

// Long-format CSV, one row per (case, ω): label,kp,kd,ka,h_s,tau_s,delay_s,mode,omega_radps,
// gamma_abs. Several reports may share one file; `labels` names each (same length).
void write_gamma_csv(const std::vector<StabilityReport>& reports,
                     const std::vector<std::string>& labels, std::ostream& out);

// `greenwave stability`: analyses the gains at θ = delay_s and, for context, at the other
// delays of the standard set {0, 0.02, 0.1} s; prints the tables and a one-line verdict per
// delay; if acc_headway_s > 0 also the radar-only ACC fallback at that headway. Writes the
// |Γ(jω)| CSV of every analysed case to csv_out (if not empty). Returns 0 when the requested
// case is internally and string stable, 1 when it is not, 2 on bad input or I/O failure.
int run_stability_command(const gw::sim::CaccGains& gains, double h, double tau, double delay_s,
                          const std::string& csv_out_or_empty, std::ostream& out,
                          double acc_headway_s = 0.0);

}  // namespace gw::sim
