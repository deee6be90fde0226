// `greenwave compare`: the relative changes from run A to run B, each column headed by the run's
// own description from its summary.json (scenario; SUMO or simple baseline; Eco-CACC with the
// paper or platoon leader plan; transport when that is all that differs), and the paper's
// Scenario I → II changes beside them only for an Eco-CACC pair paper-I → paper-II or
// paper-I-platoon → paper-II-platoon (docs/spec.md §1: compare the relative changes and the
// leader structure, not the absolute Wh).
#pragma once

#include <ostream>
#include <string>

namespace gw::sim {

// `reference` (A) and `other` (B) are results folders (or summary.json paths) of two runs.
// Returns 0, or 2 when a summary cannot be read (message names it).
int compare_command(const std::string& reference, const std::string& other, std::ostream& out, std::ostream& err);

}  // namespace gw::sim
