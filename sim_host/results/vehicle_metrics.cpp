#include "sim_host/results/vehicle_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace gw::sim {

const char* to_string(gw::fw::DriveMode m) { return m == gw::fw::DriveMode::leader ? "leader" : "follower"; }

const char* to_string(gw::fw::RoleReason r) {
  switch (r) {
    case gw::fw::RoleReason::initial: return "initial";
    case gw::fw::RoleReason::condition1: return "condition1";
    case gw::fw::RoleReason::condition2: return "condition2";
    case gw::fw::RoleReason::none: break;
  }
  return "none";
}

MetricsRecorder::MetricsRecorder(const std::vector<gw::model::SignalTiming>& lights, double route_length_m,
                                 double tick_s)
    : lights_(lights), route_length_m_(route_length_m), tick_s_(tick_s) {
  r_.light_arrival_s.reserve(lights_.size());  // observe() appends one per light, allocating nothing
}

void MetricsRecorder::observe(double t_s, double prev_s_m, const PlantState& x, double gap_m,
                              const gw::model::EnergyAccount& energy) {
  if (finished_) return;
  r_.max_speed_kmh = std::max(r_.max_speed_kmh, x.v_mps * 3.6);
  r_.max_abs_accel_mps2 = std::max(r_.max_abs_accel_mps2, std::abs(x.a_mps2));
  if (std::isfinite(gap_m)) {
    r_.min_gap_m = std::min(r_.min_gap_m, gap_m);
    if (x.v_mps > kTimeGapMinSpeedMps) r_.min_time_gap_s = std::min(r_.min_time_gap_s, gap_m / x.v_mps);
    const bool overlap = gap_m <= 0.0;
    if (overlap && !in_collision_) ++r_.collisions;
    in_collision_ = overlap;
  }
  if (moving_ && x.v_mps < kStopSpeedMps) {
    ++r_.stops;
    moving_ = false;
  } else if (!moving_ && x.v_mps > kMoveSpeedMps) {
    moving_ = true;
  }
  // Front crossing a stop line between the previous tick and this one; the crossing instant
  // is interpolated linearly inside the tick, so the phase is judged at the true time.
  while (next_light_ < lights_.size() && x.s_m >= lights_[next_light_].position_m) {
    const auto& light = lights_[next_light_];
    const double ds = x.s_m - prev_s_m;
    const double t_cross = ds > 0.0 ? t_s - tick_s_ * (x.s_m - light.position_m) / ds : t_s;
    r_.light_arrival_s.push_back(t_cross);
    const auto& shown = after_ != nullptr && t_cross >= change_t_s_ ? after_[next_light_] : light;
    if (!shown.is_green(t_cross)) ++r_.red_crossings;
    ++next_light_;
  }
  if (x.s_m >= route_length_m_) {
    const double ds = x.s_m - prev_s_m;
    r_.travel_time_s = ds > 0.0 ? t_s - tick_s_ * (x.s_m - route_length_m_) / ds : t_s;
    r_.finished = true;
    energy_at_finish_ = energy;
    finished_ = true;
  }
}

void MetricsRecorder::finish(const gw::model::EnergyAccount& energy_now, VehicleResult& out) const {
  const auto& energy = finished_ ? energy_at_finish_ : energy_now;
  out.energy_wh = energy.total_wh;
  out.avg_motor_eff = energy.avg_motor_eff();
  out.travel_time_s = r_.travel_time_s;
  out.finished = r_.finished;
  out.max_speed_kmh = r_.max_speed_kmh;
  out.max_abs_accel_mps2 = r_.max_abs_accel_mps2;
  out.min_gap_m = r_.min_gap_m;
  out.min_time_gap_s = r_.min_time_gap_s;
  out.stops = r_.stops;
  out.red_crossings = r_.red_crossings;
  out.collisions = r_.collisions;
  out.light_arrival_s = r_.light_arrival_s;
}

}  // namespace gw::sim
