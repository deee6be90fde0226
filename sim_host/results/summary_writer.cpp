#include "sim_host/results/summary_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <nlohmann/json.hpp>

#include "sim_host/results/paper_reference.hpp"

namespace gw::sim {

double RunResult::avg_energy_wh() const {
  double sum = 0.0;
  for (const auto& v : vehicles) sum += v.energy_wh;
  return vehicles.empty() ? 0.0 : sum / static_cast<double>(vehicles.size());
}

double RunResult::avg_travel_time_s() const {
  double sum = 0.0;
  for (const auto& v : vehicles) sum += v.travel_time_s;
  return vehicles.empty() ? 0.0 : sum / static_cast<double>(vehicles.size());
}

namespace {
// JSON has no infinity: a quantity never measured (no predecessor) is written as null.
nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

std::ofstream open_out(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  return f;
}

// Flushes and checks: a full disk shows here (ENOSPC), not as a silently short file.
void close_checked(std::ofstream& f, const std::string& path) {
  f.flush();
  if (!f) throw std::runtime_error(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
  f.close();
  if (f.fail()) throw std::runtime_error(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
}
}  // namespace

void write_summary_json(const RunResult& r, const std::string& path) {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["complete"] = r.complete;
  if (!r.complete) j["incomplete_reason"] = r.incomplete_reason;
  j["scenario"] = r.scenario;
  j["controller"] = r.controller;
  j["transport"] = r.transport;
  j["simulated_s"] = r.simulated_s;
  j["route_length_m"] = r.route_length_m;
  auto& ls = j["lights"] = nlohmann::json::array();
  for (const auto& l : r.lights)
    ls.push_back({{"position_m", l.position_m}, {"green_s", l.green_s}, {"red_s", l.red_s}, {"offset_s", l.offset_s}});
  auto& vs = j["vehicles"] = nlohmann::json::array();
  for (const auto& v : r.vehicles) {
    vs.push_back({{"index", v.index},
                  {"class", v.vehicle_class},
                  {"role", to_string(v.role)},
                  {"reason", to_string(v.reason)},
                  {"follows", v.follows},
                  {"energy_wh", v.energy_wh},
                  {"travel_time_s", v.finished ? nlohmann::json(v.travel_time_s) : nlohmann::json()},
                  {"finished", v.finished},
                  {"avg_motor_eff", v.avg_motor_eff},
                  {"max_speed_kmh", v.max_speed_kmh},
                  {"max_abs_accel_mps2", v.max_abs_accel_mps2},
                  {"min_gap_m", finite_or_null(v.min_gap_m)},
                  {"min_time_gap_s", finite_or_null(v.min_time_gap_s)},
                  {"stops", v.stops},
                  {"red_crossings", v.red_crossings},
                  {"collisions", v.collisions},
                  {"light_arrival_s", v.light_arrival_s},
                  {"decision", v.decision},
                  {"note", v.note}});
  }
  j["platoon"] = {{"avg_energy_wh", r.avg_energy_wh()}, {"avg_travel_time_s", r.avg_travel_time_s()}};
  // Written beside and renamed over: summary.json is either the previous file or a whole new
  // one, never half of one (a full disk, a kill mid-write).
  const std::string tmp = path + ".tmp";
  {
    auto f = open_out(tmp);
    f << j.dump(2) << '\n';
    close_checked(f, tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error(fmt::format("{}: cannot rename {} over it: {}", path, tmp, std::strerror(errno)));
}

void write_summary_txt(const RunResult& r, const std::string& path) {
  auto f = open_out(path);
  print_summary(r, f);
  close_checked(f, path);
}

void write_timeseries_csv(const RunResult& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create: {}", dir, ec.message()));
  for (std::size_t i = 0; i < r.series.size(); ++i) {
    auto f = open_out(fmt::format("{}/vehicle_{:02d}.csv", dir, i + 1));
    f << "t_s,s_m,v_mps,a_mps2,u_mps2,energy_wh,gap_m\n";
    for (const auto& x : r.series[i])
      f << fmt::format("{:.2f},{:.3f},{:.4f},{:.4f},{:.4f},{:.5f},{:.3f}\n", x.t_s, x.s_m, x.v_mps, x.a_mps2,
                       x.u_mps2, x.energy_wh, x.gap_m);
    close_checked(f, fmt::format("{}/vehicle_{:02d}.csv", dir, i + 1));
  }
}

void print_summary(const RunResult& r, std::ostream& out) {
  fmt::print(out, "scenario {} — {} (transport: {})\n", r.scenario, r.controller, r.transport);
  // The note column only when some vehicle has a note (what the plant did beyond its limits).
  const bool notes = std::any_of(r.vehicles.begin(), r.vehicles.end(), [](const auto& v) { return !v.note.empty(); });
  fmt::print(out, "{:>3} {:>5} {:>4} {:>10} {:>7} {:>9} {:>9} {:>7} {:>8} {:>7} {:>7} {:>8} {:>5} {:>4} {:>4}{}\n", "#",
             "class", "role", "reason", "follows", "energy_Wh", "time_s", "avg_eta", "vmax_kmh", "max|a|",
             "min_gap", "min_tgap", "stops", "red", "coll", notes ? " note" : "");
  for (const auto& v : r.vehicles) {
    // The paper's labels: F follower, L leader, HC the heavy vehicle as a new leader.
    const char* role = v.role == gw::fw::DriveMode::follower ? "F" : (v.vehicle_class == "heavy" ? "HC" : "L");
    fmt::print(out, "{:>3} {:>5} {:>4} {:>10} {:>7} {:>9.2f} {:>9} {:>7.3f} {:>8.2f} {:>7.2f} {:>7} {:>8} {:>5} {:>4} {:>4}{}\n",
               v.index, v.vehicle_class, role, to_string(v.reason), v.follows, v.energy_wh,
               v.finished ? fmt::format("{:.2f}", v.travel_time_s) : std::string("DNF"), v.avg_motor_eff,
               v.max_speed_kmh, v.max_abs_accel_mps2,
               std::isfinite(v.min_gap_m) ? fmt::format("{:.2f}", v.min_gap_m) : std::string("-"),
               std::isfinite(v.min_time_gap_s) ? fmt::format("{:.2f}", v.min_time_gap_s) : std::string("-"), v.stops,
               v.red_crossings, v.collisions, v.note.empty() ? std::string() : " " + v.note);
  }
  fmt::print(out, "platoon: average energy {:.2f} Wh/veh, average travel time {:.2f} s/veh\n", r.avg_energy_wh(),
             r.avg_travel_time_s());
  if (const auto* p = paper_figures_for(r.scenario)) {
    double hc = 0.0;
    for (const auto& v : r.vehicles)
      if (v.vehicle_class == "heavy") hc = v.energy_wh;
    fmt::print(out, "paper Table 2 ({}): average energy {:.2f} Wh/veh, average travel time {:.2f} s/veh, HC {:.1f} Wh, "
                    "max speed {}, leaders {}\n",
               r.scenario, p->avg_energy_wh, p->avg_travel_time_s, p->hc_energy_wh, p->max_speed, p->leaders);
    fmt::print(out, "ours:                 average energy {:.2f} Wh/veh, average travel time {:.2f} s/veh, HC {:.1f} Wh\n",
               r.avg_energy_wh(), r.avg_travel_time_s(), hc);
    fmt::print(out, "note: the paper's absolute Wh are ~10x its own model's (as if each 1 m step were 1 s); "
                    "compare the relative I->II changes (paper: energy {:+.1f} %, time {:+.1f} %).\n",
               kPaperEnergyChangePct, kPaperTimeChangePct);
  }
}

}  // namespace gw::sim
