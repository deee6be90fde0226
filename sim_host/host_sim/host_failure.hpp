// Why a bus run stops, as the host words it: the message and the ECU nodes it names.
#pragma once

#include <string>
#include <vector>

#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

struct Failure {
  std::string error;
  std::vector<NodeFailure> nodes;
};

// The nodes' numbers, "2, 5".
std::string node_list(const std::vector<NodeFailure>& v);
// Nodes whose process has gone: "ECU node(s) 2 stopped: node 2 <why>".
Failure dead_failure(std::vector<NodeFailure> dead);

}  // namespace gw::sim
