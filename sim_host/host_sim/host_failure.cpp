#include "sim_host/host_sim/host_failure.hpp"

#include <fmt/format.h>

namespace gw::sim {

std::string node_list(const std::vector<NodeFailure>& v) {
  std::string r;
  for (const auto& f : v) r += fmt::format("{}{}", r.empty() ? "" : ", ", f.node);
  return r;
}

Failure dead_failure(std::vector<NodeFailure> dead) {
  std::string msg = fmt::format("ECU node(s) {} stopped: ", node_list(dead));
  for (std::size_t i = 0; i < dead.size(); ++i) msg += fmt::format("{}node {} {}", i ? "; " : "", dead[i].node, dead[i].why);
  return Failure{msg, std::move(dead)};
}

}  // namespace gw::sim
