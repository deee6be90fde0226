#include "firmware/strategy/follower_prediction.hpp"

namespace gw::fw {

// Records passages of the distance grid s0 + k·ds between two ticks (linear in time inside a
// tick, which the 10 ms period makes sub-millimetre accurate).
void FollowerPredictor::record(double t0, const LagState& x0, double t1, const LagState& x1) {
  MotionProfile& out = *out_;
  while (out.point_count <= last_point_) {
    const double s = out.position(out.point_count);
    if (s > x1.s_m) break;
    const double span = x1.s_m - x0.s_m;
    const double f = span > 0.0 ? (s - x0.s_m) / span : 0.0;
    const auto k = static_cast<unsigned>(out.point_count);
    out.t_s[k] = t0 + f * (t1 - t0);
    out.v_mps[k] = x0.v_mps + f * (x1.v_mps - x0.v_mps);
    ++out.point_count;
  }
}

// Step accelerations consistent with the profile's kinematics (v_{k+1}² = v_k² + 2·a_k·ds).
void FollowerPredictor::finish() {
  MotionProfile& out = *out_;
  for (int k = 0; k + 1 < out.point_count; ++k) {
    const auto u = static_cast<unsigned>(k);
    out.a_mps2[u] = (out.v_mps[u + 1] * out.v_mps[u + 1] - out.v_mps[u] * out.v_mps[u]) / (2.0 * out.ds_m);
  }
  if (out.point_count > 0) out.a_mps2[static_cast<unsigned>(out.point_count - 1)] = 0.0;
  done_ = true;
}

void FollowerPredictor::begin(const PredictionSetup& in, const MotionProfile& predecessor, MotionProfile& out) {
  in_ = in;
  predecessor_ = &predecessor;
  out_ = &out;
  p_ = Prediction{};
  cacc_ = CaccController(in.cacc);
  cacc_.reset(0.0, true);
  model_ = LagModel(in.vehicle->driveline_lag_s, in.cacc.period_s);
  cursor_ = ProfileTimeCursor(predecessor);
  out.origin = ProfileOrigin::predicted;
  out.s0_m = in.s0_m;
  out.ds_m = in.ds_m;
  out.point_count = 0;
  last_point_ = static_cast<int>((in.route_end_m - in.s0_m) / in.ds_m + 1e-9);
  if (last_point_ > kMaxSteps) last_point_ = kMaxSteps;
  x_ = LagState{in.s0_m, in.v0_mps, 0.0};
  t_ = in.t0_s;
  record(t_, x_, t_, x_);
  next_light_ = 0;
  const RouteLights& lights = *in.lights;
  while (next_light_ < lights.size() && lights[next_light_].position_m <= x_.s_m) ++next_light_;
  done_ = false;
}

bool FollowerPredictor::advance(int periods) {
  if (done_) return true;
  const PredictionSetup& in = in_;
  const double period = in.cacc.period_s;
  for (int n = 0; n < periods; ++n) {
    if (!(t_ < in.t_max_s)) {
      finish();
      return true;
    }
    const MotionSample lead = cursor_.at(t_);
    CaccInputs ci;
    ci.gap_m = lead.s_m - in.predecessor_length_m - x_.s_m;
    ci.gap_rate_mps = lead.v_mps - x_.v_mps;
    ci.speed_mps = x_.v_mps;
    ci.accel_mps2 = x_.a_mps2;
    ci.beacon_received = true;
    ci.beacon_age_s = 0.0;
    ci.pred_command_mps2 = lead.a_mps2;
    ci.pred_accel_mps2 = lead.a_mps2;
    if (ci.gap_m < p_.min_gap_m) p_.min_gap_m = ci.gap_m;
    const double u = cacc_.step(ci).command_mps2;
    const LagState nx = model_.step(x_, u);
    const double v_mid = 0.5 * (x_.v_mps + nx.v_mps);
    if (v_mid > 0.0)
      p_.energy.add(gw::model::step_energy(*in.vehicle, *in.motor_map, v_mid, 0.5 * (x_.a_mps2 + nx.a_mps2), period,
                                           in.grade_rad, in.recuperation));
    const double t_next = t_ + period;
    record(t_, x_, t_next, nx);
    const RouteLights& lights = *in.lights;
    while (next_light_ < lights.size() && nx.s_m >= lights[next_light_].position_m) {
      const double span = nx.s_m - x_.s_m;
      const double f = span > 0.0 ? (lights[next_light_].position_m - x_.s_m) / span : 0.0;
      (void)p_.arrival_s.push_back(t_ + f * period);
      ++next_light_;
    }
    if (nx.v_mps > p_.max_speed_mps) p_.max_speed_mps = nx.v_mps;
    x_ = nx;
    t_ = t_next;
    if (x_.s_m >= in.route_end_m) {
      p_.finished = true;
      p_.travel_time_s = t_ - in.t0_s;
      finish();
      return true;
    }
  }
  return false;
}

Prediction predict_following(const PredictionSetup& setup, const MotionProfile& predecessor, MotionProfile& out) {
  FollowerPredictor f;
  f.begin(setup, predecessor, out);
  while (!f.advance(1 << 30)) {
  }
  return f.result();
}

}  // namespace gw::fw
