// `greenwave baseline --scenario S --out DIR [--against GREENWAVE_DIR] [--no-plots]`: the SUMO
// baseline (sumo_baseline.hpp) written as a results folder like a run's, and optionally
// printed against a greenwave run of the same scenario (baseline_compare.hpp).
#pragma once

#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace gw::sim {

struct BaselineOptions {
  std::string scenario;
  std::string out_dir;
  std::string against;  // a greenwave results folder of the same scenario ("" = no comparison)
  bool plots = true;
  // Arguments the command line had beyond the baseline's own options, and the names of
  // `greenwave run`'s options: those are refused with the reason (they choose the ECUs, bus,
  // plant or faults, and the baseline has none of them), anything else as unknown.
  std::vector<std::string> extras;
  std::set<std::string> run_options;
};

// 0 ok, 1 the baseline failed (SUMO) or its results could not be written, 2 bad input.
int baseline_command(const BaselineOptions& o, std::ostream& out, std::ostream& err);

}  // namespace gw::sim
