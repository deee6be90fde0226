// End-to-end latency of each ECU's control path as the host sees it: from the host sending a
// Run tick's VehicleState on vehicle k's channel to the first SpeedCommand it receives from
// k after it, on the host's monotonic clock (never the simulated one). It covers the bus both
// ways, the ECU's wait for its control release and the release itself, so in real time it is
// the figure a HIL rig would measure at the driveline. Hold ticks are not timed (the
// standstill command does not use the state). A fixed-size histogram per vehicle and one for
// all (firmware/scheduler/exec_histogram.hpp): nothing is allocated after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "firmware/scheduler/exec_histogram.hpp"

namespace gw::sim {

class CommandLatency {
 public:
  explicit CommandLatency(std::size_t vehicles) : sent_ns_(vehicles, 0), pending_(vehicles, 0), by_node_(vehicles) {}

  void on_state_sent(std::size_t k, std::uint64_t now_ns) {
    if (k >= sent_ns_.size()) return;
    if (pending_[k] == 0) sent_ns_[k] = now_ns;  // a command answers the oldest unanswered state
    pending_[k] = 1;
  }
  void on_command(std::size_t k, std::uint64_t now_ns) {
    if (k >= sent_ns_.size() || pending_[k] == 0) return;
    pending_[k] = 0;
    const std::uint64_t d = now_ns > sent_ns_[k] ? now_ns - sent_ns_[k] : 0U;
    by_node_[k].add(d);
    all_.add(d);
  }

  const gw::fw::ExecHistogram& all() const { return all_; }
  const std::vector<gw::fw::ExecHistogram>& by_node() const { return by_node_; }

 private:
  std::vector<std::uint64_t> sent_ns_;
  std::vector<unsigned char> pending_;
  std::vector<gw::fw::ExecHistogram> by_node_;
  gw::fw::ExecHistogram all_;
};

}  // namespace gw::sim
