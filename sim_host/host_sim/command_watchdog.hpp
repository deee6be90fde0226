// Driveline command supervision of the simulated vehicles: the driveline takes the ECU's
// SpeedCommand every control period (DBC GenMsgCycleTime); when none has arrived for
// kCommandTimeoutS (the ECU process is stopped, killed, restarting, or the bus is silent),
// it stops holding the last command and decelerates at kCommandLostDecelMps2 until
// commands arrive again, as a driver-assist driveline that loses its controller brings the
// vehicle to a controlled stop. Named defaults of ours: neither the paper nor the DBC sets
// them. 5 periods tolerate a late frame or two (real time) and a few dropped frames; −2 m/s²
// is a firm service brake within every bundled vehicle class's braking (accel_min −2.5 to
// −4 m/s²), so a healthy follower behind, on CACC or ACC, follows it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

inline constexpr double kCommandTimeoutS = 0.05;
inline constexpr double kCommandLostDecelMps2 = -2.0;

// The supervision of every vehicle's driveline, in run ticks of period_s.
class CommandWatchdog {
 public:
  CommandWatchdog(std::size_t vehicles, double period_s)
      : last_command_tick_(vehicles, 0), timeout_ticks_(std::max(1L, std::lround(kCommandTimeoutS / period_s))) {}

  // Vehicle k's SpeedCommand arrived in tick `tick`.
  void on_command(std::size_t k, long tick) { last_command_tick_[k] = tick; }
  // The release: run ticks count from 0.
  void on_release() { std::fill(last_command_tick_.begin(), last_command_tick_.end(), 0L); }
  // Before the plant step of run tick `tick`: a vehicle without a SpeedCommand for
  // timeout_ticks() gets the fallback deceleration, counted in its report.
  void apply(long tick, std::vector<double>& commands, std::vector<EcuReport>& reports) const {
    for (std::size_t k = 0; k < last_command_tick_.size(); ++k)
      if (tick - last_command_tick_[k] >= timeout_ticks_) {
        commands[k] = kCommandLostDecelMps2;
        ++reports[k].command_lost_ticks;
      }
  }
  long timeout_ticks() const { return timeout_ticks_; }

 private:
  std::vector<long> last_command_tick_;
  long timeout_ticks_;
};

}  // namespace gw::sim
