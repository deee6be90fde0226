// The route's lights in route order (at most kMaxLights), and one time per light in the same
// order: what the calibration, the planner, the follower prediction and the role and platoon
// decisions hand each other.
#pragma once

#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/util/fixed_vector.hpp"

namespace gw::fw {

using RouteLights = FixedVector<gw::model::SignalTiming, kMaxLights>;
// Per light: a time (an arrival, a bound); < 0 where the light is not reached.
using LightTimes = FixedVector<double, kMaxLights>;

}  // namespace gw::fw
