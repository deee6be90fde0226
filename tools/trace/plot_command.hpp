// greenwave-trace plot: the chosen signals against time, drawn by tools/trace/plot_signals.py
// (matplotlib, /usr/bin/python3) from a temporary decode CSV and a JSON file of each column's
// DBC unit and value-table names (the y axis label and the ticks of state signals).
#pragma once

#include <string>
#include <vector>

#include "tools/trace/decode_command.hpp"

namespace gw::tools {

struct PlotColumn {
  std::string name;                                   // Message.Signal, as the decode CSV heads it
  std::string unit;                                   // the DBC's unit, "" without one
  std::vector<std::pair<double, std::string>> names;  // value table: physical value -> name
};

// The signal columns a decode CSV of this filter has, in its order.
std::vector<PlotColumn> plot_columns(const FrameFilter& f);

// The columns as the JSON the plot script reads: {"Message.Signal": {"unit": "m/s", "values":
// [[0, "Red"], ...]}, ...}.
std::string plot_columns_json(const std::vector<PlotColumn>& columns);

// Checks the filter's names and that `out` (.png or .svg) can be written before decoding
// anything; 0 = drawn, 1 = nothing to draw or the decode skipped lines, 2 = bad input (names,
// output path) or an unreadable trace.
int plot_signals(const std::vector<std::string>& paths, DecodeOptions opt, const std::string& out, const std::string& title);

}  // namespace gw::tools
