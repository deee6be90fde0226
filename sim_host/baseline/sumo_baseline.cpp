#include "sim_host/baseline/sumo_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include "firmware/model/energy_model.hpp"
#include "sim_host/baseline/sumo_yellow.hpp"
#include "sim_host/world/platoon_layout.hpp"
#include "sim_host/world/sumo_corridor.hpp"
#include "sim_host/world/sumo_plant.hpp"
#include "sim_host/world/world.hpp"

namespace gw::sim {

namespace {

using libsumo::Simulation;
using libsumo::TrafficLight;
using libsumo::Vehicle;

// A scenario light and SUMO's signal on the route agree when their stop lines are this close.
constexpr double kLightPositionToleranceM = 1.0;
// How far ahead the radar reading looks (as the SUMO plant's).
constexpr double kRadarLookaheadM = 5000.0;

std::string leader_type(const VehicleClassConfig& c) { return "gw_krauss_" + c.name; }
std::string follower_type(const VehicleClassConfig& c) { return "gw_cacc_" + c.name; }

// One vType per class and role: a Krauss leader and a CACC follower, with the class's
// length, acceleration and deceleration limits and the scenario's spacing policy.
std::string vehicle_types_xml(const Scenario& s) {
  std::string x = "<additional>\n";
  for (const auto& c : s.classes) {
    const auto& p = c.params;
    const std::string common = fmt::format(
        "length=\"{:.3f}\" accel=\"{:.3f}\" decel=\"{:.3f}\" emergencyDecel=\"{:.3f}\" minGap=\"{:.3f}\" "
        "speedFactor=\"1\" speedDev=\"0\" maxSpeed=\"{:.4f}\"",
        p.length_m, p.accel_max_mps2, -p.accel_min_mps2, std::max(9.0, -p.accel_min_mps2), s.cacc.standstill_m,
        s.route.speed_limit_mps);
    x += fmt::format("  <vType id=\"{}\" carFollowModel=\"Krauss\" sigma=\"{}\" tau=\"{}\" {}/>\n", leader_type(c),
                     kBaselineKraussSigma, kBaselineKraussTauS, common);
    x += fmt::format("  <vType id=\"{}\" carFollowModel=\"CACC\" tau=\"{:.3f}\" headwayTimeACC=\"{:.3f}\" {}/>\n",
                     follower_type(c), s.cacc.headway_s, s.cacc.headway_s, common);
  }
  return x + "</additional>\n";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  f.flush();
  if (!f) throw SumoError(fmt::format("cannot write {}", path));
}

// What SUMO did to one vehicle beyond its driver's limits over the run.
struct Excess {
  struct Stop {
    double t_s, from_mps, to_mps;  // when, and the speed before and after that step
  };
  std::vector<Stop> emergency_stops;  // SUMO's emergency stops
  // Steps braking harder than the class's decel (SUMO's emergency braking), the stops aside.
  double hard_braking_s = 0.0, hard_braking_from_s = 0.0, hard_braking_max_mps2 = 0.0;
  // Steps accelerating harder than the class's accel.
  double over_accel_s = 0.0, over_accel_from_s = 0.0, over_accel_max_mps2 = 0.0;
};

// The vehicle's row note: each thing SUMO did beyond the driver's limits, with its times.
std::string excess_note(const Excess& e, const gw::model::VehicleParams& p, double dt) {
  std::vector<std::string> parts;
  for (const auto& st : e.emergency_stops)
    parts.push_back(fmt::format("SUMO emergency stop at {:.2f} s ({:.2f} → {:.2f} m/s in one {:.0f} ms step: |a| {:.2f} m/s²)",
                                st.t_s, st.from_mps, st.to_mps, dt * 1000.0, (st.from_mps - st.to_mps) / dt));
  if (e.hard_braking_s > 0.0)
    parts.push_back(fmt::format("SUMO emergency braking beyond the class's {:.2f} m/s²: up to {:.2f} m/s², {:.2f} s from "
                                "{:.2f} s",
                                -p.accel_min_mps2, e.hard_braking_max_mps2, e.hard_braking_s, e.hard_braking_from_s));
  if (e.over_accel_s > 0.0)
    parts.push_back(fmt::format("accelerating beyond the class's {:.2f} m/s²: up to {:.2f} m/s², {:.2f} s from {:.2f} s",
                                p.accel_max_mps2, e.over_accel_max_mps2, e.over_accel_s, e.over_accel_from_s));
  std::string out;
  for (const auto& x : parts) out += (out.empty() ? "" : "; ") + x;
  return out;
}

// The platoon inside embedded SUMO (libsumo), driven by SUMO's own car-following models: the
// World's commands are not applied. After each SUMO step the plant asks command(i) of every
// vehicle only so that the run records it (the baseline's runner answers with the vehicle's
// acceleration over that step: SUMO's drivers have no driveline lag).
class SumoDriverPlant final : public Plant {
 public:
  SumoDriverPlant(const Scenario& s, const SumoBaselineOptions& o)
      : s_(s), dt_(s.rates.control_period_s), yellow_s_(baseline_yellow_s(s, o)) {
    if (const std::string e = yellow_refusal(s, yellow_s_); !e.empty()) throw SumoError(e);
    try {
      start(o);
      insert();
      check_lights();
    } catch (const SumoError&) {
      close();
      throw;
    } catch (const std::exception& e) {
      close();
      throw SumoError(fmt::format("SUMO (baseline): {}", e.what()));
    }
  }
  ~SumoDriverPlant() override { close(); }

  std::size_t size() const override { return ids_.size(); }
  const PlantState& state(std::size_t i) const override { return x_[i]; }
  const gw::model::EnergyAccount& energy(std::size_t i) const override { return energy_[i]; }
  gw::model::SignalTiming light(std::size_t j, double) const override { return s_.lights[j]; }
  std::size_t light_count() const override { return s_.lights.size(); }
  int plant_collisions() const override { return collisions_; }
  std::string name() const override { return "sumo-baseline"; }
  // What SUMO did to vehicle i beyond its class's limits: emergency stops (a stop SUMO
  // enforces, for a red or a vehicle ahead, at more than the type's emergency deceleration)
  // and steps beyond its deceleration or acceleration.
  const Excess& excess(std::size_t i) const { return excess_[i]; }

  RadarReading radar(std::size_t i) const override {
    if (!present_[i]) return {};
    const auto [who, dist] = Vehicle::getLeader(ids_[i], kRadarLookaheadM);
    if (who.empty()) return {};
    return {true, dist + Vehicle::getMinGap(ids_[i]), Vehicle::getSpeed(who) - x_[i].v_mps};
  }

  void step(CommandFn command) override {
    before_ = x_;
    try {
      Simulation::step();
      collisions_ += static_cast<int>(Simulation::getCollidingVehiclesNumber());
      stopped_now_.assign(ids_.size(), false);
      for (const auto& id : Simulation::getEmergencyStoppingVehiclesIDList()) {
        const auto it = std::find(ids_.begin(), ids_.end(), id);
        if (it != ids_.end()) stopped_now_[static_cast<std::size_t>(it - ids_.begin())] = true;
      }
      read_state();
      record_excess(Simulation::getTime() - t0_);
    } catch (const std::exception& e) {
      throw SumoError(fmt::format("SUMO (baseline) at t = {:.2f} s: {}", Simulation::getTime() - t0_, e.what()));
    }
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      (void)command(i);
      // greenwave's energy model on SUMO's step (paper eq. 1–4): midpoint speed and the mean
      // acceleration over the step, as the SUMO plant computes it.
      const double v_mid = 0.5 * (before_[i].v_mps + x_[i].v_mps);
      if (v_mid > 0.0)
        energy_[i].add(gw::model::step_energy(s_.vehicle(static_cast<int>(i)), maps_[i], v_mid, x_[i].a_mps2, dt_,
                                              s_.route.grade_rad, s_.recuperation));
    }
  }

 private:
  void close() {
    if (!open_) return;
    open_ = false;
    try {
      Simulation::close();
    } catch (const std::exception&) {
    }
  }

  void start(const SumoBaselineOptions& o) {
    // The corridor's signal programs start one step late: the vehicles are inserted in a first
    // step, after which SUMO's clock runs one control period ahead of greenwave's.
    const std::string cfg = write_sumo_corridor(s_, o.work_dir, dt_, yellow_s_);
    const std::string types = o.work_dir + "/baseline.types.xml";
    write_file(types, vehicle_types_xml(s_));
    // As the SUMO plant: the control period as step, ballistic position updates, no teleports,
    // collisions reported (and counted) rather than resolved.
    std::vector<std::string> args = {"sumo", "-c", cfg, "--additional-files", types, "--step-length",
                                     fmt::format("{}", dt_), "--step-method.ballistic", "true", "--time-to-teleport",
                                     "-1", "--collision.action", "warn", "--collision.check-junctions", "true",
                                     "--xml-validation", "never", "--no-step-log", "true",
                                     "--begin", "0", "--log", o.work_dir + "/sumo.log"};
    Simulation::start(args);
    open_ = true;
  }

  void insert() {
    const auto pos = initial_positions(s_);
    const double start_s = sumo_route_start_s(s_);
    const std::size_t n = s_.platoon.size();
    excess_.resize(n);
    stopped_now_.assign(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& cls = s_.classes[static_cast<std::size_t>(s_.platoon[i])];
      ids_.push_back(fmt::format("gw{:02}", i + 1));
      Vehicle::add(ids_.back(), "platoon", i == 0 ? leader_type(cls) : follower_type(cls), "now", "0",
                   fmt::format("{:.3f}", pos[i] - start_s), "0");
      Vehicle::setLaneChangeMode(ids_.back(), 0);
      maps_.emplace_back(cls.params.motor);
    }
    Simulation::step();
    const auto present = Vehicle::getIDList();
    for (std::size_t i = 0; i < n; ++i)
      if (std::find(present.begin(), present.end(), ids_[i]) == present.end())
        throw SumoError(fmt::format("SUMO did not insert vehicle {} at {:.2f} m (occupied, or the corridor is shorter "
                                    "than the queued platoon)",
                                    i + 1, pos[i]));
    t0_ = Simulation::getTime();
    x_.resize(n);
    energy_.resize(n);
    present_.assign(n, true);
    s0_.resize(n);
    for (std::size_t i = 0; i < n; ++i) s0_[i] = pos[i] - Vehicle::getDistance(ids_[i]);
    read_state();
    inserted_ = true;
  }

  // Whether SUMO's signal `id` lets link `link` go now — green or yellow, which is the
  // scenario's green — and how long until that changes, from its program. SUMO applies a
  // switch due now at the start of the next step, so one due within half a step is taken as done.
  std::pair<bool, double> go_window(const std::string& id, int link) const {
    const std::string program = TrafficLight::getProgram(id);
    std::vector<double> duration;
    std::vector<bool> go;
    for (const auto& logic : TrafficLight::getAllProgramLogics(id)) {
      if (logic.programID != program) continue;
      for (const auto& ph : logic.phases) {
        const char c = static_cast<std::size_t>(link) < ph->state.size() ? ph->state[static_cast<std::size_t>(link)] : 'r';
        duration.push_back(ph->duration);
        go.push_back(c == 'G' || c == 'g' || c == 'y');
      }
    }
    if (duration.empty()) throw SumoError(fmt::format("SUMO's signal '{}' has no program '{}'", id, program));
    const std::size_t n = duration.size();
    std::size_t p = static_cast<std::size_t>(TrafficLight::getPhase(id)) % n;
    double ttc = TrafficLight::getNextSwitch(id) - Simulation::getTime();
    if (ttc < 0.5 * dt_) {
      p = (p + 1) % n;
      ttc += duration[p];
    }
    for (std::size_t q = (p + 1) % n, k = 0; k < n && go[q] == go[p]; q = (q + 1) % n, ++k) ttc += duration[q];
    return {go[p], ttc};
  }

  // The metrics judge red crossings by the scenario's lights: the corridor's signals ahead of
  // the first vehicle must be those, in place and phase at release (green and yellow together
  // the scenario's green).
  void check_lights() {
    const auto next = Vehicle::getNextTLS(ids_[0]);
    if (next.size() != s_.lights.size())
      throw SumoError(fmt::format("the corridor has {} traffic light(s) ahead of vehicle 1, the scenario {}", next.size(),
                                  s_.lights.size()));
    for (std::size_t j = 0; j < next.size(); ++j) {
      const auto& want = s_.lights[j];
      const double at = x_[0].s_m + next[j].dist;
      const auto [green_now, ttc] = go_window(next[j].id, next[j].tlIndex);
      if (std::abs(at - want.position_m) > kLightPositionToleranceM || green_now != want.is_green(0.0) ||
          std::abs(ttc - want.time_to_change(0.0)) > 0.5 * dt_)
        throw SumoError(fmt::format("SUMO's signal '{}' is at {:.2f} m, {} for {:.2f} s at release; the scenario's "
                                    "light {} is at {:.2f} m, {} for {:.2f} s",
                                    next[j].id, at, green_now ? "green" : "red", ttc, j + 1, want.position_m,
                                    want.is_green(0.0) ? "green" : "red", want.time_to_change(0.0)));
    }
  }

  void read_state() {
    const auto present = Vehicle::getIDList();
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      if (!present_[i]) continue;
      if (std::find(present.begin(), present.end(), ids_[i]) == present.end()) {
        present_[i] = false;  // left the network at the end of the exit: held where it was last seen
        x_[i].v_mps = 0.0;
        x_[i].a_mps2 = 0.0;
        continue;
      }
      // The step's acceleration is its speed change over the step (SUMO's getAcceleration is the
      // driver's chosen value, which an emergency stop SUMO enforces afterwards does not show).
      const double v = Vehicle::getSpeed(ids_[i]);
      x_[i] = {s0_[i] + Vehicle::getDistance(ids_[i]), v, inserted_ ? (v - x_[i].v_mps) / dt_ : 0.0};
    }
  }

  // The step just taken (ending at t_s) against each vehicle's class limits.
  void record_excess(double t_s) {
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      const auto& p = s_.vehicle(static_cast<int>(i));
      auto& e = excess_[i];
      const double a = x_[i].a_mps2;
      if (stopped_now_[i]) {
        e.emergency_stops.push_back({t_s, before_[i].v_mps, x_[i].v_mps});
      } else if (a < p.accel_min_mps2 - kBaselineLimitToleranceMps2) {
        if (e.hard_braking_s == 0.0) e.hard_braking_from_s = t_s - dt_;
        e.hard_braking_s += dt_;
        e.hard_braking_max_mps2 = std::max(e.hard_braking_max_mps2, -a);
      } else if (a > p.accel_max_mps2 + kBaselineLimitToleranceMps2) {
        if (e.over_accel_s == 0.0) e.over_accel_from_s = t_s - dt_;
        e.over_accel_s += dt_;
        e.over_accel_max_mps2 = std::max(e.over_accel_max_mps2, a);
      }
    }
  }

  const Scenario& s_;
  double dt_;
  double yellow_s_;
  bool open_ = false;
  bool inserted_ = false;
  double t0_ = 0.0;  // SUMO time at greenwave's t = 0
  std::vector<std::string> ids_;
  std::vector<double> s0_;
  std::vector<gw::model::MotorMap> maps_;
  std::vector<PlantState> x_, before_;
  std::vector<gw::model::EnergyAccount> energy_;
  std::vector<bool> present_;
  int collisions_ = 0;
  std::vector<Excess> excess_;
  std::vector<bool> stopped_now_;  // SUMO emergency-stopped the vehicle in the step just taken
};

}  // namespace

double baseline_yellow_s(const Scenario& s, const SumoBaselineOptions& o) {
  return o.yellow_s ? *o.yellow_s : sumo_default_yellow_s(s.route.speed_limit_mps);
}

RunResult run_sumo_baseline(const Scenario& s, const SumoBaselineOptions& o) {
  auto owned = std::make_unique<SumoDriverPlant>(s, o);
  const SumoDriverPlant& plant = *owned;
  World world(s, std::move(owned),
              fmt::format("BASELINE SUMO drivers (Krauss leader at the speed limit, SUMO CACC followers, {:g} s yellow; "
                          "no eco-driving)",
                          baseline_yellow_s(s, o)));
  const double tick = s.rates.control_period_s;
  const auto ticks = static_cast<long>(std::ceil(s.route.t_max_s / tick));
  // What the run records as vehicle i's command: its acceleration over the step just taken.
  auto chosen = [&](std::size_t i) { return world.state(i).a_mps2; };
  for (long k = 0; k < ticks; ++k) {
    world.step(k, CommandFn(chosen));
    if (world.all_finished()) break;
  }
  RunResult out = world.take_result();
  out.transport = "sumo";
  for (std::size_t i = 0; i < s.platoon.size(); ++i) {
    VehicleResult v;
    v.index = static_cast<int>(i) + 1;
    v.vehicle_class = s.classes[static_cast<std::size_t>(s.platoon[i])].name;
    v.role = i == 0 ? gw::fw::DriveMode::leader : gw::fw::DriveMode::follower;
    v.reason = i == 0 ? gw::fw::RoleReason::initial : gw::fw::RoleReason::none;
    v.follows = static_cast<int>(i);
    v.decision = i == 0 ? fmt::format("vehicle 1: SUMO Krauss driver at the speed limit ({:.1f} km/h)",
                                      s.route.speed_limit_mps * 3.6)
                        : fmt::format("vehicle {}: SUMO CACC behind vehicle {} (h = {} s, r = {} m)", i + 1, i,
                                      s.cacc.headway_s, s.cacc.standstill_m);
    v.note = excess_note(plant.excess(i), s.vehicle(static_cast<int>(i)), tick);
    world.finish(i, v);
    out.vehicles.push_back(v);
  }
  out.complete = world.all_finished();
  if (!out.complete)
    out.incomplete_reason = fmt::format("not every vehicle reached the route end within t_max = {} s", s.route.t_max_s);
  return out;
}

}  // namespace gw::sim
