#include "sim_host/world/sumo_corridor.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "sim_host/world/platoon_layout.hpp"
#include "sim_host/world/sumo_side_streets.hpp"
#include "sim_host/world/sumo_plant.hpp"

namespace gw::sim {

namespace {

// Beyond the route end the road goes on far enough for the slowest vehicle's leaders to keep
// driving until it finishes: the speed limit held over the scenario's whole time budget.
double exit_length_m(const Scenario& s) { return std::max(1000.0, s.route.speed_limit_mps * s.route.t_max_s); }

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.flush();
  if (!f) throw SumoError(fmt::format("cannot write {}", path));
}

}  // namespace

double sumo_route_start_s(const Scenario& s) {
  const auto pos = initial_positions(s);
  return pos.back() - s.vehicle(static_cast<int>(pos.size()) - 1).length_m - kSumoRouteTailMarginM;
}

std::string write_sumo_corridor(const Scenario& s, const std::string& dir, double insert_delay_s,
                                double main_yellow_s) {
  for (std::size_t j = 0; j < s.lights.size(); ++j)
    if (!(main_yellow_s >= 0.0 && main_yellow_s < s.lights[j].green_s))
      throw SumoError(fmt::format("a {} s yellow does not fit into light {}'s {} s green", main_yellow_s, j + 1,
                                  s.lights[j].green_s));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw SumoError(fmt::format("cannot create {}: {}", dir, ec.message()));
  // Nodes along x = s: the start, one traffic-light node per stop line, the end.
  std::vector<double> xs{sumo_route_start_s(s)};
  for (const auto& l : s.lights) xs.push_back(l.position_m);
  xs.push_back(s.route.length_m + exit_length_m(s));
  const std::size_t lights = s.lights.size();
  auto node_id = [&](std::size_t k) {
    return k == 0 ? std::string("start") : k == xs.size() - 1 ? std::string("end") : fmt::format("L{}", k);
  };
  std::string nod = "<nodes>\n";
  for (std::size_t k = 0; k < xs.size(); ++k)
    nod += fmt::format("  <node id=\"{}\" x=\"{:.3f}\" y=\"0\"{}/>\n", node_id(k), xs[k],
                       k > 0 && k <= lights ? fmt::format(" type=\"traffic_light\" tl=\"{}\"", node_id(k)) : "");
  const bool side = s.traffic.side_streets.enabled;
  if (side) nod += side_street_nodes(s);
  nod += "</nodes>\n";
  // Edge lengths are given exactly, so SUMO's odometer is greenwave's s (no junction trimming).
  // The platoon drives lane 0; a cut-in's corridor has a second lane, lane 1, on its left.
  const int lanes = s.traffic.main_lanes();
  std::string edg = "<edges>\n", con = "<connections>\n", route;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    edg += fmt::format("  <edge id=\"e{}\" from=\"{}\" to=\"{}\" numLanes=\"{}\" speed=\"{:.4f}\" length=\"{:.3f}\"/>\n", k,
                       node_id(k), node_id(k + 1), lanes, s.route.speed_limit_mps, xs[k + 1] - xs[k]);
    for (int lane = 0; lane < lanes && k + 2 < xs.size(); ++lane)
      con += fmt::format("  <connection from=\"e{}\" to=\"e{}\" fromLane=\"{}\" toLane=\"{}\"/>\n", k, k + 1, lane, lane);
    if (side && k + 2 < xs.size()) con += side_street_connections(s, k, false);
    route += fmt::format("{}e{}", k ? " " : "", k);
  }
  if (side) edg += side_street_edges(s);
  edg += "</edges>\n";
  con += "</connections>\n";
  // SUMO's offset is the time its program starts in the green phase (as the scenario's).
  std::string tll = "<tlLogics>\n";
  for (std::size_t j = 0; j < lights; ++j) {
    const auto& l = s.lights[j];
    tll += fmt::format("  <tlLogic id=\"L{0}\" type=\"static\" programID=\"greenwave\" offset=\"{1:.3f}\">\n{2}  </tlLogic>\n",
                       j + 1, l.offset_s + insert_delay_s, light_phases(s, j, main_yellow_s));
    for (int lane = 0; lane < lanes; ++lane)
      tll += fmt::format(
          "  <connection from=\"e{1}\" to=\"e{0}\" fromLane=\"{2}\" toLane=\"{2}\" tl=\"L{0}\" linkIndex=\"{2}\"/>\n", j + 1,
          j, lane);
    if (side) tll += side_street_connections(s, j, true);
  }
  tll += "</tlLogics>\n";
  const std::string base = dir + "/corridor";
  write_file(base + ".nod.xml", nod);
  write_file(base + ".edg.xml", edg);
  write_file(base + ".con.xml", con);
  write_file(base + ".tll.xml", tll);
  const std::string cmd = fmt::format(
      "netconvert --xml-validation never --no-internal-links true --node-files '{0}.nod.xml' --edge-files "
      "'{0}.edg.xml' --connection-files '{0}.con.xml' --tllogic-files '{0}.tll.xml' -o '{0}.net.xml' > '{0}.netconvert.log' 2>&1",
      base);
  if (std::system(cmd.c_str()) != 0)
    throw SumoError(fmt::format("netconvert failed building the corridor network (is Debian's sumo installed? "
                                "tools/bootstrap installs it); its output: {}.netconvert.log", base));
  write_file(base + ".rou.xml", fmt::format("<routes>\n  <route id=\"platoon\" edges=\"{}\"/>\n{}</routes>\n", route,
                                            side ? side_street_flows(s) : std::string()));
  write_file(base + ".sumocfg",
             "<configuration>\n  <input>\n    <net-file value=\"corridor.net.xml\"/>\n"
             "    <route-files value=\"corridor.rou.xml\"/>\n  </input>\n</configuration>\n");
  return base + ".sumocfg";
}

}  // namespace gw::sim
