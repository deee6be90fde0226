#include "firmware/traj_cache/trajectory_cache.hpp"

#include <cmath>
#include <cstring>

namespace gw::fw {

namespace {
class Fnv1a {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  void f64(double x) {
    if (x == 0.0) x = 0.0;  // −0 and +0 are the same input
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    bytes(&bits, sizeof bits);
  }
  void i64(std::int64_t x) { bytes(&x, sizeof x); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::int64_t quantise(double x, double scale) { return static_cast<std::int64_t>(std::llround(x * scale)); }
}  // namespace

std::uint64_t spat_hash(const PlanningProblem& p) {
  Fnv1a h;
  h.i64(static_cast<std::int64_t>(p.lights.size()));
  for (const gw::model::SignalTiming& s : p.lights) {
    h.f64(s.position_m);
    h.f64(s.green_s);
    h.f64(s.red_s);
    h.f64(s.offset_s);
  }
  return h.value();
}

PlanKey make_plan_key(const PlanningProblem& p, double departure_bucket_s) {
  PlanKey key;
  key.spat = spat_hash(p);
  Fnv1a h;
  const gw::model::VehicleParams& v = p.vehicle;
  h.i64(static_cast<std::int64_t>(v.vehicle_class));
  for (const double x : {v.mass_kg, v.drag_coefficient, v.frontal_area_m2, v.rolling_coeff, v.air_density,
                         v.gear_ratio, v.wheel_radius_m, v.driveline_eff, v.motor.copper_k_c, v.motor.iron_k_i,
                         v.motor.windage_k_w, v.motor.constant_c_w, v.motor.torque_max_nm, v.motor.speed_max_radps}) {
    h.f64(x);
  }
  for (const double x : {p.route_length_m, p.ds_m, p.speed_limit_mps, p.grade_rad, p.t_max_s, p.a_min_mps2,
                         p.a_max_mps2, p.velocity_step_mps, p.time_class_width_s}) {
    h.f64(x);
  }
  h.i64(p.zone_count);
  for (int z = 0; z < p.zone_count; ++z) {
    h.f64(p.zones[static_cast<std::size_t>(z)].start_m);
    h.f64(p.zones[static_cast<std::size_t>(z)].limit_mps);
  }
  const PlanningWeights& w = p.weights;
  for (const double x : {w.alpha, w.beta, w.gamma, w.red_penalty, w.v_des_mps}) h.f64(x);
  h.i64(static_cast<std::int64_t>(p.recuperation));
  h.i64(quantise(p.s0_m, 1e3));
  h.i64(quantise(p.v0_mps, 1e3));
  h.i64(static_cast<std::int64_t>(std::floor(p.t0_s / departure_bucket_s)));
  // The per-point time bound is an input too (a new leader's plan depends on its predecessor).
  h.i64(p.t_min_count);
  for (int k = 0; p.t_min_s != nullptr && k < p.t_min_count; ++k) h.f64(p.t_min_s[k]);
  const std::uint64_t spat = key.spat;
  h.bytes(&spat, sizeof spat);
  key.inputs = h.value();
  return key;
}

const TrajectoryTable* TrajectoryCache::find(const PlanKey& key) {
  for (Slot& s : slots_) {
    if (s.valid && s.key == key) {
      s.last_use = ++clock_;
      ++counters_.hits;
      return &s.table;
    }
  }
  ++counters_.misses;
  return nullptr;
}

TrajectoryTable* TrajectoryCache::insert(const PlanKey& key) {
  Slot* target = nullptr;
  for (Slot& s : slots_) {
    if (s.valid && s.key == key) target = &s;
  }
  if (target == nullptr) {
    for (Slot& s : slots_) {
      if (!s.valid) {
        target = &s;
        break;
      }
    }
  }
  if (target == nullptr) {
    target = &slots_[0];
    for (Slot& s : slots_) {
      if (s.last_use < target->last_use) target = &s;
    }
    ++counters_.evictions;
  }
  target->valid = true;
  target->key = key;
  target->last_use = ++clock_;
  target->table.clear();
  return &target->table;
}

int TrajectoryCache::invalidate_spat(std::uint64_t current_spat) {
  int n = 0;
  for (Slot& s : slots_) {
    if (s.valid && s.key.spat != current_spat) {
      s.valid = false;
      ++n;
    }
  }
  counters_.invalidations += static_cast<std::uint32_t>(n);
  return n;
}

int TrajectoryCache::invalidate_all() {
  int n = 0;
  for (Slot& s : slots_) {
    n += s.valid ? 1 : 0;
    s.valid = false;
  }
  counters_.invalidations += static_cast<std::uint32_t>(n);
  return n;
}

int TrajectoryCache::occupied() const {
  int n = 0;
  for (const Slot& s : slots_) n += s.valid ? 1 : 0;
  return n;
}

}  // namespace gw::fw
