// Discrete-time PID-CACC of paper eq. (11) (after Ploeg et al. 2011) for the 10 ms control
// task, with saturation, anti-windup and a defined fallback when V2V beacons are missing.
//
// Continuous law (eq. 11), with e = d − r − h·v (eqs. 7, 9):
//     h·u̇ = −u + k_p·e + k_d·ė + k_a·ë + u_{i−1}
// Measured inputs only — no numerical differentiation:
//     ė = ḋ − h·a                         (radar relative speed ḋ = v_{i−1} − v_i)
//     ë = a_{i−1} − a − h·ȧ,  ȧ = (u − a)/τ   (eq. 8; Ploeg et al. 2011)
// The ȧ term feeds u back into its own derivative, h·u̇ = −(1 + k_a·h/τ)·u + w', where w'
// collects everything that is measured. Discretisation: exact zero-order hold of that
// first-order ODE with w' held over the period T,
//     u_{k+1} = α·u_k + β·w'_k,   λ = (1 + k_a·h/τ)/h,  α = e^{−λT},  β = (1 − α)/(λ·h).
// With k_a = 0 this is the textbook u_{k+1} = e^{−T/h}·u_k + (1 − e^{−T/h})·w_k; with k_a > 0
// it stays exact for the stiff self-feedback (λ = 11.4 /s for the paper's gains) instead of
// treating it explicitly. u_{k+1} is commanded at once (it depends only on samples up to k).
//
// Anti-windup: u is both the only controller state and the output. It is clamped to
// [a_min, a_max] after every update, so the filter never integrates beyond the limits and
// leaves saturation as soon as w' comes back inside them (state clamping, equivalent to
// back-calculation with infinite gain).
//
// Gap convention: `gap_m` is the radar's bumper-to-bumper distance, i.e. eq. (9)'s
// s_{i−1} − s_i − L_i with s the rear-bumper position (see gap_from_rear_positions()).
//
// V2V degradation (beacon age = now − time the predecessor sampled it):
//   - age ≤ beacon_hold_s            → Cacc: u_{i−1} held, a_{i−1} extrapolated along the
//     predecessor's own driveline, â = u + (a − u)·e^{−age/τ_{i−1}} (exact if its command was
//     constant since the beacon). Normal operation between 10 Hz beacons.
//   - hold < age ≤ beacon_timeout_s  → CaccHold: same extrapolation, feed-forward weight
//     faded linearly from 1 at `hold` to 0 at `timeout`; the headway starts to open.
//   - no beacon yet, or age > timeout → Acc: radar-only, u_{i−1} and a_{i−1} dropped (weight
//     0), headway acc_headway_s.
//   - a fresh beacon (age ≤ hold) brings Cacc back; the weight ramps 0 → 1 in
//     feedforward_ramp_s and the headway closes at headway_rate_sps.
// Bumpless: u is a filter state, so it never jumps; the effective headway is rate-limited,
// and it enters e but not ė (derivative on measurement), so a headway change adds no step
// to the derivative term. The closed-loop poles do not depend on the mode (the feed-forward
// only acts through the predecessor's signals), so every mode is internally stable when
// Cacc is.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/control/cacc_params.hpp"

namespace gw::fw {

enum class CaccMode : std::uint8_t { cacc = 0, cacc_hold = 1, acc = 2 };

const char* to_string(CaccMode mode);

// What the ECU has at one control tick.
struct CaccInputs {
  double gap_m = 0.0;          // radar: d_i (bumper to bumper)
  double gap_rate_mps = 0.0;   // radar: ḋ_i = v_{i−1} − v_i
  double speed_mps = 0.0;      // own v_i
  double accel_mps2 = 0.0;     // own a_i
  bool beacon_received = false;       // a V2V beacon has ever been received (and passed E2E)
  double beacon_age_s = 0.0;          // age of the latest beacon's content
  double pred_command_mps2 = 0.0;     // u_{i−1} from that beacon
  double pred_accel_mps2 = 0.0;       // a_{i−1} from that beacon
};

struct CaccOutput {
  double command_mps2 = 0.0;     // u_i: to the driveline and into the own V2V beacon
  CaccMode mode = CaccMode::acc;
  double spacing_error_m = 0.0;  // e with the effective headway
  double headway_s = 0.0;        // effective (rate-limited) headway
  double feedforward_weight = 0.0;
  bool saturated = false;
};

class CaccController {
 public:
  explicit CaccController(const CaccParams& params);

  // Starts (or restarts) in Acc with command u0 (e.g. the current acceleration, for a
  // bumpless hand-over from the tracker or the driver). The effective headway starts at
  // acc_headway_s, or at the CACC headway h when at_standstill (there h·v = 0, so both
  // are equally safe, and the platoon launch is not slowed by a headway ramp).
  void reset(double u0_mps2 = 0.0, bool at_standstill = false);

  // Starts as an established CACC follower (mode Cacc, full feed-forward, headway h) with
  // command u0: for a simulation that begins in platoon equilibrium. The next step() still
  // classifies the beacon and degrades at once if there is none.
  void reset_engaged(double u0_mps2 = 0.0);

  // One control period.
  CaccOutput step(const CaccInputs& in);

  const CaccParams& params() const { return params_; }
  CaccMode mode() const { return mode_; }
  double command() const { return u_; }

 private:
  CaccMode classify(const CaccInputs& in) const;

  CaccParams params_;
  double u_ = 0.0;          // filter state = commanded acceleration u_i
  double headway_ = 0.0;    // effective headway [s]
  double ff_weight_ = 0.0;  // V2V feed-forward weight in [0, 1]
  CaccMode mode_ = CaccMode::acc;
};

// RAM budget of one controller instance (docs/spec.md §3.1: sizeof reported and asserted).
inline constexpr std::size_t kCaccControllerBudgetBytes = 192;
static_assert(sizeof(CaccController) <= kCaccControllerBudgetBytes,
              "CaccController exceeds its RAM budget");

}  // namespace gw::fw
