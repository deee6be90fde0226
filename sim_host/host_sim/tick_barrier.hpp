// The lockstep master's per-channel barrier for one tick: the tick is complete when the ECU's
// EcuTickDone(tick) has arrived AND as many of its other frames as that EcuTickDone counts
// (FramesSent). The count, not the order: a bus may deliver EcuTickDone first — CAN
// arbitration lets its lower ID win, and an SMP vcan delivers per CPU (seen in vm.bus_run_vcan).
#pragma once

#include <cstdint>

namespace gw::sim {

class TickBarrier {
 public:
  // Every frame the ECU sent on the channel during the tick, in the order received.
  void on_frame() { ++received_; }
  // Its EcuTickDone(tick), which counted `frames_sent` frames before itself.
  void on_tick_done(std::uint32_t frames_sent) {
    done_seen_ = true;
    expected_ = frames_sent;
  }
  bool complete() const { return done_seen_ && received_ >= expected_; }
  bool tick_done_seen() const { return done_seen_; }
  std::uint32_t received() const { return received_; }
  std::uint32_t expected() const { return expected_; }

 private:
  bool done_seen_ = false;
  std::uint32_t received_ = 0;
  std::uint32_t expected_ = 0;
};

}  // namespace gw::sim
