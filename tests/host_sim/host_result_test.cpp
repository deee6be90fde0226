// The bus run's decision text: the ECU's own line (from its log) joined with the host's
// EcuStatus reading.
#include <gtest/gtest.h>

#include <string>

#include "sim_host/host_sim/host_result.hpp"

namespace gw::sim {
namespace {

TEST(HostResult, DecisionLineIsFoundByNodeInAnEcuLog) {
  const std::string log =
      "greenwave-ecu node 12/20 of 'paper-II' on ubus:gw12, lockstep clock, SCHED_OTHER\n"
      "RAM: EcuNode 4477744 B\n"
      "vehicle 1: not this one\n"
      "vehicle 12: follower — predicted following: light 1 @600 m: arrival 61.71 s in green ; Avg(eta_tr) 0.91\n";
  EXPECT_EQ(decision_line_from_ecu_log(log, 12),
            "vehicle 12: follower — predicted following: light 1 @600 m: arrival 61.71 s in green ; Avg(eta_tr) 0.91");
  EXPECT_EQ(decision_line_from_ecu_log(log, 2), "");  // "vehicle 12" is not vehicle 1 or 2
  EXPECT_EQ(decision_line_from_ecu_log("vehicle 3: leader", 3), "vehicle 3: leader");  // no final newline
  EXPECT_EQ(decision_line_from_ecu_log("", 3), "");
}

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
