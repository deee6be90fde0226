// The bus run's decision text: the ECU's own statement joined with the host's EcuStatus
// reading.
#include <gtest/gtest.h>

#include <string>

#include "sim_host/host_sim/host_config.hpp"
#include "sim_host/host_sim/host_result.hpp"

namespace gw::sim {
namespace {

TEST(HostResult, EcuDecisionIsJoinedWithTheHostsEcuStatusReading) {
  const std::string bus = "vehicle 4: NEW LEADER (condition 2) — EcuStatus at release: Mode DpTracking, Condition1 "
                          "NotMet, Condition2 Met";
  EXPECT_EQ(with_ecu_decision("vehicle 4: NEW LEADER (condition 2) — Avg(eta_tr) 0.55 < threshold 0.80", bus),
            "vehicle 4: NEW LEADER (condition 2) — Avg(eta_tr) 0.55 < threshold 0.80 | EcuStatus at release: Mode "
            "DpTracking, Condition1 NotMet, Condition2 Met");
  EXPECT_EQ(with_ecu_decision("", bus), bus);  // an attached ECU: the host's reading only
}

// A follower whose beacons come and go changes mode thousands of times: the log keeps the
// first kModeLogCapacity changes in the room reserved before the run and counts the rest.
TEST(HostResult, ModeLogKeepsItsCapacityAndCountsTheRestWithoutGrowing) {
  EcuReport r;
  r.reserve_mode_log();
  const ModeChange* storage = r.modes.data();
  const std::size_t room = r.modes.capacity();
  ASSERT_GE(room, kModeLogCapacity);
  const int extra = 76;
  for (int i = 0; i < static_cast<int>(kModeLogCapacity) + extra; ++i) r.log_mode(0.01 * i, i % 2 == 0 ? 3 : 4);
  EXPECT_EQ(r.modes.size(), kModeLogCapacity);
  EXPECT_EQ(r.modes_not_logged, static_cast<std::uint32_t>(extra));
  EXPECT_EQ(r.modes.data(), storage);  // never reallocated: no allocation in the run phase
  EXPECT_EQ(r.modes.capacity(), room);
  EXPECT_EQ(r.modes.back().mode, static_cast<int>(kModeLogCapacity - 1) % 2 == 0 ? 3 : 4);
}

}  // namespace
}  // namespace gw::sim
