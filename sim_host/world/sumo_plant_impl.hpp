// SumoPlantT<Api>: the SUMO plant on one of SUMO's two C++ clients, which share their API but
// not their namespace (libsumo:: embedded, libtraci:: over TraCI). Included by exactly one
// translation unit per client (sumo_plant_libsumo.cpp, sumo_plant_libtraci.cpp), after that
// client's header. See sumo_plant.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "firmware/model/energy_model.hpp"
#include "sim_host/world/platoon_layout.hpp"
#include "sim_host/world/sumo_corridor.hpp"
#include "sim_host/world/sumo_plant.hpp"
#include "sim_host/world/sumo_traffic_impl.hpp"

namespace gw::sim::sumo_detail {

// How far ahead the radar model looks for a target. As greenwave's own sensor model
// (host_frames.hpp), a target beyond the sensor's range is reported at the saturated maximum
// gap, not lost; only a lane with no vehicle this far ahead reads as "no target".
inline constexpr double kRadarLookaheadM = 5000.0;
// A scenario light and SUMO's signal on the route agree when their stop lines are this close.
inline constexpr double kLightPositionToleranceM = 1.0;

inline std::vector<std::string> common_sumo_args(double dt) {
  return {"--step-length", fmt::format("{}", dt), "--step-method.ballistic", "true", "--time-to-teleport", "-1",
          "--collision.action", "warn", "--collision.check-junctions", "true", "--xml-validation", "never",
          "--no-step-log", "true", "--no-warnings", "true", "--begin", "0"};
}

// One light as the platoon's link sees it in a SUMO program: per phase, whether it is green.
struct LinkProgram {
  std::string tls;
  int link = 0;
  double position_m = 0.0;
  std::vector<double> duration_s;
  std::vector<bool> green;
  double green_s = 0.0, red_s = 0.0;
};

template <class Api>
class SumoPlantT final : public Plant {
 public:
  SumoPlantT(const Scenario& s, const SumoPlantOptions& o) : s_(s), o_(o), dt_(s.rates.control_period_s) {
    try {
      start();
      insert();
      read_lights();
      read_state();
    } catch (const SumoError&) {
      close();
      throw;
    } catch (const std::exception& e) {
      close();
      throw SumoError(fmt::format("SUMO ({}): {}", name(), e.what()));
    }
  }
  ~SumoPlantT() override {
    if constexpr (Api::kRemote) {
      if (!o_.screenshot.empty() && o_.link == SumoPlantOptions::Link::gui && open_ && !shot_) {
        try {
          Api::GUI::screenshot("View #0", o_.screenshot);
          Api::Simulation::step();  // the screenshot is taken at the end of the next step
        } catch (const std::exception&) {
        }
      }
    }
    close();
  }

  std::size_t size() const override { return ids_.size(); }
  const PlantState& state(std::size_t i) const override { return x_[i]; }
  const gw::model::EnergyAccount& energy(std::size_t i) const override { return energy_[i]; }
  RadarReading radar(std::size_t i) const override { return radar_[i]; }
  gw::model::SignalTiming light(std::size_t j, double) const override { return timing_[j]; }
  std::size_t light_count() const override { return links_.size(); }
  int plant_collisions() const override { return collisions_; }
  std::vector<std::string> report() const override { return traffic_ ? traffic_->report() : std::vector<std::string>{}; }
  std::string name() const override {
    switch (o_.link) {
      case SumoPlantOptions::Link::libsumo: return "sumo";
      case SumoPlantOptions::Link::gui: return "sumo-gui";
      case SumoPlantOptions::Link::traci: break;
    }
    return fmt::format("traci:{}:{}", o_.host, o_.port);
  }

  void step(CommandFn command) override {
    const std::size_t n = ids_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = s_.vehicle(static_cast<int>(i));
      const double u = std::clamp(command(i), p.accel_min_mps2, p.accel_max_mps2);
      // Exact ZOH of v̇ = a, ȧ = (u − a)/τ over one period (paper eq. 8).
      const double tau = p.driveline_lag_s;
      const double e = std::exp(-dt_ / tau);
      const double a0 = lag_a_[i], v0 = x_[i].v_mps;
      double v1 = v0 + u * dt_ + (a0 - u) * tau * (1.0 - e);
      double a1 = u + (a0 - u) * e;
      if (v1 <= 0.0) {  // no reverse: stopped inside the period, held until traction
        v1 = 0.0;
        a1 = u > 0.0 ? std::max(a1, 0.0) : 0.0;
      }
      lag_a_[i] = a1;
      if (present_[i]) Api::Vehicle::setSpeed(ids_[i], v1);
    }
    before_ = x_;
    try {
      if (traffic_) traffic_->before_step(t_, x_, ids_);
      Api::Simulation::step();
      collisions_ += static_cast<int>(Api::Simulation::getCollidingVehiclesNumber());
      read_state();
      read_lights();
      if (traffic_) traffic_->after_step(t_, dt_, foreign_, foreign_gap_m_, timing_);
      if constexpr (Api::kRemote) timed_screenshot();
    } catch (const std::exception& e) {
      throw SumoError(fmt::format("SUMO ({}) at t = {:.2f} s: {}", name(), t_, e.what()));
    }
    for (std::size_t i = 0; i < n; ++i) {
      // greenwave's energy model on SUMO's step: midpoint speed, SUMO's mean acceleration.
      const double v_mid = 0.5 * (before_[i].v_mps + x_[i].v_mps);
      if (v_mid > 0.0)
        energy_[i].add(gw::model::step_energy(s_.vehicle(static_cast<int>(i)), maps_[i], v_mid, x_[i].a_mps2, dt_,
                                              s_.route.grade_rad, s_.recuperation));
    }
  }

 private:
  // --sumo-screenshot-at: the view centred on the platoon's middle vehicle, kSumoScreenshotViewM
  // across (at the window's aspect ratio), saved at the end of the next step.
  void timed_screenshot() {
    if constexpr (Api::kRemote) {
      if (shot_ || o_.screenshot.empty() || o_.screenshot_at_s < 0.0 || t_ < o_.screenshot_at_s) return;
      const auto p = Api::Vehicle::getPosition(ids_[ids_.size() / 2]);
      const double half_w = 0.5 * kSumoScreenshotViewM;
      const double half_h = half_w * kSumoGuiWindowHeight / kSumoGuiWindowWidth;
      Api::GUI::setBoundary("View #0", p.x - half_w, p.y - half_h, p.x + half_w, p.y + half_h);
      Api::GUI::screenshot("View #0", o_.screenshot);
      shot_ = true;
    }
  }

  void close() {
    if (!open_) return;
    open_ = false;
    try {
      Api::Simulation::close();
    } catch (const std::exception&) {
    }
  }

  void start() {
    std::vector<std::string> args;
    if (o_.link != SumoPlantOptions::Link::traci) {
      const std::string cfg = o_.sumo_cfg.empty() ? write_sumo_corridor(s_, o_.work_dir, dt_) : o_.sumo_cfg;
      args = {o_.link == SumoPlantOptions::Link::gui ? "sumo-gui" : "sumo", "-c", cfg};
      for (auto& a : common_sumo_args(dt_)) args.push_back(a);
      if (!o_.work_dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o_.work_dir, ec);
        if (ec) throw SumoError(fmt::format("cannot create {}: {}", o_.work_dir, ec.message()));
        args.push_back("--log");
        args.push_back(o_.work_dir + "/sumo.log");
      }
      if (o_.link == SumoPlantOptions::Link::gui) {
        args.push_back("--start");
        args.push_back("--quit-on-end");
        args.push_back("--window-size");
        args.push_back(fmt::format("{},{}", kSumoGuiWindowWidth, kSumoGuiWindowHeight));
      }
      Api::Simulation::start(args);
      if constexpr (Api::kRemote)
        if (o_.link == SumoPlantOptions::Link::gui) Api::GUI::setSchema("View #0", kSumoGuiSchema);
    } else if constexpr (Api::kRemote) {
      Api::Simulation::init(o_.port, 10, o_.host);
      const double server_dt = Api::Simulation::getDeltaT();
      if (std::abs(server_dt - dt_) > 1e-9) {
        open_ = true;
        throw SumoError(fmt::format("the SUMO server at {}:{} steps {} s, the scenario's control period is {} s: start "
                                    "it with --step-length {}",
                                    o_.host, o_.port, server_dt, dt_, dt_));
      }
      if (Api::Simulation::getOption("step-method.ballistic") != "true") {
        open_ = true;
        throw SumoError(fmt::format("the SUMO server at {}:{} uses Euler position updates: start it with "
                                    "--step-method.ballistic true (the plant's model, docs/sumo.md)",
                                    o_.host, o_.port));
      }
    }
    open_ = true;
  }

  // Types per vehicle class (length, accel, decel, minGap = the scenario's standstill
  // distance r), then the platoon at its release positions, inserted in one first step.
  void insert() {
    const auto routes = Api::Route::getIDList();
    if (std::find(routes.begin(), routes.end(), o_.route) == routes.end()) {
      std::string known;
      for (const auto& r : routes) known += (known.empty() ? "" : ", ") + r;
      throw SumoError(fmt::format("the SUMO network has no route '{}' (routes: {}); name the platoon's with --sumo-route",
                                  o_.route, known.empty() ? "none" : known));
    }
    const auto pos = initial_positions(s_);
    const double start_s = sumo_route_start_s(s_);
    for (std::size_t c = 0; c < s_.classes.size(); ++c) {
      const auto& cls = s_.classes[c];
      const std::string t = "gw_" + cls.name;
      Api::VehicleType::copy("DEFAULT_VEHTYPE", t);
      Api::VehicleType::setLength(t, cls.params.length_m);
      Api::VehicleType::setAccel(t, cls.params.accel_max_mps2);
      Api::VehicleType::setDecel(t, -cls.params.accel_min_mps2);
      Api::VehicleType::setEmergencyDecel(t, std::max(9.0, -cls.params.accel_min_mps2));
      Api::VehicleType::setMinGap(t, s_.cacc.standstill_m);
      Api::VehicleType::setImperfection(t, 0.0);
    }
    const std::size_t n = s_.platoon.size();
    for (std::size_t i = 0; i < n; ++i) {
      ids_.push_back(fmt::format("gw{:02}", i + 1));
      depart_s_.push_back(pos[i] - start_s);
      const auto& cls = s_.classes[static_cast<std::size_t>(s_.platoon[i])];
      Api::Vehicle::add(ids_.back(), o_.route, "gw_" + cls.name, "now", "0", fmt::format("{:.3f}", depart_s_.back()), "0");
      Api::Vehicle::setSpeedMode(ids_.back(), 0);
      Api::Vehicle::setLaneChangeMode(ids_.back(), 0);
      maps_.emplace_back(cls.params.motor);
    }
    if (s_.traffic.any()) {
      traffic_ = std::make_unique<SumoTrafficT<Api>>(s_);
      traffic_->insert(pos, start_s, o_.route);
    }
    Api::Simulation::step();
    const auto present = Api::Vehicle::getIDList();
    for (std::size_t i = 0; i < n; ++i)
      if (std::find(present.begin(), present.end(), ids_[i]) == present.end())
        throw SumoError(fmt::format("SUMO did not insert vehicle {} at {:.2f} m on route '{}' (occupied, or the route "
                                    "is shorter than the queued platoon)",
                                    i + 1, depart_s_[i], o_.route));
    t0_ = Api::Simulation::getTime();
    if (traffic_) traffic_->inserted();
    x_.resize(n);
    lag_a_.assign(n, 0.0);
    energy_.resize(n);
    radar_.resize(n);
    foreign_.assign(n, false);
    foreign_gap_m_.assign(n, 0.0);
    present_.assign(n, true);
    s0_.resize(n);
    for (std::size_t i = 0; i < n; ++i) s0_[i] = pos[i] - Api::Vehicle::getDistance(ids_[i]);
    find_lights();
  }

  // The signals the first vehicle will pass, in route order, must be the scenario's lights.
  void find_lights() {
    const auto next = Api::Vehicle::getNextTLS(ids_[0]);
    const double s_front = initial_positions(s_)[0];
    if (next.size() != s_.lights.size())
      throw SumoError(fmt::format("route '{}' passes {} traffic light(s) in SUMO, the scenario has {} (the ECUs plan "
                                  "with the scenario's lights: make them agree)",
                                  o_.route, next.size(), s_.lights.size()));
    for (std::size_t j = 0; j < next.size(); ++j) {
      LinkProgram l;
      l.tls = next[j].id;
      l.link = next[j].tlIndex;
      l.position_m = s_front + next[j].dist;
      const auto logics = Api::TrafficLight::getAllProgramLogics(l.tls);
      const std::string program = Api::TrafficLight::getProgram(l.tls);
      for (const auto& logic : logics) {
        if (logic.programID != program) continue;
        for (const auto& ph : logic.phases) {
          const char c = static_cast<std::size_t>(l.link) < ph->state.size() ? ph->state[static_cast<std::size_t>(l.link)] : 'r';
          l.duration_s.push_back(ph->duration);
          l.green.push_back(c == 'G' || c == 'g');
          (l.green.back() ? l.green_s : l.red_s) += ph->duration;
        }
      }
      int switches = 0;
      for (std::size_t p = 0; p < l.green.size(); ++p) switches += l.green[p] != l.green[(p + 1) % l.green.size()] ? 1 : 0;
      const auto& want = s_.lights[j];
      if (switches != 2)
        throw SumoError(fmt::format("traffic light '{}' (light {} on route '{}'): its program '{}' is not one green "
                                    "and one red per cycle for the route's link {}, which is what SPaT and the ECUs' "
                                    "signal model describe",
                                    l.tls, j + 1, o_.route, program, l.link));
      if (std::abs(l.position_m - want.position_m) > kLightPositionToleranceM ||
          std::abs(l.green_s - want.green_s) > 1e-6 || std::abs(l.red_s - want.red_s) > 1e-6)
        throw SumoError(fmt::format("traffic light '{}' on route '{}' is at {:.2f} m with {} s green / {} s red; the "
                                    "scenario's light {} is at {:.2f} m with {} s / {} s (make them agree)",
                                    l.tls, o_.route, l.position_m, l.green_s, l.red_s, j + 1, want.position_m,
                                    want.green_s, want.red_s));
      l.position_m = want.position_m;
      links_.push_back(std::move(l));
    }
    timing_.resize(links_.size());
    read_lights();
    for (std::size_t j = 0; j < links_.size(); ++j) {
      const auto& want = s_.lights[j];
      if (timing_[j].is_green(0.0) != want.is_green(0.0) ||
          std::abs(timing_[j].time_to_change(0.0) - want.time_to_change(0.0)) > 0.5 * dt_)
        throw SumoError(fmt::format("traffic light '{}' on route '{}' is {} for {:.2f} s at release; the scenario's "
                                    "light {} is {} for {:.2f} s (offsets differ)",
                                    links_[j].tls, o_.route, timing_[j].is_green(0.0) ? "green" : "red",
                                    timing_[j].time_to_change(0.0), j + 1, want.is_green(0.0) ? "green" : "red",
                                    want.time_to_change(0.0)));
    }
  }

  // Each light's signal as it drives the coming period: SUMO applies a switch due now at the
  // start of the next step, so a switch due within half a step is taken as done.
  void read_lights() {
    const double now = Api::Simulation::getTime();
    const double t = now - t0_;
    t_ = t;
    for (std::size_t j = 0; j < links_.size(); ++j) {
      const auto& l = links_[j];
      const std::size_t np = l.duration_s.size();
      std::size_t p = static_cast<std::size_t>(Api::TrafficLight::getPhase(l.tls)) % np;
      double ttc = Api::TrafficLight::getNextSwitch(l.tls) - now;
      if (ttc < 0.5 * dt_) {
        p = (p + 1) % np;
        ttc += l.duration_s[p];
      }
      for (std::size_t q = (p + 1) % np, k = 0; k < np && l.green[q] == l.green[p]; q = (q + 1) % np, ++k)
        ttc += l.duration_s[q];
      gw::model::SignalTiming st;
      st.position_m = l.position_m;
      st.green_s = l.green_s;
      st.red_s = l.red_s;
      const double into = l.green[p] ? l.green_s - ttc : l.green_s + l.red_s - ttc;
      st.offset_s = t - into;
      timing_[j] = st;
    }
  }

  void read_state() {
    const std::size_t n = ids_.size();
    const auto present = Api::Vehicle::getIDList();
    for (std::size_t i = 0; i < n; ++i) {
      if (!present_[i]) continue;
      if (std::find(present.begin(), present.end(), ids_[i]) == present.end()) {
        present_[i] = false;  // left the network (its route ended): held where it was last seen
        x_[i].v_mps = 0.0;
        x_[i].a_mps2 = 0.0;
        continue;
      }
      x_[i] = {s0_[i] + Api::Vehicle::getDistance(ids_[i]), Api::Vehicle::getSpeed(ids_[i]),
               Api::Vehicle::getAcceleration(ids_[i])};
    }
    for (std::size_t i = 0; i < n; ++i) {
      radar_[i] = {};
      foreign_[i] = false;
      if (!present_[i]) continue;
      const auto [who, dist] = Api::Vehicle::getLeader(ids_[i], kRadarLookaheadM);
      if (who.empty()) continue;
      const auto it = std::find(ids_.begin(), ids_.end(), who);
      const double v_lead = it != ids_.end() ? x_[static_cast<std::size_t>(it - ids_.begin())].v_mps : Api::Vehicle::getSpeed(who);
      // getLeader's distance is from the follower's front plus its minGap to the leader's rear.
      radar_[i] = {true, dist + Api::Vehicle::getMinGap(ids_[i]), v_lead - x_[i].v_mps};
      foreign_[i] = it == ids_.end();
      foreign_gap_m_[i] = radar_[i].gap_m;
    }
  }

  const Scenario& s_;
  SumoPlantOptions o_;
  double dt_;
  bool open_ = false;
  double t0_ = 0.0;  // SUMO time at greenwave's t = 0
  double t_ = 0.0;   // greenwave time of the last state read
  std::vector<std::string> ids_;
  std::vector<double> depart_s_, s0_;
  std::vector<gw::model::MotorMap> maps_;
  std::vector<PlantState> x_, before_;
  std::vector<double> lag_a_;
  std::vector<gw::model::EnergyAccount> energy_;
  std::vector<RadarReading> radar_;
  std::vector<bool> foreign_;           // vehicle i's radar target is not a platoon vehicle
  std::vector<double> foreign_gap_m_;   // and its gap
  std::unique_ptr<SumoTrafficT<Api>> traffic_;  // [traffic] on the generated corridor, else null
  std::vector<bool> present_;
  std::vector<LinkProgram> links_;
  std::vector<gw::model::SignalTiming> timing_;
  int collisions_ = 0;
  bool shot_ = false;  // the timed screenshot was taken
};

}  // namespace gw::sim::sumo_detail
