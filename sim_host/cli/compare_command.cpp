#include "sim_host/cli/compare_command.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

#include "sim_host/results/paper_reference.hpp"

namespace gw::sim {

namespace {

struct Summary {
  std::string where, scenario, controller, transport;
  double energy = 0.0, time = 0.0, hc_energy = 0.0, max_speed = 0.0;
  bool platoon_plan = false;  // a leader's decision states a platoon plan (docs/platoon_leader.md)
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
  s.where = where;
  try {
    const auto j = nlohmann::json::parse(in);
    s.scenario = j.at("scenario").get<std::string>();
    s.controller = j.value("controller", "");
    s.transport = j.value("transport", "");
    s.energy = j.at("platoon").at("avg_energy_wh").get<double>();
    s.time = j.at("platoon").at("avg_travel_time_s").get<double>();
    for (const auto& v : j.at("vehicles")) {
      s.max_speed = std::max(s.max_speed, v.at("max_speed_kmh").get<double>());
      if (v.at("class").get<std::string>() == "heavy") s.hc_energy = v.at("energy_wh").get<double>();
      if (v.at("role").get<std::string>() == "leader") {
        s.leaders += fmt::format("{}{} ({})", s.leaders.empty() ? "" : ", ", v.at("index").get<int>(),
                                 v.at("reason").get<std::string>());
        s.platoon_plan = s.platoon_plan || v.value("decision", "").find("platoon plan:") != std::string::npos;
      }
    }
  } catch (const nlohmann::json::exception& e) {
    fmt::print(err, "greenwave: {}: not a greenwave summary: {}\n", p.string(), e.what());
    return false;
  }
  return true;
}

// Who drove: the two baselines by the controller summary.json names (sim_host/baseline,
// sim_host/runner/baseline_run.cpp), otherwise the Eco-CACC ECUs with their leader plan.
enum class Driver { eco_cacc, sumo_baseline, simple_baseline };

Driver driver_of(const Summary& s) {
  if (s.controller.rfind("BASELINE SUMO", 0) == 0) return Driver::sumo_baseline;
  if (s.controller.rfind("BASELINE", 0) == 0) return Driver::simple_baseline;
  return Driver::eco_cacc;
}

std::string kind_of(const Summary& s) {
  switch (driver_of(s)) {
    case Driver::sumo_baseline: return "SUMO baseline";
    case Driver::simple_baseline: return "simple baseline";
    case Driver::eco_cacc: break;
  }
  return s.platoon_plan ? "Eco-CACC, platoon leader plan" : "Eco-CACC, paper leader plan";
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The column heading: the scenario, and what sets the run apart when the scenario's name does
// not say it (a baseline, a platoon plan under a name without "-platoon").
std::string short_label(const Summary& s) {
  switch (driver_of(s)) {
    case Driver::sumo_baseline: return s.scenario + " SUMO baseline";
    case Driver::simple_baseline: return s.scenario + " simple baseline";
    case Driver::eco_cacc: break;
  }
  return s.platoon_plan && !ends_with(s.scenario, "-platoon") ? s.scenario + " platoon plan" : s.scenario;
}

// The paper's Scenario I -> II changes apply to an Eco-CACC pair of Scenario I then II under the
// same leader plan: paper-I / paper-II, or their platoon-leader variants.
bool paper_pair(const Summary& a, const Summary& b) {
  if (driver_of(a) != Driver::eco_cacc || driver_of(b) != Driver::eco_cacc || a.platoon_plan != b.platoon_plan) return false;
  return (a.scenario == "paper-I" && b.scenario == "paper-II") ||
         (a.scenario == "paper-I-platoon" && b.scenario == "paper-II-platoon");
}

double pct(double from, double to) { return from != 0.0 ? (to - from) / from * 100.0 : 0.0; }

}  // namespace

int compare_command(const std::string& reference, const std::string& other, std::ostream& out, std::ostream& err) {
  Summary a, b;
  if (!load(reference, a, err) || !load(other, b, err)) return 2;
  std::string la = short_label(a), lb = short_label(b);
  if (la == lb) {  // the same scenario and driver: tell them apart by transport, then by folder
    la += " (" + a.transport + ")";
    lb += " (" + b.transport + ")";
  }
  if (la == lb) {
    la = "A " + la;
    lb = "B " + lb;
  }
  for (const auto* s : {&a, &b})
    fmt::print(out, "{}: {} — {}, {} (transport {})\n", s == &a ? "A" : "B", s->where, s->scenario, kind_of(*s),
               s->transport);
  const bool paper = paper_pair(a, b);
  const std::size_t w = std::max<std::size_t>({14, la.size(), lb.size()});
  const auto& p1 = kPaperScenarioI;
  const auto& p2 = kPaperScenarioII;
  const std::string tail_head = paper ? fmt::format(" | {:>12} {:>12} {:>10}", "paper I", "paper II", "change") : "";
  fmt::print(out, "{:<28}   {:>{}}   {:>{}} {:>10}{}\n", "", la, w, lb, w, "A -> B", tail_head);
  auto row = [&](const char* name, double x, double y, double px, double py, int digits) {
    fmt::print(out, "{:<28}   {:>{}.{}f}   {:>{}.{}f} {:>+9.1f}%", name, x, w, digits, y, w, digits, pct(x, y));
    if (paper) fmt::print(out, " | {:>12.{}f} {:>12.{}f} {:>+9.1f}%", px, digits, py, digits, pct(px, py));
    fmt::print(out, "\n");
  };
  row("average energy [Wh/veh]", a.energy, b.energy, p1.avg_energy_wh, p2.avg_energy_wh, 2);
  row("average travel time [s/veh]", a.time, b.time, p1.avg_travel_time_s, p2.avg_travel_time_s, 2);
  row("heavy vehicle energy [Wh]", a.hc_energy, b.hc_energy, p1.hc_energy_wh, p2.hc_energy_wh, 1);
  fmt::print(out, "{:<28}   {:>{}.1f}   {:>{}.1f}", "max speed [km/h]", a.max_speed, w, b.max_speed, w);
  if (paper) fmt::print(out, " {:>10} | {:>12} {:>12}", "", p1.max_speed, p2.max_speed);
  fmt::print(out, "\nleaders A: {}\nleaders B: {}\n", a.leaders.empty() ? "none" : a.leaders,
             b.leaders.empty() ? "none" : b.leaders);
  if (paper) {
    fmt::print(out, "paper leaders I: {}\npaper leaders II: {}\n", p1.leaders, p2.leaders);
    if (a.platoon_plan)
      fmt::print(out, "(the paper columns are the paper's own Scenario I -> II, with its leader plan; "
                      "docs/platoon_leader.md)\n");
    fmt::print(out, "(absolute Wh are not comparable: the paper's are ~10x its own model's; compare the changes)\n");
  } else {
    fmt::print(out, "(the paper's Scenario I -> II columns are shown for an Eco-CACC pair paper-I, paper-II or "
                    "paper-I-platoon, paper-II-platoon, in that order)\n");
  }
  return 0;
}

}  // namespace gw::sim
