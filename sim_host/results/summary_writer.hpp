// Writes a RunResult: summary.json (stable, documented in docs/summary_json.md), summary.txt,
// per-vehicle time series CSV, and the console table with the paper comparison.
#pragma once

#include <ostream>
#include <string>

#include "sim_host/results/run_result.hpp"

namespace gw::sim {

void write_summary_json(const RunResult& r, const std::string& path);
void write_timeseries_csv(const RunResult& r, const std::string& dir);
// The printed table as a file. All writers throw std::runtime_error naming the file when a
// write fails (ENOSPC, EACCES, ...).
void write_summary_txt(const RunResult& r, const std::string& path);
// Per-vehicle table, platoon summary and the paper's Table 2 beside ours.
void print_summary(const RunResult& r, std::ostream& out);

}  // namespace gw::sim
