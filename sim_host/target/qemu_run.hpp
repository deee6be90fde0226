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

// The value after `key` on the first console line that starts with `prefix` ("" if none):
// console_field(out, "plan cost", "total") for "plan cost total 0x… energy_wh …".
std::string console_field(const std::string& output, const std::string& prefix, const std::string& key);
// A double printed as its bits ("0x" + 16 hex digits, hal/board/mps2_an500/console.hpp).
bool parse_double_bits(const std::string& text, double& out);

}  // namespace gw::sim
