// `greenwave run`: runs a scenario and writes its results folder.
#pragma once

#include <ostream>
#include <string>

namespace gw::sim {

struct RunOptions {
  std::string scenario;
  std::string out_dir;
  std::string controller = "eco-cacc";
  bool plots = true;
};

// Returns the process exit code (0 ok, 1 run failed, 2 bad input).
int run_command(const RunOptions& opt, std::ostream& out, std::ostream& err);

}  // namespace gw::sim
