// `greenwave compare`: our Scenario I → II changes beside the paper's (docs/spec.md §1: compare the
// relative changes and the leader structure, not the absolute Wh).
#pragma once

#include <ostream>
#include <string>

namespace gw::sim {

// `reference` and `other` are results folders (or summary.json paths) of two runs, typically
// paper-I and paper-II. Returns 0, or 2 when a summary cannot be read (message names it).
int compare_command(const std::string& reference, const std::string& other, std::ostream& out, std::ostream& err);

}  // namespace gw::sim
