// Radar target against V2V partner: is the vehicle the radar sees the predecessor whose beacon
// the CACC feeds forward? The beacon carries the predecessor's front position and speed when
// it was sampled; extrapolated over the beacon's age at that speed and less the predecessor's
// length it gives the gap the radar should read. A radar gap shorter than that by more than
// kPartnerGapToleranceM means another vehicle is in between (a cut-in): its acceleration is not
// the beacon's, so the CACC must follow it on the radar alone (ACC, no feed-forward). The
// check is one-sided: a beacon that arrives late reports the predecessor further back, which
// shortens the expected gap, never the radar's. The verdict changes only after it has held
// for kPartnerConfirmS, so single noisy readings do not switch the controller.
// Named defaults (ours): the tolerance is well above the beacon's quantisation (0.1 m
// position, 0.02 m/s speed over ≤ 0.2 s) and radar noise, and below the shortest car (≈ 3 m).
// No I/O: the control task and the tests call it directly.
#pragma once

namespace gw::fw {

inline constexpr double kPartnerGapToleranceM = 3.0;
inline constexpr double kPartnerConfirmS = 0.1;

struct RadarPartnerInputs {
  double now_s = 0.0;
  double own_position_m = 0.0;   // front bumper, route coordinates
  bool radar_valid = false;
  double radar_gap_m = 0.0;      // bumper to bumper
  bool beacon_valid = false;     // a usable beacon with the predecessor's position and speed
  double beacon_age_s = 0.0;
  double pred_position_m = 0.0;  // the predecessor's front when the beacon was sampled
  double pred_speed_mps = 0.0;
  double pred_length_m = 0.0;
};

class RadarPartnerCheck {
 public:
  void reset() { foreign_ = false, pending_ = false; }
  // One control period; returns true while the radar target is taken to be another vehicle
  // than the V2V partner. Without a radar target or a usable beacon there is nothing to
  // compare and the verdict is "partner".
  bool update(const RadarPartnerInputs& in);
  bool foreign() const { return foreign_; }

 private:
  bool foreign_ = false;
  bool pending_ = false;   // the raw verdict has differed from foreign_ since since_s_
  double since_s_ = 0.0;
};

}  // namespace gw::fw
