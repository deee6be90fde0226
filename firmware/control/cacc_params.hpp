// Calibration of the PID-CACC (paper §3.2, eqs. 7–11, after Ploeg et al. 2011) and its
// degraded modes. Plain data: the values come from the scenario file ([cacc], [rates] and the
// vehicle class), never from code; the defaults below are docs/spec.md §2's.
#pragma once

#include "firmware/model/vehicle_params.hpp"

namespace gw::fw {

// K = [k_p k_d k_a] of eq. (11): u̇ = −u/h + (k_p·e + k_d·ė + k_a·ë)/h + u_{i−1}/h.
struct CaccGainSet {
  double kp = 0.0;  // [1/s²]  on spacing error e      [m]
  double kd = 0.0;  // [1/s]   on its rate ė           [m/s]
  double ka = 0.0;  // [-]     on its second rate ë    [m/s²]
};

// The paper's gains (§3.2 / §4: "K = [0.001 10 1] for both scenarios").
inline constexpr CaccGainSet kPaperGains{0.001, 10.0, 1.0};

// Tuned preset, designed with sim_host/analysis (`greenwave stability`), τ = 0.1 s, h = 0.7 s:
// poles −0.725, −1, −1.43, −8.27 /s (all real, ζ = 1; slowest time constant 1.38 s, against
// k_d/k_p = 10⁴ s for the paper preset, which in effect never corrects a spacing error);
// ‖Γ‖∞ = 1 (string stable) for every V2V delay θ ≤ 0.15 s, down to h = 0.38 s at θ = 0.1 s;
// radar-only ACC fallback string stable for acc_headway ≥ 1.85 s. Found by a grid search over
// k_p ∈ [0.1, 1], k_d ∈ [0.5, 2], k_a ∈ [0, 0.2] requiring ‖Γ‖∞ ≤ 1 at θ = 0.1 s and ζ ≥ 0.7,
// preferring the fastest slowest pole with moderate gains.
inline constexpr CaccGainSet kTunedGains{0.6, 1.5, 0.0};

// Ploeg et al. 2011's published, experimentally string-stable gains (k_a = 0).
inline constexpr CaccGainSet kPloeg2011Gains{0.2, 0.7, 0.0};

struct CaccParams {
  CaccGainSet gains = kPaperGains;
  double headway_s = 0.7;        // h   (eq. 7, docs/spec.md §2: Ploeg et al. 2011)
  double standstill_m = 2.0;     // r_i (eq. 7)
  // L_i of eq. (9). The controller itself works on the radar's bumper-to-bumper gap d_i and
  // never needs L; it is kept here so that gap_from_positions() states the convention once.
  double length_m = 4.5;
  double driveline_lag_s = 0.1;  // τ of the own driveline, eq. (8): ȧ = (u − a)/τ
  // Predecessor's driveline lag, used only to extrapolate its acceleration between beacons.
  // Unknown to a real follower unless broadcast; the default assumes a homogeneous string.
  double predecessor_lag_s = 0.1;
  double accel_min_mps2 = -4.0;  // saturation limits of the command u (docs/spec.md §2)
  double accel_max_mps2 = 4.0;
  double period_s = 0.01;        // control period T (docs/spec.md §2: 10 ms)
  double acc_headway_s = 1.4;    // radar-only ACC fallback headway ([cacc] acc_headway_s)
  double beacon_hold_s = 0.3;    // age ≤ hold: CACC on the (extrapolated) latest beacon
  double beacon_timeout_s = 1.0; // hold < age ≤ timeout: CaccHold (fade); beyond: ACC
  // Bumpless transitions (see cacc_controller.hpp): how fast the effective headway may move
  // between h and acc_headway_s, and how long the V2V feed-forward takes to fade back in.
  double headway_rate_sps = 0.25;    // [s of headway per s]: 0.7 → 1.4 s in 2.8 s
  double feedforward_ramp_s = 1.0;   // 0 → full feed-forward in 1 s after recovery
};

// Builds the firmware calibration from a vehicle's parameters (limits, L, τ).
constexpr CaccParams make_cacc_params(const CaccGainSet& gains, const gw::model::VehicleParams& v,
                                      double headway_s, double standstill_m) {
  CaccParams p{};
  p.gains = gains;
  p.headway_s = headway_s;
  p.standstill_m = standstill_m;
  p.length_m = v.length_m;
  p.driveline_lag_s = v.driveline_lag_s;
  p.predecessor_lag_s = v.driveline_lag_s;
  p.accel_min_mps2 = v.accel_min_mps2;
  p.accel_max_mps2 = v.accel_max_mps2;
  return p;
}

// Eq. (9)'s inter-distance d_i = s_{i−1} − s_i − L_i holds with s the REAR-bumper position
// (Ploeg et al. 2011's convention): then s_{i−1} − s_i − L_i is exactly the bumper-to-bumper
// gap a radar measures. A plant that tracks FRONT-bumper positions must subtract the
// predecessor's length instead; both give the same physical gap.
constexpr double gap_from_rear_positions(double s_prev_rear_m, double s_own_rear_m,
                                         double own_length_m) {
  return s_prev_rear_m - s_own_rear_m - own_length_m;
}
constexpr double gap_from_front_positions(double s_prev_front_m, double s_own_front_m,
                                          double prev_length_m) {
  return s_prev_front_m - s_own_front_m - prev_length_m;
}

}  // namespace gw::fw
