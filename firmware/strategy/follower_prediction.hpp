// Prediction of a follower's own trajectory if it tracks its predecessor with CACC (paper
// §3.3): its CACC and its own vehicle model, stepped at the control period against the
// predecessor's planned or predicted profile. The result feeds Conditions 1 and 2 and, if the
// vehicle stays a follower, is the profile it hands on to its own successor.
//
// V2V in the prediction is ideal (fresh every period) and the predecessor's command u_{i−1}
// is taken equal to its profile acceleration: a profile carries a, not u.
#pragma once

#include <array>

#include "firmware/control/cacc_controller.hpp"
#include "firmware/control/cacc_params.hpp"
#include "firmware/model/energy_model.hpp"
#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/route_lights.hpp"
#include "firmware/strategy/lag_model.hpp"
#include "firmware/strategy/motion_profile.hpp"

namespace gw::fw {

// One work unit of the prediction in a DP slice: this many control periods (≈ 75 ns each on
// the bench machine, so a unit costs about what one DP pass stage does, ≈ 2 µs).
inline constexpr int kPredictionPeriodsPerUnit = 32;

struct PredictionSetup {
  const gw::model::VehicleParams* vehicle = nullptr;
  const gw::model::MotorMap* motor_map = nullptr;
  gw::model::RecuperationModel recuperation = gw::model::RecuperationModel::fiori2016;
  double grade_rad = 0.0;
  CaccParams cacc{};
  double predecessor_length_m = 0.0;
  double s0_m = 0.0, v0_mps = 0.0, t0_s = 0.0;
  double route_end_m = 0.0;
  double t_max_s = 0.0;
  double ds_m = 1.0;
  const RouteLights* lights = nullptr;  // not owned; must outlive the prediction
};

struct Prediction {
  bool finished = false;  // reached route_end_m before t_max
  double travel_time_s = 0.0;
  gw::model::EnergyAccount energy{};
  LightTimes arrival_s{};  // at the lights reached, in route order
  double min_gap_m = 1e300;
  double max_speed_mps = 0.0;
};

// The prediction as resumable work, so the ECU runs it in DP slices: begin, then advance by
// at most a given number of control periods until done. Any split gives the same arithmetic
// in the same order, so the result equals a one-shot run bit for bit.
class FollowerPredictor {
 public:
  // `predecessor` and `out` must outlive the prediction; `out` is filled (origin = predicted).
  void begin(const PredictionSetup& setup, const MotionProfile& predecessor, MotionProfile& out);
  // Steps at most `periods` control periods; true once the prediction is complete.
  bool advance(int periods);
  bool done() const { return done_; }
  const Prediction& result() const { return p_; }

 private:
  void record(double t0, const LagState& x0, double t1, const LagState& x1);
  void finish();

  PredictionSetup in_{};
  const MotionProfile* predecessor_ = nullptr;
  MotionProfile* out_ = nullptr;
  CaccController cacc_{CaccParams{}};
  LagModel model_{1.0, 0.01};
  ProfileTimeCursor cursor_{};
  LagState x_{};
  double t_ = 0.0;
  std::size_t next_light_ = 0;
  int last_point_ = 0;
  bool done_ = true;
  Prediction p_{};
};

// Fills `out` (origin = predicted) and returns the prediction's figures (one-shot).
Prediction predict_following(const PredictionSetup& setup, const MotionProfile& predecessor, MotionProfile& out);

}  // namespace gw::fw
