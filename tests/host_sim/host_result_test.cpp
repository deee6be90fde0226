// The bus run's decision text: the ECU's own statement joined with the host's EcuStatus
// reading.
#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace gw::sim
