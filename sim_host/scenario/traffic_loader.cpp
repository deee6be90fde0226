#include "sim_host/scenario/traffic_loader.hpp"

#include <cmath>

#include <fmt/format.h>

namespace gw::sim {

namespace {

constexpr double kKmhToMps = 1.0 / 3.6;

void read_side_streets(const TomlTableReader& r, Scenario& s) {
  auto& t = s.traffic.side_streets;
  t.enabled = true;
  t.flow_veh_per_h = r.number_or("flow_veh_per_h", kSideStreetFlowVehPerH);
  r.require(t.flow_veh_per_h > 0.0 && t.flow_veh_per_h <= kSideStreetMaxFlowVehPerH, "flow_veh_per_h",
            fmt::format("must be in (0, {}] vehicles per hour", kSideStreetMaxFlowVehPerH));
  t.length_m = r.number_or("length_m", kSideStreetLengthM);
  r.require(t.length_m >= 20.0, "length_m", "must be ≥ 20 m (room for a queue)");
  t.speed_mps = r.number_or("speed_kmh", kSideStreetSpeedKmh) * kKmhToMps;
  r.require(t.speed_mps > 0.0, "speed_kmh", "must be > 0");
  t.yellow_s = r.number_or("yellow_s", kSideStreetYellowS);
  r.require(t.yellow_s >= 0.0, "yellow_s", "must be ≥ 0");
  t.all_red_s = r.number_or("all_red_s", kSideStreetAllRedS);
  r.require(t.all_red_s >= 0.0, "all_red_s", "must be ≥ 0");
  for (std::size_t j = 0; j < s.lights.size(); ++j)
    r.require(t.yellow_s + t.all_red_s < s.lights[j].red_s, "yellow_s",
              fmt::format("yellow_s + all_red_s = {} s leaves the cross street no green inside light {}'s {} s red",
                          t.yellow_s + t.all_red_s, j + 1, s.lights[j].red_s));
  r.reject_unknown_keys();
}

void read_slow_vehicle(const TomlTableReader& r, Scenario& s) {
  auto& t = s.traffic.slow_vehicle;
  t.enabled = true;
  t.speed_mps = r.number_or("speed_kmh", kSlowVehicleSpeedKmh) * kKmhToMps;
  r.require(t.speed_mps > 0.0 && t.speed_mps < s.route.speed_limit_mps, "speed_kmh",
            fmt::format("must be in (0, {:.0f}) km/h (below the route's speed limit)", s.route.speed_limit_mps / kKmhToMps));
  t.gap_m = r.number_or("gap_m", kSlowVehicleGapM);
  r.require(t.gap_m >= 1.0 && t.gap_m < s.route.length_m, "gap_m",
            fmt::format("must be in [1, {}) m (ahead of the leader, on the route)", s.route.length_m));
  t.length_m = r.number_or("length_m", kTrafficCarLengthM);
  r.require(t.length_m > 0.0, "length_m", "must be > 0");
  r.reject_unknown_keys();
}

void read_cut_in(const TomlTableReader& r, Scenario& s) {
  auto& t = s.traffic.cut_in;
  t.enabled = true;
  const double k = r.number("after_vehicle");
  const int n = static_cast<int>(s.platoon.size());
  r.require(k == std::floor(k) && k >= 1.0 && k <= n - 1, "after_vehicle",
            n < 2 ? std::string("a cut-in needs a platoon of at least two vehicles")
                  : fmt::format("must be an integer in [1, {}] (the vehicle it cuts in behind)", n - 1));
  t.after_vehicle = static_cast<int>(k);
  t.time_s = r.number_or("time_s", kCutInTimeS);
  r.require(t.time_s > 0.0 && t.time_s < s.route.t_max_s, "time_s", fmt::format("must be in (0, {}) s (t_max_s)", s.route.t_max_s));
  t.length_m = r.number_or("length_m", kTrafficCarLengthM);
  r.require(t.length_m > 0.0, "length_m", "must be > 0");
  r.reject_unknown_keys();
}

}  // namespace

void read_traffic(const TomlTableReader& root, Scenario& s) {
  if (!root.has("traffic")) return;
  const auto r = root.sub("traffic");
  if (r.has("side_streets")) read_side_streets(r.sub("side_streets"), s);
  if (r.has("slow_vehicle")) read_slow_vehicle(r.sub("slow_vehicle"), s);
  if (r.has("cut_in")) read_cut_in(r.sub("cut_in"), s);
  r.reject_unknown_keys();
  if (!s.traffic.any()) r.fail("traffic", "no traffic kind given (side_streets, slow_vehicle, cut_in)");
}

}  // namespace gw::sim
