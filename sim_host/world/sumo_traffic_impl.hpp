// SumoTrafficT<Api>: the background traffic of a SUMO plant on the generated corridor
// ([traffic], sim_host/scenario/traffic.hpp), on one of SUMO's two C++ clients (see
// sumo_plant_impl.hpp): it inserts the slow vehicle and the cut-in vehicle with the platoon,
// drives the cut-in vehicle beside its gap and changes its lane at the configured time, and
// records what the traffic did (queues, crossings, the cut-in, the platoon's radar targets
// that are not platoon vehicles) for the plant's report. The side-street flows are in the
// corridor's route file (sumo_side_streets.hpp); SUMO inserts them itself.
#pragma once

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "firmware/model/signal_timing.hpp"
#include "sim_host/plant/vehicle_plant.hpp"
#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/sumo_side_streets.hpp"

namespace gw::sim::sumo_detail {

inline constexpr const char* kSlowVehicleId = "slow";
inline constexpr const char* kCutInVehicleId = "cutin";
// Traffic vehicles are drawn in this colour in sumo-gui (the platoon in SUMO's default yellow).
inline libsumo::TraCIColor traffic_colour() { return {200, 40, 40, 255}; }
// Before its lane change the cut-in vehicle is held beside the middle of its gap: speed =
// the rear member's speed + this gain × the position error (a proportional position loop).
inline constexpr double kCutInTrackGainPerS = 0.5;
// SUMO's lane-change mode for the cut-in vehicle: 0 = no lane change of its own before the
// request; 256 (bits 8–9 = 1) = follow the request, avoiding only immediate collisions (SUMO's
// "laneChangeMode" documentation), so it takes a gap a cautious driver would not.
inline constexpr int kCutInHoldLaneMode = 0;
inline constexpr int kCutInRequestLaneMode = 256;
// The cut-in driver's minGap (SUMO's standstill distance, default 2.5 m): SUMO lets a lane
// change go only when the gap ahead, less the changer's minGap, and the gap behind, less the
// follower's minGap (the platoon's r), are ≥ 0; a driver cutting into a platoon accepts less.
inline constexpr double kCutInMinGapM = 1.0;
// How long the lane-change request holds; a cut-in not done by then is reported as missed.
inline constexpr double kCutInRequestS = 5.0;
// How far ahead the cut-in check looks for each vehicle's leader (the two members and the car
// are within a gap of each other).
inline constexpr double kCutInCheckLookaheadM = 500.0;
// A vehicle is queued when it is slower than this (SUMO's own "halting" speed, 0.1 m/s).
inline constexpr double kHaltingSpeedMps = 0.1;

// Per platoon vehicle: how long its radar target was a vehicle outside the platoon, and the
// smallest such gap (bumper to bumper).
struct ForeignRadarStats {
  double time_s = 0.0;
  double min_gap_m = 1e9;
  double min_gap_t_s = 0.0;  // when
  int contacts = 0;  // onsets of a gap ≤ 0 to a vehicle outside the platoon
  bool in_contact = false;
};

template <class Api>
class SumoTrafficT {
 public:
  explicit SumoTrafficT(const Scenario& s) : s_(s), t_(s.traffic) {}

  // Before the platoon's insertion step: types and the slow and cut-in vehicles, on `route`.
  // pos = the platoon's release positions (fronts), start_s = the route start on the s axis.
  void insert(const std::vector<double>& pos, double start_s, const std::string& route) {
    if (t_.slow_vehicle.enabled) {
      Api::VehicleType::copy("DEFAULT_VEHTYPE", "gw_slow");
      Api::VehicleType::setLength("gw_slow", t_.slow_vehicle.length_m);
      Api::VehicleType::setMaxSpeed("gw_slow", t_.slow_vehicle.speed_mps);
      Api::VehicleType::setColor("gw_slow", traffic_colour());
      const double front = pos[0] + t_.slow_vehicle.gap_m + t_.slow_vehicle.length_m;
      Api::Vehicle::add(kSlowVehicleId, route, "gw_slow", "now", "0", fmt::format("{:.3f}", front - start_s), "0");
    }
    if (t_.cut_in.enabled) {
      Api::VehicleType::copy("DEFAULT_VEHTYPE", "gw_cutin");
      Api::VehicleType::setLength("gw_cutin", t_.cut_in.length_m);
      Api::VehicleType::setMinGap("gw_cutin", kCutInMinGapM);
      Api::VehicleType::setColor("gw_cutin", traffic_colour());
      const auto k = static_cast<std::size_t>(t_.cut_in.after_vehicle);
      depart_cut_ = cut_in_target(pos[k - 1], pos[k]);
      Api::Vehicle::add(kCutInVehicleId, route, "gw_cutin", "now", "1", fmt::format("{:.3f}", depart_cut_ - start_s), "0");
      Api::Vehicle::setLaneChangeMode(kCutInVehicleId, kCutInHoldLaneMode);
    }
    if (t_.side_streets.enabled) {
      queued_.assign(s_.lights.size(), 0);
      seen_.resize(s_.lights.size());
    }
  }

  // After the insertion step.
  void inserted() {
    const auto present = Api::Vehicle::getIDList();
    auto there = [&](const char* id) { return std::find(present.begin(), present.end(), id) != present.end(); };
    if (t_.slow_vehicle.enabled && !there(kSlowVehicleId))
      throw SumoError("SUMO did not insert the slow vehicle ([traffic.slow_vehicle]): no room at its position");
    if (t_.cut_in.enabled && !there(kCutInVehicleId))
      throw SumoError("SUMO did not insert the cut-in vehicle ([traffic.cut_in]) on lane 1");
    if (t_.cut_in.enabled) s0_cut_ = depart_cut_ - Api::Vehicle::getDistance(kCutInVehicleId);
  }

  // Before the step from greenwave time t; x = the platoon's state at t.
  void before_step(double t, const std::vector<PlantState>& x, const std::vector<std::string>& ids) {
    if (!t_.cut_in.enabled || cut_phase_ == CutPhase::done) return;
    const int k = t_.cut_in.after_vehicle;  // 1-based: behind vehicle k, ahead of k + 1
    if (cut_phase_ == CutPhase::holding && t >= t_.cut_in.time_s) {
      Api::Vehicle::setLaneChangeMode(kCutInVehicleId, kCutInRequestLaneMode);
      Api::Vehicle::changeLane(kCutInVehicleId, 0, kCutInRequestS);
      cut_phase_ = CutPhase::requested;
    }
    if (cut_phase_ == CutPhase::requested && Api::Vehicle::getLaneIndex(kCutInVehicleId) == 0) {
      // In the platoon's lane: where it is between the two members, then SUMO's driver drives.
      cut_t_s_ = t;
      const double s_cut = cut_front();
      gap_ahead_m_ = x[static_cast<std::size_t>(k - 1)].s_m - s_.vehicle(k - 1).length_m - s_cut;
      gap_behind_m_ = s_cut - t_.cut_in.length_m - x[static_cast<std::size_t>(k)].s_m;
      const auto behind = Api::Vehicle::getLeader(ids[static_cast<std::size_t>(k)], kCutInCheckLookaheadM);
      const auto ahead = Api::Vehicle::getLeader(kCutInVehicleId, kCutInCheckLookaheadM);
      between_ = behind.first == kCutInVehicleId && ahead.first == ids[static_cast<std::size_t>(k - 1)];
      Api::Vehicle::setSpeed(kCutInVehicleId, -1.0);
      cut_phase_ = CutPhase::done;
      return;
    }
    if (cut_phase_ == CutPhase::requested && t > t_.cut_in.time_s + kCutInRequestS) {
      cut_phase_ = CutPhase::done;  // missed: reported
      Api::Vehicle::setSpeed(kCutInVehicleId, -1.0);
      return;
    }
    // Beside the middle of the gap between members k and k + 1.
    const double err = cut_in_target(x[static_cast<std::size_t>(k - 1)].s_m, x[static_cast<std::size_t>(k)].s_m) - cut_front();
    const double v = std::max(0.0, x[static_cast<std::size_t>(k)].v_mps + kCutInTrackGainPerS * err);
    Api::Vehicle::setSpeed(kCutInVehicleId, v);
  }

  // After the step to greenwave time t: the side streets' queues and crossings, and the
  // platoon's radar targets outside the platoon (foreign[i]: vehicle i's target is one).
  void after_step(double t, double dt, const std::vector<bool>& foreign, const std::vector<double>& gap_m,
                  const std::vector<gw::model::SignalTiming>& lights) {
    if (stats_.size() != foreign.size()) stats_.resize(foreign.size());
    for (std::size_t i = 0; i < foreign.size(); ++i) {
      auto& st = stats_[i];
      if (!foreign[i]) {
        st.in_contact = false;
        continue;
      }
      st.time_s += dt;
      if (gap_m[i] < st.min_gap_m) st.min_gap_m = gap_m[i], st.min_gap_t_s = t;
      if (gap_m[i] <= 0.0 && !st.in_contact) ++st.contacts;
      st.in_contact = gap_m[i] <= 0.0;
    }
    if (!t_.side_streets.enabled) return;
    for (std::size_t j = 0; j < s_.lights.size(); ++j) {
      int halting = 0;
      for (const char from : {'S', 'N'}) halting += Api::Edge::getLastStepHaltingNumber(side_street_in_edge(j, from));
      queued_[j] = std::max(queued_[j], halting);
      // A vehicle on an out-edge for the first time crossed the corridor in this step; the
      // main road's signal over the step (its start, t − dt) must have been red.
      for (const char to : {'S', 'N'})
        for (const auto& id : Api::Edge::getLastStepVehicleIDs(side_street_out_edge(j, to)))
          if (seen_[j].insert(id).second) {
            ++crossed_;
            if (lights[j].is_green(t - dt)) ++crossed_in_main_green_;
          }
    }
  }

  // One line per traffic kind, then per platoon vehicle with a foreign radar target.
  std::vector<std::string> report() const {
    std::vector<std::string> out;
    if (t_.side_streets.enabled) {
      std::string q;
      for (std::size_t j = 0; j < queued_.size(); ++j) q += fmt::format("{}{}", j ? "/" : "", queued_[j]);
      out.push_back(fmt::format("traffic side_streets: crossed {}, crossed in the main road's green {}, longest queue per "
                                "light {}",
                                crossed_, crossed_in_main_green_, q));
    }
    if (t_.slow_vehicle.enabled)
      out.push_back(fmt::format("traffic slow_vehicle: {:.1f} km/h, inserted {:.1f} m ahead of the leader",
                                t_.slow_vehicle.speed_mps * 3.6, t_.slow_vehicle.gap_m));
    if (t_.cut_in.enabled) {
      const int k = t_.cut_in.after_vehicle;
      if (cut_t_s_ < 0.0)
        out.push_back(fmt::format("traffic cut_in: missed (no lane change between vehicles {} and {} within {} s of {} s)", k,
                                  k + 1, kCutInRequestS, t_.cut_in.time_s));
      else
        out.push_back(fmt::format("traffic cut_in: in lane 0 at t = {:.2f} s {} vehicles {} and {}, gap ahead {:.2f} m, "
                                  "gap behind {:.2f} m",
                                  cut_t_s_, between_ ? "between" : "NOT between", k, k + 1, gap_ahead_m_, gap_behind_m_));
    }
    for (std::size_t i = 0; i < stats_.size(); ++i)
      if (stats_[i].time_s > 0.0)
        out.push_back(fmt::format("traffic radar vehicle {}: behind a non-platoon vehicle {:.1f} s, min gap {:.2f} m "
                                  "(t = {:.2f} s), contacts {}",
                                  i + 1, stats_[i].time_s, stats_[i].min_gap_m, stats_[i].min_gap_t_s, stats_[i].contacts));
    return out;
  }

 private:
  enum class CutPhase { holding, requested, done };

  // Front position (s axis) that puts the cut-in vehicle's middle at the middle of the gap
  // between member k (front front_k) and member k + 1 (front front_k1).
  double cut_in_target(double front_k, double front_k1) const {
    const double rear_k = front_k - s_.vehicle(t_.cut_in.after_vehicle - 1).length_m;
    return 0.5 * (rear_k + front_k1) + 0.5 * t_.cut_in.length_m;
  }
  // The cut-in vehicle's front on the s axis (its odometer from where it was inserted).
  double cut_front() const { return s0_cut_ + Api::Vehicle::getDistance(kCutInVehicleId); }

  const Scenario& s_;
  const TrafficConfig& t_;
  double s0_cut_ = 0.0, depart_cut_ = 0.0;  // on the s axis
  CutPhase cut_phase_ = CutPhase::holding;
  double cut_t_s_ = -1.0, gap_ahead_m_ = 0.0, gap_behind_m_ = 0.0;
  bool between_ = false;
  std::vector<int> queued_;
  std::vector<std::set<std::string>> seen_;
  int crossed_ = 0, crossed_in_main_green_ = 0;
  std::vector<ForeignRadarStats> stats_;
};

}  // namespace gw::sim::sumo_detail
