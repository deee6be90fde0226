// The host side of a bus run (docs/bus_protocol.md): it plays every vehicle's plant, the
// traffic lights (SPaT) and the V2V radio, and is the lockstep master of the ECUs, one per
// channel. It sees ECUs only through their CAN ports, so the same loop drives ECU processes
// on ubus / SocketCAN and EcuNodes in this process on inproc (after_send hook).
//
// One tick n (period T): for every channel, VehicleState + Radar at n·T, SPaT every
// 1/(spat_hz·T) ticks, the due V2V beacons and relayed ISO-TP frames, then SimSync(n); in
// lockstep the ports defer the ECUs' wake-ups and wake them all at once when every channel
// has its SimSync (CanPort::defer_wakes / flush_wakes). Then the host gathers every ECU's
// frames up to EcuTickDone(n) (lockstep) or until the next absolute deadline (real time),
// applies the SpeedCommands, steps the plants to (n+1)·T in plant_substeps exact-ZOH steps
// and records the metrics — the same arithmetic as the in-process platoon run
// (sim_host/runner/platoon_run.cpp).
#pragma once

#include <memory>
#include <vector>

#include "hal/can_port.hpp"
#include "sim_host/host_sim/host_config.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

class HostSimulator {
 public:
  // ports[k] is channel k+1 (vehicle k+1's ECU); one per platoon vehicle.
  HostSimulator(const Scenario& s, HostConfig cfg, std::vector<std::unique_ptr<hal::CanPort>> ports,
                HostHooks hooks = {});
  ~HostSimulator();
  HostSimulator(const HostSimulator&) = delete;
  HostSimulator& operator=(const HostSimulator&) = delete;

  // Planning phase, release, run until every vehicle is past the route end or t_max; then
  // SimSync(Stop) on every channel. On a failure (late/dead ECU, stop flag) the outcome holds
  // the results up to the last completed tick, ok = false and the failing nodes; the candump
  // logs are flushed either way.
  HostOutcome run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gw::sim
