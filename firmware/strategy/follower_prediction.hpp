// Prediction of a follower's own trajectory if it tracks its predecessor with CACC (paper
// §3.3): its CACC and its own vehicle model, stepped at the control period against the
// predecessor's planned or predicted profile. The result feeds Conditions 1 and 2 and, if the
// vehicle stays a follower, is the profile it hands on to its own successor.
//
// V2V in the prediction is ideal (fresh every period) and the predecessor's command u_{i−1}
// is taken equal to its profile acceleration: a profile carries a, not u.
#pragma once

#include <array>

#include "firmware/control/cacc_params.hpp"
#include "firmware/model/energy_model.hpp"
#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/strategy/motion_profile.hpp"

namespace gw::fw {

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
  const gw::model::SignalTiming* lights = nullptr;
  int light_count = 0;
};

struct Prediction {
  bool finished = false;  // reached route_end_m before t_max
  double travel_time_s = 0.0;
  gw::model::EnergyAccount energy{};
  std::array<double, kMaxLights> arrival_s{};
  int arrivals = 0;
  double min_gap_m = 1e300;
  double max_speed_mps = 0.0;
};

// Fills `out` (origin = predicted) and returns the prediction's figures.
Prediction predict_following(const PredictionSetup& setup, const MotionProfile& predecessor, MotionProfile& out);

}  // namespace gw::fw
