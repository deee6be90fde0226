#include "firmware/strategy/follower_prediction.hpp"

#include "firmware/control/cacc_controller.hpp"
#include "firmware/strategy/lag_model.hpp"

namespace gw::fw {

namespace {

// Records passages of the distance grid s0 + k·ds between two ticks (linear in time inside a
// tick, which the 10 ms period makes sub-millimetre accurate).
class GridRecorder {
 public:
  GridRecorder(MotionProfile& out, double s0, double ds, double route_end) : out_(out) {
    out_.origin = ProfileOrigin::predicted;
    out_.s0_m = s0;
    out_.ds_m = ds;
    out_.point_count = 0;
    last_point_ = static_cast<int>((route_end - s0) / ds + 1e-9);
    if (last_point_ > kMaxSteps) last_point_ = kMaxSteps;
  }
  void record(double t0, const LagState& x0, double t1, const LagState& x1) {
    while (out_.point_count <= last_point_) {
      const double s = out_.position(out_.point_count);
      if (s > x1.s_m) break;
      const double span = x1.s_m - x0.s_m;
      const double f = span > 0.0 ? (s - x0.s_m) / span : 0.0;
      const auto k = static_cast<unsigned>(out_.point_count);
      out_.t_s[k] = t0 + f * (t1 - t0);
      out_.v_mps[k] = x0.v_mps + f * (x1.v_mps - x0.v_mps);
      ++out_.point_count;
    }
  }
  bool complete() const { return out_.point_count > last_point_; }
  void finish() {
    // Step accelerations consistent with the profile's kinematics (v_{k+1}² = v_k² + 2·a_k·ds).
    for (int k = 0; k + 1 < out_.point_count; ++k) {
      const auto u = static_cast<unsigned>(k);
      out_.a_mps2[u] = (out_.v_mps[u + 1] * out_.v_mps[u + 1] - out_.v_mps[u] * out_.v_mps[u]) / (2.0 * out_.ds_m);
    }
    if (out_.point_count > 0) out_.a_mps2[static_cast<unsigned>(out_.point_count - 1)] = 0.0;
  }

 private:
  MotionProfile& out_;
  int last_point_ = 0;
};

}  // namespace

Prediction predict_following(const PredictionSetup& in, const MotionProfile& predecessor, MotionProfile& out) {
  Prediction p;
  const double period = in.cacc.period_s;
  CaccController cacc(in.cacc);
  cacc.reset(0.0, true);
  const LagModel model(in.vehicle->driveline_lag_s, period);
  ProfileTimeCursor pred(predecessor);
  GridRecorder rec(out, in.s0_m, in.ds_m, in.route_end_m);
  LagState x{in.s0_m, in.v0_mps, 0.0};
  double t = in.t0_s;
  rec.record(t, x, t, x);
  int next_light = 0;
  while (in.light_count > next_light && in.lights[next_light].position_m <= x.s_m) ++next_light;
  while (t < in.t_max_s) {
    const MotionSample lead = pred.at(t);
    CaccInputs ci;
    ci.gap_m = lead.s_m - in.predecessor_length_m - x.s_m;
    ci.gap_rate_mps = lead.v_mps - x.v_mps;
    ci.speed_mps = x.v_mps;
    ci.accel_mps2 = x.a_mps2;
    ci.beacon_received = true;
    ci.beacon_age_s = 0.0;
    ci.pred_command_mps2 = lead.a_mps2;
    ci.pred_accel_mps2 = lead.a_mps2;
    if (ci.gap_m < p.min_gap_m) p.min_gap_m = ci.gap_m;
    const double u = cacc.step(ci).command_mps2;
    const LagState nx = model.step(x, u);
    const double v_mid = 0.5 * (x.v_mps + nx.v_mps);
    if (v_mid > 0.0)
      p.energy.add(gw::model::step_energy(*in.vehicle, *in.motor_map, v_mid, 0.5 * (x.a_mps2 + nx.a_mps2), period,
                                          in.grade_rad, in.recuperation));
    const double t_next = t + period;
    rec.record(t, x, t_next, nx);
    while (next_light < in.light_count && nx.s_m >= in.lights[next_light].position_m) {
      const double span = nx.s_m - x.s_m;
      const double f = span > 0.0 ? (in.lights[next_light].position_m - x.s_m) / span : 0.0;
      if (p.arrivals < kMaxLights) p.arrival_s[static_cast<unsigned>(p.arrivals++)] = t + f * period;
      ++next_light;
    }
    if (nx.v_mps > p.max_speed_mps) p.max_speed_mps = nx.v_mps;
    x = nx;
    t = t_next;
    if (x.s_m >= in.route_end_m) {
      p.finished = true;
      p.travel_time_s = t - in.t0_s;
      break;
    }
  }
  rec.finish();
  return p;
}

}  // namespace gw::fw
