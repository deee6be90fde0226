// The ECU process's main loops around one EcuNode: lockstep (sleep in receive, service every
// SimSync) and real time (absolute-deadline release every 10 ms on CLOCK_MONOTONIC, no drift).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/clock.hpp"
#include "sim_host/ecu_main/traced_port.hpp"

namespace gw::sim {

enum class EcuExit { stopped, host_gone, signalled };

struct LoopResult {
  EcuExit exit = EcuExit::stopped;
  std::uint64_t skipped_releases = 0;  // real time: releases dropped after an overlong tick
};

// `stop` is set by the SIGINT/SIGTERM handler; the loops finish the current tick and return.
LoopResult run_lockstep(gw::fw::EcuNode& node, TracedPort& port, hal::Clock& clock, double host_timeout_s,
                        const std::atomic<bool>& stop);
LoopResult run_realtime(gw::fw::EcuNode& node, hal::Clock& clock, double host_timeout_s,
                        const std::atomic<bool>& stop);

// One line: ticks, control exec min/mean/max [µs], overruns, deadline misses, E2E drops, ...
std::string stats_summary(const gw::fw::EcuNode& node, const LoopResult& r);
// "RAM: EcuNode <bytes> B (static), stack budget control 8192 B, ..."
std::string ram_report();

}  // namespace gw::sim
