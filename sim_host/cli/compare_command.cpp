#include "sim_host/cli/compare_command.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

#include "sim_host/results/paper_reference.hpp"

namespace gw::sim {

namespace {

struct Summary {
  std::string scenario;
  double energy = 0.0, time = 0.0, hc_energy = 0.0, max_speed = 0.0;
  std::string leaders;
};

bool load(const std::string& where, Summary& s, std::ostream& err) {
  std::filesystem::path p(where);
  if (std::filesystem::is_directory(p)) p /= "summary.json";
  std::ifstream in(p);
  if (!in) {
    fmt::print(err, "greenwave: {}: cannot open\n", p.string());
    return false;
  }
  try {
    const auto j = nlohmann::json::parse(in);
    s.scenario = j.at("scenario").get<std::string>();
    s.energy = j.at("platoon").at("avg_energy_wh").get<double>();
    s.time = j.at("platoon").at("avg_travel_time_s").get<double>();
    for (const auto& v : j.at("vehicles")) {
      s.max_speed = std::max(s.max_speed, v.at("max_speed_kmh").get<double>());
      if (v.at("class").get<std::string>() == "heavy") s.hc_energy = v.at("energy_wh").get<double>();
      if (v.at("role").get<std::string>() == "leader")
        s.leaders += fmt::format("{}{} ({})", s.leaders.empty() ? "" : ", ", v.at("index").get<int>(),
                                 v.at("reason").get<std::string>());
    }
  } catch (const nlohmann::json::exception& e) {
    fmt::print(err, "greenwave: {}: not a greenwave summary: {}\n", p.string(), e.what());
    return false;
  }
  return true;
}

double pct(double from, double to) { return from != 0.0 ? (to - from) / from * 100.0 : 0.0; }

}  // namespace

int compare_command(const std::string& reference, const std::string& other, std::ostream& out, std::ostream& err) {
  Summary a, b;
  if (!load(reference, a, err) || !load(other, b, err)) return 2;
  fmt::print(out, "{:<28} {:>14} {:>14} {:>10} | {:>12} {:>12} {:>10}\n", "", a.scenario, b.scenario, "change",
             "paper I", "paper II", "change");
  const auto& p1 = kPaperScenarioI;
  const auto& p2 = kPaperScenarioII;
  fmt::print(out, "{:<28} {:>14.2f} {:>14.2f} {:>9.1f}% | {:>12.2f} {:>12.2f} {:>9.1f}%\n", "average energy [Wh/veh]", a.energy,
             b.energy, pct(a.energy, b.energy), p1.avg_energy_wh, p2.avg_energy_wh,
             pct(p1.avg_energy_wh, p2.avg_energy_wh));
  fmt::print(out, "{:<28} {:>14.2f} {:>14.2f} {:>9.1f}% | {:>12.2f} {:>12.2f} {:>9.1f}%\n", "average travel time [s/veh]",
             a.time, b.time, pct(a.time, b.time), p1.avg_travel_time_s, p2.avg_travel_time_s,
             pct(p1.avg_travel_time_s, p2.avg_travel_time_s));
  fmt::print(out, "{:<28} {:>14.1f} {:>14.1f} {:>9.1f}% | {:>12.1f} {:>12.1f} {:>9.1f}%\n", "heavy vehicle energy [Wh]",
             a.hc_energy, b.hc_energy, pct(a.hc_energy, b.hc_energy), p1.hc_energy_wh, p2.hc_energy_wh,
             pct(p1.hc_energy_wh, p2.hc_energy_wh));
  fmt::print(out, "{:<28} {:>14.1f} {:>14.1f} {:>10} | {:>12} {:>12}\n", "max speed [km/h]", a.max_speed, b.max_speed, "",
             p1.max_speed, p2.max_speed);
  fmt::print(out, "leaders {}: {}\nleaders {}: {}\n", a.scenario, a.leaders, b.scenario, b.leaders);
  fmt::print(out, "paper leaders I: {}\npaper leaders II: {}\n", p1.leaders, p2.leaders);
  if (b.scenario == a.scenario + "-platoon")
    fmt::print(out, "(leader plan paper -> platoon, docs/platoon_leader.md: the change column is the platoon-aware "
                    "leader's; the paper columns are its Scenario I -> II)\n");
  fmt::print(out, "(absolute Wh are not comparable: the paper's are ~10x its own model's; compare the changes)\n");
  return 0;
}

}  // namespace gw::sim
