// Earliest times a new leader may reach each point of its route without closing in on the
// vehicle ahead (paper eq. 6's per-step bound t ≥ t_min,k). A new leader starts queued behind
// its predecessor, so its DP plan must keep behind it: at position s it may arrive no earlier
// than the predecessor's rear passed s + r, plus the time headway h of the spacing policy
// (eq. 7: d_r = r + h·v):
//     t_min(s) = t_pred(s + L_pred + r) + h
// with t_pred(x) the predecessor's planned arrival at x (its profile; beyond its end, its
// final speed held).
#pragma once

#include "firmware/strategy/motion_profile.hpp"

namespace gw::fw {

// Time the profile's vehicle reaches position x (linear in time within a step).
double profile_arrival_time(const MotionProfile& p, double x_m);

// Fills out[0 .. points) for the points s0 + k·ds.
void fill_min_arrival_times(const MotionProfile& predecessor, double predecessor_length_m, double standstill_m,
                            double headway_s, double s0_m, double ds_m, int points, double* out);

}  // namespace gw::fw
