#include "sim_host/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_host/world/builtin_plant.hpp"

namespace gw::sim {

World::World(const Scenario& s, std::unique_ptr<Plant> plant, std::string controller)
    : s_(s),
      plant_(std::move(plant)),
      tick_s_(s.rates.control_period_s),
      record_every_(std::max(1L, std::lround(0.1 / s.rates.control_period_s))),
      prev_s_(plant_->size(), 0.0),
      applied_(plant_->size(), 0.0) {
  out_.scenario = s.name;
  out_.route_length_m = s.route.length_m;
  out_.lights = s.lights;
  out_.controller = std::move(controller);
  out_.series.resize(plant_->size());
  // Sized for the whole run: a step does not allocate (tests/host_sim/host_heap_test.py).
  const auto max_ticks = static_cast<std::size_t>(std::ceil(s.route.t_max_s / tick_s_));
  for (auto& v : out_.series) v.reserve(max_ticks / static_cast<std::size_t>(record_every_) + 2);
  for (std::size_t i = 0; i < plant_->size(); ++i) rec_.emplace_back(s.lights, s.route.length_m, tick_s_);
}

double World::platoon_gap(std::size_t i) const {
  return state(i - 1).s_m - s_.vehicle(static_cast<int>(i) - 1).length_m - state(i).s_m;
}

void World::step(long tick, std::span<const double> commands) {
  auto take = [&](std::size_t i) { return commands[i]; };
  step(tick, CommandFn(take));
}

void World::step(long tick, CommandFn command) {
  const std::size_t n = size();
  for (std::size_t i = 0; i < n; ++i) prev_s_[i] = state(i).s_m;
  auto recorded = [&](std::size_t i) {
    applied_[i] = command(i);
    return applied_[i];
  };
  plant_->step(CommandFn(recorded));
  const double t = static_cast<double>(tick) * tick_s_ + tick_s_;  // the end of the period, as every transport has it
  for (std::size_t i = 0; i < n; ++i) {
    const double gap = i > 0 ? platoon_gap(i) : std::numeric_limits<double>::infinity();
    const bool was_finished = rec_[i].finished();
    const auto& x = state(i);
    rec_[i].observe(t, prev_s_[i], x, gap, plant_->energy(i));
    // Each vehicle's series runs up to its own crossing of the route end, that tick included.
    if (!was_finished && ((tick + 1) % record_every_ == 0 || rec_[i].finished()))
      out_.series[i].push_back({t, x.s_m, x.v_mps, x.a_mps2, applied_[i], plant_->energy(i).total_wh,
                                std::isfinite(gap) ? gap : std::nan("")});
  }
  out_.simulated_s = t;
}

bool World::set_light_change(const LightChange& c) {
  if (!c.active() || plant_->name() != "built-in") return false;
  change_ = c;
  lights_after_.clear();
  for (std::size_t j = 0; j < s_.lights.size(); ++j) lights_after_.push_back(changed_timing(s_.lights[j], c, j));
  for (auto& r : rec_) r.set_light_change(lights_after_.data(), c.t_s);
  return true;
}

bool World::all_finished() const {
  return std::all_of(rec_.begin(), rec_.end(), [](const auto& r) { return r.finished(); });
}

void World::finish(std::size_t i, VehicleResult& v) const { rec_[i].finish(plant_->energy(i), v); }

World make_builtin_world(const Scenario& s, std::string controller) {
  return World(s, std::make_unique<BuiltinPlant>(s), std::move(controller));
}

}  // namespace gw::sim
