// Signal phase at exact switching instants, with the paper's [t_green, t_red) convention.
#include <gtest/gtest.h>

#include "firmware/model/signal_timing.hpp"

using gw::model::SignalPhase;
using gw::model::SignalTiming;

TEST(SignalTiming, PaperLightOneSwitchingInstants) {
  const SignalTiming l{600.0, 72.0, 88.0, 0.0};  // green [0,72), red [72,160), green [160,232) …
  EXPECT_EQ(l.phase_at(0.0), SignalPhase::green);
  EXPECT_EQ(l.phase_at(71.999), SignalPhase::green);
  EXPECT_EQ(l.phase_at(72.0), SignalPhase::red);  // t_red belongs to red
  EXPECT_EQ(l.phase_at(159.999), SignalPhase::red);
  EXPECT_EQ(l.phase_at(160.0), SignalPhase::green);  // t_green belongs to green
  EXPECT_DOUBLE_EQ(l.time_to_change(0.0), 72.0);
  EXPECT_DOUBLE_EQ(l.time_to_change(72.0), 88.0);
  EXPECT_DOUBLE_EQ(l.time_to_change(100.0), 60.0);
  EXPECT_DOUBLE_EQ(l.next_green_start(100.0), 160.0);
  EXPECT_DOUBLE_EQ(l.next_green_start(10.0), 10.0);
}

TEST(SignalTiming, OffsetAndNegativeTime) {
  const SignalTiming l{2000.0, 75.0, 95.0, 20.0};  // green starts at 20 s; cycle 170 s
  EXPECT_EQ(l.phase_at(19.999), SignalPhase::red);  // last part of the previous cycle's red
  EXPECT_EQ(l.phase_at(20.0), SignalPhase::green);
  EXPECT_EQ(l.phase_at(95.0), SignalPhase::red);    // 20 + 75
  EXPECT_EQ(l.phase_at(190.0), SignalPhase::green); // 20 + 170
  EXPECT_DOUBLE_EQ(l.time_to_change(0.0), 20.0);
}
