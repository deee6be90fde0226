#include "sim_host/scenario/scenario_loader.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "firmware/planner/planner_config.hpp"
#include "sim_host/scenario/gain_presets.hpp"
#include "sim_host/scenario/toml_reader.hpp"
#include "sim_host/scenario/traffic_loader.hpp"

#ifndef GREENWAVE_DEFAULT_SCENARIO_DIR
#define GREENWAVE_DEFAULT_SCENARIO_DIR "sim_host/scenarios"
#endif

namespace gw::sim {

namespace {

constexpr double kKmhToMps = 1.0 / 3.6;

void read_route(const TomlTableReader& r, Scenario& s) {
  s.route.length_m = r.number("length_m");
  r.require(s.route.length_m > 0.0, "length_m", "must be > 0");
  s.route.step_m = r.number("ds_m");
  r.require(s.route.step_m > 0.0 && s.route.step_m <= s.route.length_m, "ds_m", "must be in (0, length_m]");
  s.route.speed_limit_mps = r.number("speed_limit_kmh") * kKmhToMps;
  r.require(s.route.speed_limit_mps > 0.0, "speed_limit_kmh", "must be > 0");
  s.route.grade_rad = r.number_or("grade_rad", 0.0);
  r.require(std::abs(s.route.grade_rad) < 0.3, "grade_rad", "must be within ±0.3 rad");
  s.route.t_max_s = r.number("t_max_s");
  r.require(s.route.t_max_s > 0.0, "t_max_s", "must be > 0");
  r.reject_unknown_keys();
}

void read_lights(const TomlTableReader& root, Scenario& s) {
  const auto& arr = root.array("lights");
  if (arr.size() > static_cast<std::size_t>(gw::fw::kMaxLights))
    root.fail_at(arr, "lights", fmt::format("{} lights, but an ECU holds at most {} (kMaxLights)", arr.size(), gw::fw::kMaxLights));
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const auto* t = arr[i].as_table();
    const std::string key = fmt::format("lights[{}]", i);
    if (!t) root.fail_at(arr[i], key, "expected a table with position_m, green_s, red_s");
    TomlTableReader r(*t, root.source(), key);
    gw::model::SignalTiming l;
    l.position_m = r.number("position_m");
    r.require(l.position_m > 0.0 && l.position_m < s.route.length_m, "position_m",
              fmt::format("light must lie inside the route (0, {} m)", s.route.length_m));
    l.green_s = r.number("green_s");
    r.require(l.green_s > 0.0, "green_s", "duration must be > 0");
    l.red_s = r.number("red_s");
    r.require(l.red_s >= 0.0, "red_s", "duration must be ≥ 0");
    l.offset_s = r.number_or("offset_s", 0.0);
    r.reject_unknown_keys();
    if (!s.lights.empty() && l.position_m <= s.lights.back().position_m)
      r.fail("position_m", "lights must be listed in increasing position");
    s.lights.push_back(l);
  }
}

void read_weights(const TomlTableReader& r, Scenario& s) {
  s.weights.alpha = r.number("alpha");
  s.weights.beta = r.number("beta");
  s.weights.gamma = r.number("gamma");
  s.weights.red_penalty = r.number("red_penalty");
  for (const char* k : {"alpha", "beta", "gamma", "red_penalty"})
    r.require(r.number(k) >= 0.0, k, "weight must be ≥ 0");
  s.weights.v_des_mps = r.number("v_des_kmh") * kKmhToMps;
  r.require(s.weights.v_des_mps > 0.0 && s.weights.v_des_mps <= s.route.speed_limit_mps, "v_des_kmh",
            "must be in (0, speed_limit_kmh]");
  r.reject_unknown_keys();
}

void read_planner(const TomlTableReader& r, Scenario& s) {
  s.planner.velocity_step_mps = r.number("velocity_step_mps");
  r.require(s.planner.velocity_step_mps > 0.0 && s.planner.velocity_step_mps <= 1.0, "velocity_step_mps",
            "must be in (0, 1] m/s");
  s.planner.time_bucket_s = r.number("departure_time_bucket_s");
  r.require(s.planner.time_bucket_s > 0.0, "departure_time_bucket_s", "must be > 0");
  s.planner.green_margin_s = r.number("green_margin_s");
  r.require(s.planner.green_margin_s >= 0.0, "green_margin_s", "must be ≥ 0");
  r.reject_unknown_keys();
}

void read_cacc(const TomlTableReader& r, Scenario& s) {
  const std::string preset = r.string("gains");
  if (preset == "custom") {
    s.cacc.gains = {r.number("kp"), r.number("kd"), r.number("ka")};
  } else if (const auto* g = find_gain_preset(preset)) {
    s.cacc.gains = *g;
  } else {
    r.fail("gains", fmt::format("unknown preset '{}' (expected {} or \"custom\")", preset, gain_preset_names()));
  }
  s.cacc.headway_s = r.number("headway_s");
  r.require(s.cacc.headway_s > 0.0, "headway_s", "must be > 0");
  s.cacc.standstill_m = r.number("standstill_m");
  r.require(s.cacc.standstill_m >= 0.0, "standstill_m", "must be ≥ 0");
  s.cacc.acc_headway_s = r.number("acc_headway_s");
  r.require(s.cacc.acc_headway_s >= s.cacc.headway_s, "acc_headway_s", "must be ≥ headway_s");
  s.cacc.beacon_hold_s = r.number("beacon_hold_s");
  s.cacc.beacon_timeout_s = r.number("beacon_timeout_s");
  r.require(s.cacc.beacon_hold_s > 0.0 && s.cacc.beacon_timeout_s >= s.cacc.beacon_hold_s, "beacon_timeout_s",
            "need 0 < beacon_hold_s ≤ beacon_timeout_s");
  r.reject_unknown_keys();
}

void read_rates(const TomlTableReader& r, Scenario& s) {
  s.rates.control_period_s = r.number("control_period_ms") / 1000.0;
  r.require(s.rates.control_period_s > 0.0, "control_period_ms", "must be > 0");
  s.rates.spat_hz = r.number("spat_hz");
  r.require(s.rates.spat_hz > 0.0, "spat_hz", "must be > 0");
  s.rates.v2v_hz = r.number("v2v_hz");
  r.require(s.rates.v2v_hz > 0.0 && s.rates.v2v_hz <= 1.0 / s.rates.control_period_s + 1e-9, "v2v_hz",
            "must be in (0, control rate]");
  s.rates.plant_substeps = r.number("plant_substeps");
  r.require(s.rates.plant_substeps >= 1.0 && s.rates.plant_substeps == static_cast<int>(s.rates.plant_substeps),
            "plant_substeps", "must be an integer ≥ 1");
  r.reject_unknown_keys();
}

gw::model::VehicleParams read_vehicle_class(const TomlTableReader& r, const std::string& name) {
  gw::model::VehicleParams p;
  p.vehicle_class = name == "heavy" ? gw::model::VehicleClass::heavy : gw::model::VehicleClass::light;
  auto positive = [&](const char* key) {
    const double v = r.number(key);
    r.require(v > 0.0, key, "must be > 0");
    return v;
  };
  p.mass_kg = positive("mass_kg");
  p.drag_coefficient = positive("drag_coefficient");
  p.frontal_area_m2 = positive("frontal_area_m2");
  p.rolling_coeff = r.number("rolling_coeff");
  r.require(p.rolling_coeff >= 0.0, "rolling_coeff", "must be ≥ 0");
  p.air_density = positive("air_density");
  p.gear_ratio = positive("gear_ratio");
  p.wheel_radius_m = positive("wheel_radius_m");
  p.driveline_eff = r.number("driveline_eff");
  r.require(p.driveline_eff > 0.0 && p.driveline_eff <= 1.0, "driveline_eff", "must be in (0, 1]");
  p.accel_max_mps2 = positive("accel_max_mps2");
  p.accel_min_mps2 = r.number("accel_min_mps2");
  r.require(p.accel_min_mps2 < 0.0, "accel_min_mps2", "must be < 0");
  p.length_m = positive("length_m");
  p.driveline_lag_s = positive("driveline_lag_s");
  const auto m = r.sub("motor");
  p.motor.copper_k_c = m.number("copper_k_c");
  p.motor.iron_k_i = m.number("iron_k_i");
  p.motor.windage_k_w = m.number("windage_k_w");
  p.motor.constant_c_w = m.number("constant_c_w");
  for (const char* k : {"copper_k_c", "iron_k_i", "windage_k_w", "constant_c_w"})
    m.require(m.number(k) >= 0.0, k, "loss coefficient must be ≥ 0");
  p.motor.torque_max_nm = m.number("torque_max_nm");
  m.require(p.motor.torque_max_nm > 0.0, "torque_max_nm", "must be > 0");
  p.motor.speed_max_radps = m.number("speed_max_radps");
  m.require(p.motor.speed_max_radps > 0.0, "speed_max_radps", "must be > 0");
  m.reject_unknown_keys();
  r.reject_unknown_keys();
  return p;
}

void read_classes_and_platoon(const TomlTableReader& root, Scenario& s) {
  const auto classes = root.sub("vehicle_classes");
  for (const auto& [k, v] : classes.raw()) {
    const std::string name(k.str());
    const auto r = classes.sub(name);
    s.classes.push_back({name, read_vehicle_class(r, name)});
  }
  classes.reject_unknown_keys();
  if (s.classes.empty()) classes.fail("vehicle_classes", "at least one vehicle class is required");

  const auto p = root.sub("platoon");
  const auto& order = p.array("order");
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto name = order[i].value_exact<std::string>();
    const std::string key = fmt::format("order[{}]", i);
    if (!name) p.fail_at(order[i], key, "expected a vehicle class name (string)");
    auto it = std::find_if(s.classes.begin(), s.classes.end(), [&](const auto& c) { return c.name == *name; });
    if (it == s.classes.end()) p.fail_at(order[i], key, fmt::format("unknown vehicle class '{}'", *name));
    s.platoon.push_back(static_cast<int>(it - s.classes.begin()));
  }
  p.require(!s.platoon.empty(), "order", "the platoon needs at least one vehicle");
  s.initial_spacing_extra_m = p.number_or("initial_spacing_extra_m", 0.0);
  p.require(s.initial_spacing_extra_m >= 0.0, "initial_spacing_extra_m", "must be ≥ 0");
  p.reject_unknown_keys();
}

// t_max_s must leave at least the fastest trip any vehicle of the platoon can make: from
// rest at its accel_max_mps2 up to the speed limit, then at the limit to the route end
// (constant-acceleration kinematics). Below that the DP can only answer "infeasible".
void check_trip_time(const Scenario& s, const TomlTableReader& route) {
  const double v = s.route.speed_limit_mps, length = s.route.length_m;
  double slowest = 0.0;
  std::string which;
  for (int c : s.platoon) {
    const auto& cls = s.classes[static_cast<std::size_t>(c)];
    const double a = cls.params.accel_max_mps2;
    const double t = length >= v * v / (2.0 * a) ? v / a + (length - v * v / (2.0 * a)) / v : std::sqrt(2.0 * length / a);
    if (t > slowest) slowest = t, which = cls.name;
  }
  route.require(s.route.t_max_s >= slowest, "t_max_s",
                fmt::format("{} s is shorter than the fastest possible trip, {:.1f} s ({} m from rest at the "
                            "accel_max_mps2 of class '{}', then at speed_limit_kmh)",
                            s.route.t_max_s, slowest, length, which));
}

}  // namespace

Scenario parse_scenario(const std::string& toml_text, const std::string& source_name) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(fmt::format("{}:{}: TOML syntax error: {}", source_name, e.source().begin.line,
                                    std::string(e.description())));
  }
  TomlTableReader root(doc, source_name, "");
  Scenario s;
  s.source_path = source_name;
  {
    const auto r = root.sub("scenario");
    s.name = r.string("name");
    s.description = r.string_or("description", "");
    r.reject_unknown_keys();
  }
  read_route(root.sub("route"), s);
  read_lights(root, s);
  read_weights(root.sub("weights"), s);
  read_planner(root.sub("planner"), s);
  read_cacc(root.sub("cacc"), s);
  read_rates(root.sub("rates"), s);
  for (std::size_t i = 0; i < s.lights.size(); ++i)
    if (2.0 * s.planner.green_margin_s >= s.lights[i].green_s)
      throw ScenarioError(fmt::format("{}: planner.green_margin_s: {} s leaves no usable green at light {} ({} s green)",
                                      source_name, s.planner.green_margin_s, i + 1, s.lights[i].green_s));
  {
    const auto r = root.sub("strategy");
    s.strategy.condition2_min_avg_motor_eff = r.number("condition2_min_avg_motor_eff");
    r.require(s.strategy.condition2_min_avg_motor_eff >= 0.0 && s.strategy.condition2_min_avg_motor_eff < 1.0,
              "condition2_min_avg_motor_eff", "must be in [0, 1)");
    const std::string plan = r.string_or("leader_plan", "paper");
    if (plan == "platoon") s.strategy.platoon_leader = true;
    else if (plan != "paper") r.fail("leader_plan", fmt::format("unknown leader plan '{}' (expected \"paper\" or \"platoon\")", plan));
    r.reject_unknown_keys();
  }
  {
    const auto r = root.sub("energy");
    const std::string recup = r.string("recuperation");
    if (recup == "fiori2016") s.recuperation = gw::model::RecuperationModel::fiori2016;
    else if (recup == "paper-literal") s.recuperation = gw::model::RecuperationModel::paper_literal;
    else r.fail("recuperation", fmt::format("unknown model '{}' (expected \"fiori2016\" or \"paper-literal\")", recup));
    r.reject_unknown_keys();
  }
  read_classes_and_platoon(root, s);
  check_trip_time(s, root.sub("route"));
  if (root.has("bus")) {
    const auto r = root.sub("bus");
    const std::string t = r.string_or("plan_transfer", "classic");
    if (t == "fd") s.plan_fd = true;
    else if (t != "classic")
      r.fail("plan_transfer", fmt::format("unknown plan transfer '{}' (expected \"classic\" or \"fd\")", t));
    s.bus_section = true;
    r.reject_unknown_keys();
  }
  read_traffic(root, s);
  // The key file after the scenario's own values: their errors are reported first.
  if (root.has("secoc")) {
    const auto r = root.sub("secoc");
    std::filesystem::path file = r.string("key_file");
    if (file.is_relative()) file = std::filesystem::path(source_name).parent_path() / file;
    try {
      s.secoc_keys = load_secoc_keys(file.string());
    } catch (const ScenarioError& e) {
      r.fail("key_file", e.what());
    }
    if (!s.secoc_keys.keys.count("spat")) r.fail("key_file", fmt::format("{} has no key 'spat' (the traffic lights)", file.string()));
    for (std::size_t i = 0; i < s.platoon.size(); ++i) {
      const std::string name = secoc_ecu_key_name(static_cast<int>(i));
      if (!s.secoc_keys.keys.count(name))
        r.fail("key_file", fmt::format("{} has no key '{}' for vehicle {}", file.string(), name, i + 1));
    }
    s.secoc = true;
    r.reject_unknown_keys();
  }
  root.reject_unknown_keys();

  return s;
}

std::string scenario_directory() {
  if (const char* env = std::getenv("GREENWAVE_SCENARIO_DIR")) return env;
  return GREENWAVE_DEFAULT_SCENARIO_DIR;
}

Scenario load_scenario(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  fs::path path(name_or_path);
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw ScenarioError(fmt::format("{}: is a directory, not a scenario file (give a .toml file or a bundled name; "
                                    "bundled scenarios live in {})",
                                    name_or_path, scenario_directory()));
  if (!fs::exists(path, ec)) {
    const fs::path bundled = fs::path(scenario_directory()) / (name_or_path + ".toml");
    if (path.extension() == ".toml" || !fs::exists(bundled))
      throw ScenarioError(fmt::format("{}: no such scenario file (bundled scenarios live in {})", name_or_path,
                                      scenario_directory()));
    path = bundled;
  }
  std::ifstream in(path);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open", path.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path.string());
}

std::string bus_section_refusal(const Scenario& s, const std::string& where) {
  if (!s.bus_section) return {};
  return fmt::format("{}: [bus] plan_transfer chooses the frames of the plan hops on a bus; it does not apply to {}",
                     s.source_path, where);
}

}  // namespace gw::sim
