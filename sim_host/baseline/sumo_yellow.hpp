// The yellow (amber) interval of the baseline corridor's signals: the one SUMO's netconvert
// gives a signal whose program it builds itself (NBTrafficLightDefinition::computeBrakingTime,
// SUMO 1.15 as in Debian's sumo). Up to 70 km/h it follows the German guideline its source
// names (RiLSA: 3 s at 50 km/h, 4 s at 60 km/h, 5 s at 70 km/h); above, it grows with the
// "natural" stopping time, int(1.8 + v / (2 · d_min)), with d_min netconvert's
// --tls.yellow.min-decel default. For comparison, ITE's kinematic change interval
// y = t_r + v / (2a) (t_r = 1 s, a = 3.05 m/s², grade 0) is 3.3 s at 50 km/h, 3.7 s at 60 km/h.
// The yellow is the end of each light's green: the scenario's green is the effective green
// (docs/sumo.md, "Baseline").
#pragma once

#include <string>

#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// netconvert's shortest yellow (NBTrafficLightDefinition::MIN_YELLOW_SECONDS) and the speeds
// and slope of its German-practice branch.
inline constexpr double kSumoYellowMinS = 3.0;
inline constexpr double kSumoYellowBaseSpeedMps = 50.0 / 3.6;  // 3 s up to here
inline constexpr double kSumoYellowSPerMps = 0.37;             // + floor(0.37 s per m/s above it)
inline constexpr double kSumoYellowUrbanMaxMps = 71.0 / 3.6;   // from here on the stopping-time branch
inline constexpr double kSumoYellowStoppingOffsetS = 1.8;
// netconvert's --tls.yellow.min-decel default [m/s²].
inline constexpr double kSumoYellowMinDecelMps2 = 3.0;

// SUMO's default yellow [s, whole seconds] for a signal whose fastest approach has this limit.
double sumo_default_yellow_s(double speed_limit_mps);

// "" when every light's green is longer than yellow_s (the yellow is carved out of its end),
// else what is wrong, naming the light.
std::string yellow_refusal(const Scenario& s, double yellow_s);

}  // namespace gw::sim
