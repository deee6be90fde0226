// Runs a target image under QEMU to its end and captures its console (QEMU's stdout): the
// planner image, the tests and the target timing bench use it. A run over its time limit is
// killed and reported as such.
#pragma once

#include <string>
#include <vector>

namespace gw::sim {

struct CapturedRun {
  int exit_code = -1;     // the image's semihosting exit code (QEMU's exit status)
  bool timed_out = false;
  std::string output;     // console text
  std::string error;      // why it could not run (spawn failure), "" otherwise
};

CapturedRun run_captured(const std::vector<std::string>& argv, double timeout_s);

}  // namespace gw::sim
