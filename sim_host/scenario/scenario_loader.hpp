// Loads and validates a scenario TOML file. Every problem is reported before anything runs,
// as "<file>:<line>: <key>: <what is wrong>", by throwing ScenarioError.
#pragma once

#include <stdexcept>
#include <string>

#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `name_or_path` is either a path to a .toml file or the name of a bundled scenario
// (e.g. "paper-II" → <scenario dir>/paper-II.toml).
Scenario load_scenario(const std::string& name_or_path);
// Parses TOML text; `source_name` is used in messages.
Scenario parse_scenario(const std::string& toml_text, const std::string& source_name);
// The refusal of a scenario's [bus] section by a command that runs no bus ("" when the
// scenario has none): [bus] plan_transfer chooses the frames of the ISO-TP plan hops between
// ECUs, so only a bus run can honour it. `where` names the command or mode, e.g. "--bus direct".
std::string bus_section_refusal(const Scenario& s, const std::string& where);
// Directory of the bundled scenarios (GREENWAVE_SCENARIO_DIR, else the source tree's).
std::string scenario_directory();

}  // namespace gw::sim
