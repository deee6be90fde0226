#include "sim_host/baseline/baseline_compare.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

namespace gw::sim {

namespace {

struct Vehicle {
  std::string cls, note;
  double energy_wh = 0.0, time_s = 0.0, max_abs_a = 0.0;
  bool finished = false;
  int index = 0, stops = 0, red = 0, collisions = 0;
};

struct Run {
  std::string scenario, controller;
  std::vector<Vehicle> vehicles;
};

bool load(const std::string& dir, Run& r, std::ostream& err) {
  std::filesystem::path p(dir);
  if (std::filesystem::is_directory(p) || p.extension() != ".json") p /= "summary.json";
  std::ifstream in(p);
  if (!in) {
    fmt::print(err, "greenwave: {}: cannot open\n", p.string());
    return false;
  }
  try {
    const auto j = nlohmann::json::parse(in);
    if (!j.at("complete").get<bool>()) {
      fmt::print(err, "greenwave: {}: the run is not complete ({})\n", p.string(), j.value("incomplete_reason", ""));
      return false;
    }
    r.scenario = j.at("scenario").get<std::string>();
    r.controller = j.at("controller").get<std::string>();
    for (const auto& v : j.at("vehicles")) {
      Vehicle x;
      x.index = v.value("index", static_cast<int>(r.vehicles.size()) + 1);
      x.cls = v.at("class").get<std::string>();
      x.energy_wh = v.at("energy_wh").get<double>();
      x.finished = v.at("finished").get<bool>();
      x.time_s = x.finished ? v.at("travel_time_s").get<double>() : std::nan("");
      x.max_abs_a = v.at("max_abs_accel_mps2").get<double>();
      x.stops = v.at("stops").get<int>();
      x.red = v.at("red_crossings").get<int>();
      x.collisions = v.at("collisions").get<int>();
      x.note = v.value("note", std::string());  // summaries written before the note have none
      r.vehicles.push_back(x);
    }
  } catch (const nlohmann::json::exception& e) {
    fmt::print(err, "greenwave: {}: not a greenwave summary: {}\n", p.string(), e.what());
    return false;
  }
  return true;
}

struct Row {
  int n = 0, unfinished = 0, stops = 0, red = 0, collisions = 0;
  double energy = 0.0, time = 0.0, max_a = 0.0;  // means of energy and time over finished vehicles
};

Row row(const Run& r, const std::string& cls) {
  Row o;
  int finished = 0;
  for (const auto& v : r.vehicles) {
    if (!cls.empty() && v.cls != cls) continue;
    ++o.n;
    o.energy += v.energy_wh;
    if (v.finished) {
      o.time += v.time_s;
      ++finished;
    } else {
      ++o.unfinished;
    }
    o.stops += v.stops;
    o.red += v.red;
    o.collisions += v.collisions;
    o.max_a = std::max(o.max_a, v.max_abs_a);
  }
  if (o.n > 0) o.energy /= o.n;
  o.time = finished > 0 ? o.time / finished : std::nan("");
  return o;
}

std::string pct(double from, double to) {
  return from != 0.0 && std::isfinite(from) && std::isfinite(to) ? fmt::format("{:+.1f}%", (to - from) / from * 100.0)
                                                                  : std::string("-");
}

}  // namespace

std::string check_comparable(const std::string& dir, const std::string& name) {
  Run r;
  std::ostringstream why;
  if (!load(dir, r, why)) {
    std::string m = why.str();
    if (m.rfind("greenwave: ", 0) == 0) m = m.substr(11);
    while (!m.empty() && m.back() == '\n') m.pop_back();
    return m;
  }
  if (r.scenario != name) return fmt::format("{} is a run of {}, not of {}", dir, r.scenario, name);
  return {};
}

int print_baseline_comparison(const std::string& greenwave_dir, const std::string& baseline_dir, std::ostream& out,
                              std::ostream& err) {
  Run g, b;
  if (!load(greenwave_dir, g, err) || !load(baseline_dir, b, err)) return 2;
  bool same = g.scenario == b.scenario && g.vehicles.size() == b.vehicles.size();
  for (std::size_t i = 0; same && i < g.vehicles.size(); ++i) same = g.vehicles[i].cls == b.vehicles[i].cls;
  if (!same) {
    fmt::print(err, "greenwave: {} ({}, {} vehicles) and {} ({}, {} vehicles) are not the same scenario and platoon\n",
               greenwave_dir, g.scenario, g.vehicles.size(), baseline_dir, b.scenario, b.vehicles.size());
    return 2;
  }
  std::vector<std::string> classes;
  for (const auto& v : g.vehicles)
    if (std::find(classes.begin(), classes.end(), v.cls) == classes.end()) classes.push_back(v.cls);
  classes.emplace_back();  // the whole platoon
  fmt::print(out, "{}: greenwave ({}) against the baseline ({})\n", g.scenario, greenwave_dir, baseline_dir);
  fmt::print(out, "  greenwave: {}\n  baseline:  {}\n", g.controller, b.controller);
  fmt::print(out, "{:<9} {:>3} | {:>21} {:>7} | {:>17} {:>7} | {:>9} | {:>9} | {:>9} | {:>11}\n", "class", "n",
             "energy [Wh/veh] gw/bl", "change", "time [s/veh] gw/bl", "change", "stops", "red cross", "collision",
             "max|a| m/s2");
  for (const auto& c : classes) {
    const Row x = row(g, c), y = row(b, c);
    fmt::print(out,
               "{:<9} {:>3} | {:>10.2f} {:>10.2f} {:>7} | {:>8.2f} {:>8.2f} {:>7} | {:>4} {:>4} | {:>4} {:>4} | "
               "{:>4} {:>4} | {:>5.2f} {:>5.2f}\n",
               c.empty() ? "all" : c, x.n, x.energy, y.energy, pct(x.energy, y.energy), x.time, y.time,
               pct(x.time, y.time), x.stops, y.stops, x.red, y.red, x.collisions, y.collisions, x.max_a, y.max_a);
    if (x.unfinished + y.unfinished > 0)
      fmt::print(out, "{:<9}     (not finished: greenwave {}, baseline {}; their time is left out of the mean)\n", "",
                 x.unfinished, y.unfinished);
  }
  fmt::print(out, "(energy and time: means per vehicle; stops, red crossings, collisions: totals; max |a|: the "
                  "largest of the class; change = baseline against greenwave)\n");
  // The vehicles' notes: what the plant did beyond their drivers' limits (the baseline's SUMO
  // emergency stops and emergency braking), which the max |a| column includes.
  for (const auto& [name, run] : {std::pair<const char*, const Run*>{"greenwave", &g}, {"baseline", &b}})
    for (const auto& v : run->vehicles)
      if (!v.note.empty()) fmt::print(out, "note: {} vehicle {} ({}): {}\n", name, v.index, v.cls, v.note);
  return 0;
}

}  // namespace gw::sim
