// Background traffic on a SUMO plant's generated corridor ([traffic] in the scenario file,
// docs/sumo.md "Background traffic"): SUMO-driven vehicles that are not in the platoon. Each
// kind is off unless its table is present; every key has the default named here.
#pragma once

namespace gw::sim {

// [traffic.side_streets]: a side street crosses the corridor at every light, with a flow of
// SUMO (Krauss) vehicles in each of its two directions that queue at their red and cross
// while the main road is red. The cross street's signal is red whenever the main road's is
// green; inside the main road's red it is green, then yellow, then red for the all-red time.
inline constexpr double kSideStreetFlowVehPerH = 600.0;  // flow_veh_per_h, per direction and light
inline constexpr double kSideStreetLengthM = 200.0;      // length_m, each arm (junction to its end)
inline constexpr double kSideStreetSpeedKmh = 50.0;      // speed_kmh, the side street's limit
inline constexpr double kSideStreetYellowS = 3.0;        // yellow_s, the cross street's yellow
inline constexpr double kSideStreetAllRedS = 2.0;        // all_red_s, both red before the main green
// Flows above this are refused: SUMO inserts at most one vehicle per lane and step, and a
// queue this dense fills a 200 m arm within one red (3600 veh/h = one per second).
inline constexpr double kSideStreetMaxFlowVehPerH = 3600.0;

// [traffic.slow_vehicle]: a SUMO (Krauss) vehicle on the platoon's lane ahead of the leader,
// inserted at release at rest, driving at most speed_kmh.
inline constexpr double kSlowVehicleSpeedKmh = 20.0;  // speed_kmh
inline constexpr double kSlowVehicleGapM = 30.0;      // gap_m: its rear ahead of the leader's front at release
inline constexpr double kTrafficCarLengthM = 4.5;     // length_m of a traffic car (the paper's light class)

// [traffic.cut_in]: the corridor gets a second lane (left of the platoon's); a SUMO vehicle
// is held on it beside the gap between platoon members after_vehicle and after_vehicle + 1,
// and at time_s changes into the platoon's lane into that gap, then drives on as Krauss.
inline constexpr double kCutInTimeS = 20.0;  // time_s, greenwave time of the lane change

struct SideStreetTraffic {
  bool enabled = false;
  double flow_veh_per_h = kSideStreetFlowVehPerH;
  double length_m = kSideStreetLengthM;
  double speed_mps = kSideStreetSpeedKmh / 3.6;
  double yellow_s = kSideStreetYellowS;
  double all_red_s = kSideStreetAllRedS;
};

struct SlowVehicleTraffic {
  bool enabled = false;
  double speed_mps = kSlowVehicleSpeedKmh / 3.6;
  double gap_m = kSlowVehicleGapM;
  double length_m = kTrafficCarLengthM;
};

struct CutInTraffic {
  bool enabled = false;
  int after_vehicle = 1;  // after_vehicle (1-based, required): cuts in behind this member
  double time_s = kCutInTimeS;
  double length_m = kTrafficCarLengthM;
};

struct TrafficConfig {
  SideStreetTraffic side_streets;
  SlowVehicleTraffic slow_vehicle;
  CutInTraffic cut_in;
  bool any() const { return side_streets.enabled || slow_vehicle.enabled || cut_in.enabled; }
  int main_lanes() const { return cut_in.enabled ? 2 : 1; }
};

}  // namespace gw::sim
