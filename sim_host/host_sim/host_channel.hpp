// One vehicle channel as the host sees it: the CAN port, the E2E sender/receiver state of
// the host on that channel, and the channel's candump log (every frame sent or received,
// handed to the HostTrace writer thread).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "hal/can_port.hpp"
#include "sim_host/host_sim/host_trace.hpp"

namespace gw::sim {

// Wall-clock timestamp of a log line, µs since the Unix epoch (as candump -l).
std::uint64_t wall_clock_us();

class HostChannel {
 public:
  // trace null = no log; else this channel's frames go to trace's log number trace_index.
  HostChannel(int node, std::unique_ptr<hal::CanPort> port, HostTrace* trace, std::size_t trace_index);

  int node() const { return node_; }
  // Sends and logs one frame; false if the port refused it (counted).
  bool send(const hal::CanFrame& f);
  // Lockstep: the port's wakes of sleeping ECUs wait for flush_wakes(), so that one call at
  // the end of the tick wakes every ECU of a wake group (hal::CanPort::defer_wakes).
  void defer_wakes(bool on) { port_->defer_wakes(on); }
  void flush_wakes() { port_->flush_wakes(); }
  // Receives one frame (timeout 0 = poll) and logs it.
  hal::Status receive(hal::CanFrame& f, std::uint64_t timeout_us);
  // Lockstep: the log's timestamps become bus time, `tick_start_us` for the tick's first
  // frame on this channel and one µs more for each next one (docs/trace_inspection.md).
  // Without a call the log carries wall-clock time (real-time runs).
  void begin_trace_tick(std::uint64_t tick_start_us) {
    simulated_time_ = true;
    tick_start_us_ = tick_start_us;
    in_tick_ = 0;
  }

  gw::fw::FrameEncoder& encoder() { return encoder_; }
  gw::fw::FrameDecoder& decoder() { return decoder_; }
  std::uint64_t send_failures() const { return send_failures_; }

 private:
  int node_;
  std::unique_ptr<hal::CanPort> port_;
  HostTrace* trace_;
  std::size_t trace_index_;
  gw::fw::FrameEncoder encoder_;
  gw::fw::FrameDecoder decoder_{dbc::Node::host};
  std::uint64_t send_failures_ = 0;
  bool simulated_time_ = false;
  std::uint64_t tick_start_us_ = 0;
  std::uint64_t in_tick_ = 0;
  std::uint64_t trace_time_us() { return simulated_time_ ? tick_start_us_ + in_tick_++ : wall_clock_us(); }
};


}  // namespace gw::sim
