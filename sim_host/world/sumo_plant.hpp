// The platoon driven inside SUMO (Eclipse SUMO, Debian's `sumo`), through SUMO's own C++ API:
// embedded in this process (libsumo, libsumocpp) or over TraCI to a SUMO server (libtraci,
// libtracicpp) — a `sumo`/`sumo-gui` the user started, or a `sumo-gui` started here.
//
// Each control period the host turns vehicle i's commanded acceleration u through the
// driveline lag of its class (paper eq. 8, ȧ = (u − a)/τ, exact ZOH over the period) into the
// speed it reaches at the end of the period, sets that speed with speed mode 0 (SUMO's safety
// checks off: the ECU is the driver), and steps SUMO by one control period with the ballistic
// position update. State (s from SUMO's odometer, v, a), radar (Vehicle::getLeader: whatever
// vehicle is ahead in the lane) and SPaT (the traffic-light programs: phase, next switch,
// phase durations) are read back from SUMO. Energy is greenwave's energy model (paper eq. 1–4)
// on SUMO's trajectory, at each step's midpoint.
//
// The network is the scenario's corridor, written as plain XML and built with netconvert
// (sumo_corridor.hpp), with the scenario's background traffic on it (sumo_traffic_impl.hpp),
// or the user's SUMO config; either way the traffic lights along the platoon's route must be
// the scenario's (the ECUs plan with those), which is checked at start.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/plant.hpp"

namespace gw::sim {

struct SumoPlantOptions {
  enum class Link { libsumo, traci, gui };
  Link link = Link::libsumo;
  std::string host;  // traci: the server
  int port = 0;
  // The network: "" = the scenario's corridor, generated into work_dir; else a .sumocfg
  // (libsumo, gui). A TraCI server has its network loaded already.
  std::string sumo_cfg;
  std::string route = "platoon";  // the route the platoon drives (the corridor's is "platoon")
  std::string work_dir;           // generated corridor files, SUMO's own log
  std::string screenshot;         // gui: a screenshot of the view is saved here at the end ("" = none)
  double screenshot_at_s = -1.0;  // ≥ 0: taken then instead, the view on the platoon's middle vehicle
};

// What went wrong starting or driving SUMO, in words (the run then fails, exit 1, or exit 2
// for a network that does not match the scenario).
struct SumoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Starts or connects to SUMO, inserts the platoon at its release positions and checks the
// route's lights against the scenario. Throws SumoError.
std::unique_ptr<Plant> make_sumo_plant(const Scenario& s, const SumoPlantOptions& o);

// sumo-gui's window (--window-size), so a screenshot's size does not depend on the desktop.
inline constexpr int kSumoGuiWindowWidth = 1280;
inline constexpr int kSumoGuiWindowHeight = 720;
// sumo-gui's colour scheme: "real world" draws vehicle shapes in their colours on grey roads.
inline constexpr const char* kSumoGuiSchema = "real world";
// A timed screenshot's view: this many metres of road across the window's width.
inline constexpr double kSumoScreenshotViewM = 160.0;

// Route-start margin: the last vehicle's front is inserted this far behind its own length
// from the start of the route, so its whole body is on the network.
inline constexpr double kSumoRouteTailMarginM = 5.0;

}  // namespace gw::sim
