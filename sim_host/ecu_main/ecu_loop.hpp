// The ECU process's main loop around one EcuNode: wait for the clock's next release and run
// it, whatever the clock (sim_host/clock_mode: lockstep SimSync releases, or real-time
// absolute-deadline releases every 10 ms on CLOCK_MONOTONIC, no drift); between releases,
// when the clock has idle time, the plan transfer's consecutive frames at STmin.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/clock.hpp"

namespace gw::sim {

enum class EcuExit { stopped, host_gone, signalled };

struct LoopResult {
  EcuExit exit = EcuExit::stopped;
  std::uint64_t skipped_releases = 0;  // real time: releases dropped after an overlong tick (set by the caller)
};

// `stop` is set by the SIGINT/SIGTERM handler; the loop finishes the current release and
// returns. clock: the one the node was initialised with. The host is gone when no frame
// came for host_timeout_s (host clock).
LoopResult run_ecu(gw::fw::EcuNode& node, hal::Clock& clock, double host_timeout_s, const std::atomic<bool>& stop);

// One line: ticks, control exec min/mean/max [µs], overruns, deadline misses, E2E drops, ...
std::string stats_summary(const gw::fw::EcuNode& node, const LoopResult& r);
// "RAM: EcuNode <bytes> B (static), stack budget control 8192 B, ..."
std::string ram_report();

}  // namespace gw::sim
