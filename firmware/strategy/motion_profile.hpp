// A vehicle's trajectory over distance — planned by the DP or predicted by following — in the
// form the strategy works with: speed, arrival time and acceleration at every ds step from s0.
// The trajectory cache stores it in fixed point and ISO-TP carries that form between ECUs;
// both convert to and from this one.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/plan_result.hpp"
#include "firmware/planner/planner_config.hpp"

namespace gw::fw {

enum class ProfileOrigin : std::uint8_t { none = 0, planned = 1, predicted = 2 };

struct MotionProfile {
  ProfileOrigin origin = ProfileOrigin::none;
  int point_count = 0;
  double s0_m = 0.0;
  double ds_m = 1.0;
  std::array<double, kMaxSteps + 1> v_mps{};
  std::array<double, kMaxSteps + 1> t_s{};
  std::array<double, kMaxSteps + 1> a_mps2{};  // acceleration over the step leaving point k

  double position(int k) const { return s0_m + ds_m * k; }
  double end_position() const { return position(point_count - 1); }
};

// Copies a finished DP plan (then applies hold_terminal_speed).
void profile_from_plan(const PlanResult& plan, MotionProfile& out);

// The DP's horizon ends at the route end with a free final speed, and eq. (6) charges no
// mobility cost at the last point, so an optimal plan may brake towards v = 0 over its last
// metres (recovering energy for free). That is an artefact of the finite horizon, not a stop
// anyone wants: the vehicle drives on past the end. This replaces the monotone slow-down at the
// end of the profile by the speed at which it began (keeping t consistent, a = 0).
void hold_terminal_speed(MotionProfile& p);

// Kinematic state of a profile's vehicle at an absolute time.
struct MotionSample {
  double s_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;
};

// Walks a profile forward in time. Within step k the acceleration is a_k, as in the DP's own
// transition v_{k+1}² = v_k² + 2·a_k·ds (paper eq. 6), so s and v follow exactly from
// s = s_k + v_k·τ + ½·a_k·τ². Before the first point the vehicle waits at s0; after the last
// it keeps its final speed. Queries must not go back in time (the cursor only moves forward),
// which makes a whole prediction O(steps + ticks).
class ProfileTimeCursor {
 public:
  ProfileTimeCursor() = default;  // on no profile: at() gives a sample at rest at 0
  explicit ProfileTimeCursor(const MotionProfile& p) : p_(&p) {}
  MotionSample at(double t_s);

 private:
  const MotionProfile* p_ = nullptr;
  int k_ = 0;
};

}  // namespace gw::fw
