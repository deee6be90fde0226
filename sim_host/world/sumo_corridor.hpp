// The scenario's straight corridor as a SUMO network: plain XML (nodes, edges, connections,
// traffic-light programs) converted by netconvert, one lane (two with [traffic.cut_in]), the
// route "platoon" from behind the queued platoon to past the route end, a signal at each
// light's stop line with the scenario's green and red (no yellow: the paper's lights have
// none; the baseline's SUMO drivers get one at the end of the green), the side streets and
// their flows with [traffic.side_streets] (sumo_side_streets.hpp), and the config that loads it.
#pragma once

#include <string>

#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// Where the route starts, on greenwave's s axis (the last vehicle's rear minus a margin).
double sumo_route_start_s(const Scenario& s);

// Writes corridor.{nod,edg,con,tll}.xml, runs netconvert into corridor.net.xml, writes
// corridor.rou.xml and corridor.sumocfg in dir; returns the .sumocfg path. The signal
// programs start `insert_delay_s` late (SUMO time runs that much ahead of greenwave's: the
// vehicles are inserted in a first step). main_yellow_s > 0: the main road's yellow, the last
// main_yellow_s of every light's green (it must be shorter than each green). Throws SumoError
// (netconvert missing or failing, a yellow that does not fit).
std::string write_sumo_corridor(const Scenario& s, const std::string& dir, double insert_delay_s,
                                double main_yellow_s = 0.0);

}  // namespace gw::sim
