// Radar target against V2V partner: see radar_partner.hpp.
#include "firmware/control/radar_partner.hpp"

namespace gw::fw {

bool RadarPartnerCheck::update(const RadarPartnerInputs& in) {
  bool raw = false;
  if (in.radar_valid && in.beacon_valid) {
    const double age = in.beacon_age_s > 0.0 ? in.beacon_age_s : 0.0;
    const double expected_gap = in.pred_position_m + in.pred_speed_mps * age - in.pred_length_m - in.own_position_m;
    raw = in.radar_gap_m < expected_gap - kPartnerGapToleranceM;
  }
  if (raw == foreign_) {
    pending_ = false;
    return foreign_;
  }
  if (!pending_) {
    pending_ = true;
    since_s_ = in.now_s;
  }
  if (in.now_s - since_s_ >= kPartnerConfirmS - 1e-9) {
    foreign_ = raw;
    pending_ = false;
  }
  return foreign_;
}

}  // namespace gw::fw
