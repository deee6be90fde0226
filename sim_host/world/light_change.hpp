// A change of the lights' signal programs mid-run (the fault `spat.change_*`, docs/campaigns.md
// "SPaT phase change"): from t_s on (simulated time after release), light `light` (1-based;
// 0 = every light) runs a new fixed-time program: its green starts shift_s later than in the
// old one, and its green and red last green_s and red_s when given (0 = unchanged). The stop
// line stays where it is. The switch is immediate, the way a controller that loads a new
// program without a transition plan does it: a green running at t_s may end at once.
#pragma once

#include <cstddef>
#include <vector>

#include "firmware/model/signal_timing.hpp"

namespace gw::sim {

struct LightChange {
  int light = 0;
  double t_s = -1.0;  // < 0: no change
  double shift_s = 0.0;
  double green_s = 0.0;
  double red_s = 0.0;
  bool active() const { return t_s >= 0.0; }
  bool applies_to(std::size_t j) const { return light == 0 || light == static_cast<int>(j) + 1; }
};

// Light j's program after the change (the old one if the change is not for light j).
gw::model::SignalTiming changed_timing(const gw::model::SignalTiming& before, const LightChange& c, std::size_t j);

// The timing in force at t_s: `before` until c.t_s, `after` from then on.
inline const gw::model::SignalTiming& timing_at(const gw::model::SignalTiming& before,
                                                const gw::model::SignalTiming& after, const LightChange& c,
                                                double t_s) {
  return c.active() && t_s >= c.t_s ? after : before;
}

// True if the change makes some light's program differ from the old one.
bool changes_anything(const std::vector<gw::model::SignalTiming>& lights, const LightChange& c);

}  // namespace gw::sim
