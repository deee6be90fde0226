// Radar target against V2V partner (firmware/control/radar_partner.hpp): the radar gap against
// the gap the beacon's position gives, the one-sided tolerance and the confirmation time.
#include <gtest/gtest.h>

#include "firmware/control/radar_partner.hpp"

namespace {

using gw::fw::kPartnerConfirmS;
using gw::fw::kPartnerGapToleranceM;
using gw::fw::RadarPartnerCheck;
using gw::fw::RadarPartnerInputs;

// Own front at 100 m; the predecessor (4.5 m long) sampled 0.1 s ago at 120 m and 10 m/s, so
// it is now at 121 m and the radar should read 121 − 4.5 − 100 = 16.5 m.
RadarPartnerInputs at(double now_s, double radar_gap_m) {
  RadarPartnerInputs in;
  in.now_s = now_s;
  in.own_position_m = 100.0;
  in.radar_valid = true;
  in.radar_gap_m = radar_gap_m;
  in.beacon_valid = true;
  in.beacon_age_s = 0.1;
  in.pred_position_m = 120.0;
  in.pred_speed_mps = 10.0;
  in.pred_length_m = 4.5;
  return in;
}

// Runs the check every 10 ms from t0 for `seconds` with one radar gap; returns the verdict.
bool hold(RadarPartnerCheck& c, double t0, double seconds, double gap) {
  bool v = false;
  for (int k = 0; k * 0.01 <= seconds + 1e-9; ++k) v = c.update(at(t0 + k * 0.01, gap));
  return v;
}

TEST(RadarPartner, ThePredecessorWhereTheBeaconSaysIsThePartner) {
  RadarPartnerCheck c;
  EXPECT_FALSE(hold(c, 0.0, 1.0, 16.5));
  EXPECT_FALSE(hold(c, 1.0, 1.0, 16.5 - kPartnerGapToleranceM + 0.01));  // within the tolerance
}

TEST(RadarPartner, ACarInTheGapIsForeignAfterTheConfirmationTime) {
  RadarPartnerCheck c;
  // A 4.5 m car cut in 3 m behind the predecessor: the radar reads 16.5 − 7.5 = 9 m.
  EXPECT_FALSE(c.update(at(0.0, 9.0)));
  EXPECT_FALSE(c.update(at(kPartnerConfirmS / 2, 9.0)));
  EXPECT_TRUE(c.update(at(kPartnerConfirmS, 9.0)));
  EXPECT_TRUE(c.foreign());
  // It leaves: the partner again after the confirmation time, not at once.
  EXPECT_TRUE(c.update(at(1.0, 16.5)));
  EXPECT_FALSE(c.update(at(1.0 + kPartnerConfirmS, 16.5)));
}

TEST(RadarPartner, ASingleShortReadingDoesNotSwitch) {
  RadarPartnerCheck c;
  EXPECT_FALSE(c.update(at(0.0, 9.0)));
  EXPECT_FALSE(c.update(at(0.05, 16.5)));  // the pending verdict is dropped
  EXPECT_FALSE(c.update(at(0.1, 9.0)));
  EXPECT_FALSE(c.update(at(0.15, 9.0)));
  EXPECT_TRUE(c.update(at(0.2, 9.0)));
}

TEST(RadarPartner, OneSided_ALateBeaconOrALongerRadarGapIsNotForeign) {
  RadarPartnerCheck c;
  EXPECT_FALSE(hold(c, 0.0, 1.0, 30.0));  // the radar reads more than expected
  RadarPartnerInputs late = at(2.0, 16.5);
  late.beacon_age_s = 0.1;
  late.pred_position_m = 110.0;  // the beacon reports the predecessor 10 m further back
  for (int k = 0; k < 50; ++k) {
    late.now_s = 2.0 + k * 0.01;
    EXPECT_FALSE(c.update(late));
  }
}

TEST(RadarPartner, NothingToCompareIsThePartner) {
  RadarPartnerCheck c;
  RadarPartnerInputs in = at(0.0, 9.0);
  in.beacon_valid = false;
  for (int k = 0; k < 50; ++k) {
    in.now_s = k * 0.01;
    EXPECT_FALSE(c.update(in));
  }
  in.beacon_valid = true;
  in.radar_valid = false;
  for (int k = 50; k < 100; ++k) {
    in.now_s = k * 0.01;
    EXPECT_FALSE(c.update(in));
  }
}

}  // namespace
