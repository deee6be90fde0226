#include "sim_host/cli/plant_options.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "sim_host/world/sumo_plant.hpp"

namespace gw::sim {

namespace {

bool given(const RunOptions& o, const char* name) { return o.given.count(name) > 0; }

// traci:HOST:PORT → host, port; false if malformed.
bool parse_traci(const std::string& plant, std::string& host, int& port) {
  const std::string rest = plant.substr(6);
  const auto c = rest.rfind(':');
  if (c == std::string::npos || c == 0 || c + 1 >= rest.size()) return false;
  host = rest.substr(0, c);
  const std::string p = rest.substr(c + 1);
  if (p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos) return false;
  port = std::stoi(p);
  return port >= 1 && port <= 65535;
}

}  // namespace

std::string validate_plant_options(const RunOptions& o) {
  const bool traci = o.plant.rfind("traci:", 0) == 0;
  if (o.plant != "builtin" && o.plant != "sumo" && !traci)
    return fmt::format("--plant must be builtin, sumo or traci:HOST:PORT, not '{}'", o.plant);
  std::string host;
  int port = 0;
  if (traci && !parse_traci(o.plant, host, port))
    return fmt::format("--plant {}: expected traci:HOST:PORT with a port in 1..65535", o.plant);
  if (o.plant == "builtin") {
    for (const char* opt : {"--sumo-cfg", "--sumo-route", "--sumo-gui", "--sumo-screenshot", "--sumo-screenshot-at"})
      if (given(o, opt)) return fmt::format("{} applies only to a SUMO plant (--plant sumo or traci:HOST:PORT)", opt);
    return {};
  }
  if (o.controller == "baseline")
    return fmt::format("--plant {} does not apply to --controller baseline (it drives the built-in plant)", o.plant);
  if (traci && given(o, "--sumo-cfg"))
    return fmt::format("--sumo-cfg does not apply to --plant {}: the SUMO server has its network loaded already",
                       o.plant);
  if (traci && given(o, "--sumo-gui"))
    return fmt::format("--sumo-gui does not apply to --plant {}: greenwave connects to the SUMO you started "
                       "(start sumo-gui yourself with --remote-port {}, or use --plant sumo --sumo-gui)",
                       o.plant, port);
  if (given(o, "--sumo-screenshot") && !o.sumo_gui) return "--sumo-screenshot needs --sumo-gui";
  if (given(o, "--sumo-screenshot-at") && !given(o, "--sumo-screenshot")) return "--sumo-screenshot-at needs --sumo-screenshot";
  if (given(o, "--sumo-screenshot-at") && !(o.sumo_screenshot_at_s >= 0.0))
    return "--sumo-screenshot-at must be a time ≥ 0 s";
  if (o.sumo_route.empty()) return "--sumo-route: empty route name";
  if (!o.sumo_cfg.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(o.sumo_cfg, ec))
      return fmt::format("--sumo-cfg {}: no such file", o.sumo_cfg);
  }
  return {};
}

std::string validate_traffic(const RunOptions& o, const Scenario& s) {
  if (!s.traffic.any()) return {};
  const std::string what = fmt::format("{}: [traffic] (vehicles outside the platoon, on SUMO's generated corridor)",
                                       s.source_path);
  if (o.controller == "baseline") return fmt::format("{} does not apply to --controller baseline", what);
  if (o.plant == "builtin") return fmt::format("{} needs --plant sumo (the built-in plant drives an empty road)", what);
  if (o.plant.rfind("traci:", 0) == 0)
    return fmt::format("{} does not apply to --plant {}: the SUMO server has its network and traffic loaded already "
                       "(use --plant sumo, with --sumo-gui to watch)",
                       what, o.plant);
  if (!o.sumo_cfg.empty())
    return fmt::format("{} does not apply to --sumo-cfg: bring the traffic in your own network's route files", what);
  return {};
}

std::function<std::unique_ptr<Plant>()> plant_factory(const RunOptions& o, const Scenario& s) {
  if (o.plant == "builtin") return {};
  SumoPlantOptions p;
  if (o.plant.rfind("traci:", 0) == 0) {
    p.link = SumoPlantOptions::Link::traci;
    (void)parse_traci(o.plant, p.host, p.port);
  } else {
    p.link = o.sumo_gui ? SumoPlantOptions::Link::gui : SumoPlantOptions::Link::libsumo;
  }
  if (!o.sumo_cfg.empty()) p.sumo_cfg = std::filesystem::absolute(o.sumo_cfg).string();
  p.route = o.sumo_route;
  p.work_dir = o.out_dir + "/sumo";
  if (!o.sumo_screenshot.empty()) p.screenshot = std::filesystem::absolute(o.sumo_screenshot).string();
  p.screenshot_at_s = o.sumo_screenshot_at_s;
  return [p, &s] { return make_sumo_plant(s, p); };
}

}  // namespace gw::sim
