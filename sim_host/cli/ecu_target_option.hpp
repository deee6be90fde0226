// `greenwave run --ecu-target qemu:K` (docs/target.md "A platoon run with a target ECU"):
// vehicle K's ECU is the Cortex-M7 image under QEMU, the other ECUs are greenwave-ecu
// processes on ubus, all in one lockstep run.
#pragma once

#include <string>

#include "sim_host/cli/run_command.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

struct EcuTarget {
  int node = 0;        // 1-based vehicle
  std::string image;   // greenwave-ecu-m7.elf
  std::string qemu;    // qemu-system-arm, full path
};

// Checks --ecu-target against the run's other options and the scenario, and finds QEMU and
// the image; "" when the run can go ahead (out filled), else the message (exit 2).
std::string check_ecu_target(const RunOptions& o, const Scenario& s, EcuTarget& out);

}  // namespace gw::sim
