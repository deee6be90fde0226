#include "sim_host/world/sumo_side_streets.hpp"

#include <fmt/format.h>

namespace gw::sim {

namespace {

// The arms of the street at light j: from S, from N, each in and out of the junction.
std::string edge(std::size_t j, char from, bool in) { return fmt::format("{}{}{}", from, j + 1, in ? "in" : "out"); }

char opposite(char from) { return from == 'S' ? 'N' : 'S'; }

std::string repeat(char c, int n) { return std::string(static_cast<std::size_t>(n), c); }

}  // namespace

std::string side_street_in_edge(std::size_t j, char from) { return edge(j, from, true); }
std::string side_street_out_edge(std::size_t j, char to) { return edge(j, to, false); }

std::string side_street_nodes(const Scenario& s) {
  std::string out;
  const double len = s.traffic.side_streets.length_m;
  for (std::size_t j = 0; j < s.lights.size(); ++j)
    for (const char end : {'S', 'N'})
      out += fmt::format("  <node id=\"{}{}\" x=\"{:.3f}\" y=\"{:.3f}\"/>\n", end, j + 1, s.lights[j].position_m,
                         end == 'S' ? -len : len);
  return out;
}

std::string side_street_edges(const Scenario& s) {
  std::string out;
  const auto& t = s.traffic.side_streets;
  for (std::size_t j = 0; j < s.lights.size(); ++j)
    for (const char from : {'S', 'N'}) {
      // In from this end to the junction, out from the junction to the other end.
      out += fmt::format("  <edge id=\"{}\" from=\"{}{}\" to=\"L{}\" numLanes=\"1\" speed=\"{:.4f}\" length=\"{:.3f}\"/>\n",
                         edge(j, from, true), from, j + 1, j + 1, t.speed_mps, t.length_m);
      out += fmt::format("  <edge id=\"{}\" from=\"L{}\" to=\"{}{}\" numLanes=\"1\" speed=\"{:.4f}\" length=\"{:.3f}\"/>\n",
                         edge(j, opposite(from), false), j + 1, opposite(from), j + 1, t.speed_mps, t.length_m);
    }
  return out;
}

std::string side_street_connections(const Scenario& s, std::size_t j, bool tl) {
  std::string out;
  const int lanes = s.traffic.main_lanes();
  int link = lanes;
  for (const char from : {'S', 'N'}) {
    out += fmt::format("  <connection from=\"{}\" to=\"{}\" fromLane=\"0\" toLane=\"0\"", edge(j, from, true),
                       edge(j, opposite(from), false));
    out += tl ? fmt::format(" tl=\"L{}\" linkIndex=\"{}\"/>\n", j + 1, link++) : std::string("/>\n");
  }
  return out;
}

std::string light_phases(const Scenario& s, std::size_t j, double main_yellow_s) {
  const auto& l = s.lights[j];
  const int lanes = s.traffic.main_lanes();
  auto phase = [](double d, const std::string& state) {
    return fmt::format("    <phase duration=\"{:.3f}\" state=\"{}\"/>\n", d, state);
  };
  // A yellow or all-red of 0 s is no phase at all.
  auto phase_if = [&](double d, const std::string& state) { return d > 0.0 ? phase(d, state) : std::string(); };
  const bool side = s.traffic.side_streets.enabled;
  const std::string cross_red = side ? "rr" : "";
  // The main road's green, its yellow as the last main_yellow_s of it.
  const std::string main_go = phase(l.green_s - main_yellow_s, repeat('G', lanes) + cross_red) +
                              phase_if(main_yellow_s, repeat('y', lanes) + cross_red);
  if (!side) return main_go + phase(l.red_s, repeat('r', lanes));
  const auto& t = s.traffic.side_streets;
  const std::string main_red = repeat('r', lanes);
  return main_go + phase(l.red_s - t.yellow_s - t.all_red_s, main_red + "GG") + phase_if(t.yellow_s, main_red + "yy") +
         phase_if(t.all_red_s, main_red + "rr");
}

std::string side_street_flows(const Scenario& s) {
  const auto& t = s.traffic.side_streets;
  // Drawn red in sumo-gui, as the plant's other traffic vehicles (the platoon is yellow).
  std::string out = fmt::format("  <vType id=\"gw_side\" length=\"{:.3f}\" maxSpeed=\"{:.4f}\" color=\"200,40,40\"/>\n",
                                kTrafficCarLengthM, t.speed_mps);
  for (std::size_t j = 0; j < s.lights.size(); ++j)
    for (const char from : {'S', 'N'}) {
      const std::string id = fmt::format("side{}{}", j + 1, from);
      out += fmt::format("  <route id=\"{}\" edges=\"{} {}\"/>\n", id, edge(j, from, true), edge(j, opposite(from), false));
      out += fmt::format(
          "  <flow id=\"{0}\" type=\"gw_side\" route=\"{0}\" begin=\"0\" end=\"{1:.3f}\" vehsPerHour=\"{2:.3f}\" "
          "departSpeed=\"max\" departLane=\"best\"/>\n",
          id, s.route.t_max_s, t.flow_veh_per_h);
    }
  return out;
}

}  // namespace gw::sim
