// Gap guard: the deceleration a vehicle needs now so that its gap to the vehicle ahead never
// falls below a floor, whatever its controller (CACC, ACC fallback, leader tracking) commands.
// The control task lowers the command to it when it is harder; it never raises a command.
//
// Constant-deceleration kinematics (the longitudinal safe distance of Responsibility-Sensitive
// Safety, Shalev-Shwartz, Shammah & Shashua 2017, with the vehicle ahead keeping its measured
// deceleration instead of braking at its maximum). Own speed v, braking b from now on; the
// vehicle ahead at v_p = v + ḋ, braking b_p ≥ 0 (0 when it is not braking or unknown).
// Usable gap g = d − d_floor − w⁺·t_lag, with w = v − v_p the closing speed and t_lag the time
// before a new command acts (driveline lag τ plus one control period).
//   - Ahead not braking (b_p = 0): the closing speed must be gone within g:
//         b ≥ w² / (2·g).
//   - Ahead braking to a stop (stop time t_p = v_p / b_p): both stopped, the gap must be left,
//         b ≥ b₁ = v² / (2·(g + v_p² / (2·b_p))),
//     and if at b₁ the speeds meet while the vehicle ahead still moves (b₁ > b_p and
//     w / (b₁ − b_p) ≤ t_p), the minimum gap is reached then, which needs
//         b ≥ b_p + w² / (2·g).
// g ≤ 0: the floor is already reached; unless the vehicle ahead pulls away faster than
// opening_mps, brake at the vehicle's limit (at a crawl a closing speed can read 0 on the
// radar, and a crawl into the floor is still a crawl into the vehicle ahead).
// b_p comes from the V2V beacon when one is fresh, and from the radar alone otherwise
// (AheadAccelEstimator): a follower that lost its beacons still sees the vehicle ahead brake.
// No I/O: the control task and the tests call both directly.
#pragma once

namespace gw::fw {

struct GapGuardInputs {
  double gap_m = 0.0;            // radar d (bumper to bumper), valid or held
  double gap_rate_mps = 0.0;     // radar ḋ = v_p − v
  double speed_mps = 0.0;        // own v
  double ahead_decel_mps2 = 0.0; // b_p ≥ 0: the vehicle ahead's braking (V2V), 0 if unknown
  double floor_m = 1.0;          // d_floor: the gap defended
  double lag_s = 0.11;           // t_lag: τ + control period
  double opening_mps = 0.05;     // below the floor: pulling away slower than this is not opening
};

// The braking b ≥ 0 [m/s²] that keeps the gap at or above the floor; 0 if none is needed.
// Returns `limit_mps2` (> 0, the vehicle's braking limit) when the floor is reached and the
// gap is not opening, or when more than the limit is needed.
double gap_guard_decel(const GapGuardInputs& in, double limit_mps2);

// The acceleration of the vehicle ahead from the radar alone: a_p = a + d(ḋ)/dt, with ḋ the
// radar's range rate (v_p − v) and a the own measured acceleration. The range rate's
// derivative goes through a first-order low-pass of time constant filter_s (the DBC carries ḋ
// at 0.01 m/s, which one 10 ms difference turns into 1 m/s² steps).
class AheadAccelEstimator {
 public:
  void reset() { have_ = false, rate_dot_ = 0.0; }
  // One valid radar reading at now_s. Returns the estimate.
  double update(double now_s, double gap_rate_mps, double own_accel_mps2, double filter_s);
  // The latest estimate (0 before two readings).
  double accel() const { return have_ ? own_accel_ + rate_dot_ : 0.0; }

 private:
  bool have_ = false;
  double t_s_ = 0.0, rate_ = 0.0, rate_dot_ = 0.0, own_accel_ = 0.0;
};

}  // namespace gw::fw
