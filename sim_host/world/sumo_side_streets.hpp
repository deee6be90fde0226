// The side streets of the generated corridor ([traffic.side_streets], traffic.hpp) as SUMO
// plain XML fragments for sumo_corridor.cpp: at light j (node "L<j>" at x = its stop line) a
// street along y through the node, one lane each way from "S<j>" (y = −length) and "N<j>"
// (y = +length), straight through only; its two approaches are links main_lanes and
// main_lanes + 1 of the light's program. Flows of SUMO's default (Krauss) vehicles drive
// both directions. No I/O.
#pragma once

#include <string>

#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// <node/> lines of every side street's two ends.
std::string side_street_nodes(const Scenario& s);
// <edge/> lines: per light, S→L, L→N, N→L, L→S.
std::string side_street_edges(const Scenario& s);
// <connection/> lines (connection file) for light j (0-based); with `tl` the tlLogic's
// controlled connections with their link indices.
std::string side_street_connections(const Scenario& s, std::size_t j, bool tl);
// Light j's phases, main road first: green_s with the main lanes green and the cross street
// red, then inside red_s the cross street green, yellow (yellow_s) and red (all_red_s).
// Without side streets: the main lanes green, then red. A main_yellow_s > 0 (< green_s) is
// the main lanes' yellow, the last main_yellow_s of their green.
std::string light_phases(const Scenario& s, std::size_t j, double main_yellow_s = 0.0);
// <vType/>, <route/> and <flow/> lines of the side-street traffic (route-file body).
std::string side_street_flows(const Scenario& s);

// Edge ids of the side street at light j (0-based): the approach from end 'S' or 'N', and
// the exit towards end 'S' or 'N'.
std::string side_street_in_edge(std::size_t j, char from);
std::string side_street_out_edge(std::size_t j, char to);

}  // namespace gw::sim
