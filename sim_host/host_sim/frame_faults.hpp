// The one seam through which faults enter a bus run (docs/campaigns.md): the host simulator
// passes every frame it sends or receives on a vehicle channel, every radar reading and every
// V2V transmission through this interface before it acts on it. The lockstep frames (SimSync,
// EcuTickDone) model simulated time, not the vehicle network, and never pass through it.
// sim_host/faults/FaultInjector implements it from a seeded FaultSpec; no faults = no object.
#pragma once

#include <cstddef>
#include <vector>

#include "hal/can_frame.hpp"

namespace gw::sim {

class FrameFaults {
 public:
  virtual ~FrameFaults() = default;
  // The platoon is released (faults act from here on; the planning phase is left alone).
  virtual void on_release() = 0;
  // Host → ECU frame f for channel k (0-based) in run tick `tick` at simulated time t_s:
  // appends what goes on the wire now (nothing, f, f twice, f changed); held frames come
  // back through down_due.
  virtual void down(std::size_t k, const hal::CanFrame& f, long tick, double t_s, std::vector<hal::CanFrame>& out) = 0;
  // Frames due on channel k at the start of tick (held ones, a babbling node's).
  virtual void down_due(std::size_t k, long tick, double t_s, std::vector<hal::CanFrame>& out) = 0;
  // ECU → host frame f from channel k: appends what the host receives now.
  virtual void up(std::size_t k, const hal::CanFrame& f, long tick, double t_s, std::vector<hal::CanFrame>& out) = 0;
  virtual void up_due(std::size_t k, long tick, std::vector<hal::CanFrame>& out) = 0;
  // The radio loses the beacon vehicle k (0-based) transmitted at t_s before the relay sees it.
  virtual bool v2v_lost(std::size_t k, double t_s) = 0;
  // The radar reading of vehicle k at t_s (valid = a target, gap to it in m), changed in place.
  virtual void radar(std::size_t k, double t_s, bool& valid, double& gap_m) = 0;
  // 1-based node to power-cycle now (once), or 0.
  virtual int restart_due(double t_s) = 0;
  // 1-based node whose ECU process to stall now (once), or 0; how long [ms of real time].
  virtual int stall_due(double t_s) = 0;
  virtual double stall_ms() const = 0;
};

}  // namespace gw::sim
