// Discrete PID-CACC: see cacc_controller.hpp for the law, its discretisation and the modes.
#include "firmware/control/cacc_controller.hpp"

#include <algorithm>
#include <cmath>

namespace gw::fw {

const char* to_string(CaccMode mode) {
  switch (mode) {
    case CaccMode::cacc: return "Cacc";
    case CaccMode::cacc_hold: return "CaccHold";
    case CaccMode::acc: return "Acc";
  }
  return "?";
}

CaccController::CaccController(const CaccParams& params) : params_(params) { reset(0.0); }

void CaccController::reset(double u0_mps2, bool at_standstill) {
  u_ = std::clamp(u0_mps2, params_.accel_min_mps2, params_.accel_max_mps2);
  headway_ = at_standstill ? params_.headway_s : params_.acc_headway_s;
  ff_weight_ = 0.0;
  mode_ = CaccMode::acc;
}

void CaccController::reset_engaged(double u0_mps2) {
  u_ = std::clamp(u0_mps2, params_.accel_min_mps2, params_.accel_max_mps2);
  headway_ = params_.headway_s;
  ff_weight_ = 1.0;
  mode_ = CaccMode::cacc;
}

CaccMode CaccController::classify(const CaccInputs& in) const {
  if (!in.beacon_received || !(in.beacon_age_s <= params_.beacon_timeout_s)) return CaccMode::acc;
  if (in.beacon_age_s <= params_.beacon_hold_s) return CaccMode::cacc;
  return CaccMode::cacc_hold;
}

CaccOutput CaccController::step(const CaccInputs& in) {
  const CaccParams& p = params_;
  const double dt = p.period_s;
  mode_ = classify(in);

  // Feed-forward weight and headway target per mode (bumpless transitions).
  double headway_target = p.acc_headway_s;
  switch (mode_) {
    case CaccMode::cacc:
      ff_weight_ = std::min(1.0, ff_weight_ + dt / std::max(p.feedforward_ramp_s, dt));
      headway_target = p.headway_s;
      break;
    case CaccMode::cacc_hold: {
      const double span = std::max(p.beacon_timeout_s - p.beacon_hold_s, dt);
      const double fade = std::clamp((p.beacon_timeout_s - in.beacon_age_s) / span, 0.0, 1.0);
      ff_weight_ = std::min(ff_weight_, fade);
      break;
    }
    case CaccMode::acc:
      ff_weight_ = 0.0;
      break;
  }
  const double max_dh = p.headway_rate_sps * dt;
  headway_ += std::clamp(headway_target - headway_, -max_dh, max_dh);
  const double h = headway_;

  // Predecessor's signals: u held, a extrapolated along its driveline lag (see header).
  double pred_u = 0.0;
  double pred_a = 0.0;
  if (mode_ != CaccMode::acc) {
    const double lag = std::max(p.predecessor_lag_s, 1e-3);
    const double decay = std::exp(-std::max(in.beacon_age_s, 0.0) / lag);
    pred_u = in.pred_command_mps2;
    pred_a = pred_u + (in.pred_accel_mps2 - pred_u) * decay;
  }

  // Eqs. (7), (9) and their derivatives from measurements.
  const double tau = p.driveline_lag_s;
  const double e = in.gap_m - p.standstill_m - h * in.speed_mps;
  const double e_dot = in.gap_rate_mps - h * in.accel_mps2;
  // ë without its −h·u/τ part, which is handled implicitly below.
  const double e_ddot_measured = ff_weight_ * pred_a - in.accel_mps2 + h * in.accel_mps2 / tau;
  const CaccGainSet& k = p.gains;
  const double w = k.kp * e + k.kd * e_dot + k.ka * e_ddot_measured + ff_weight_ * pred_u;

  // Exact ZOH of h·u̇ = −(1 + k_a·h/τ)·u + w (header).
  const double lambda = (1.0 + k.ka * h / tau) / h;
  const double alpha = std::exp(-lambda * dt);
  const double beta = (1.0 - alpha) / (lambda * h);
  const double u_free = alpha * u_ + beta * w;
  u_ = std::clamp(u_free, p.accel_min_mps2, p.accel_max_mps2);  // anti-windup: state clamp

  CaccOutput out{};
  out.command_mps2 = u_;
  out.mode = mode_;
  out.spacing_error_m = e;
  out.headway_s = h;
  out.feedforward_weight = ff_weight_;
  out.saturated = (u_ != u_free);
  return out;
}

}  // namespace gw::fw
