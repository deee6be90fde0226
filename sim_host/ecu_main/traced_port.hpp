// The ECU process's view of its channel: the backend port, optionally recording every frame
// sent and received as a candump log (wall-clock timestamps, as candump writes them), and a
// blocking wait that keeps the frame it woke up on for the node's next receive — so the main
// loop can sleep in receive(timeout) while EcuNode::service() still reads every frame itself.
#pragma once

#include <memory>
#include <string>

#include "hal/can_port.hpp"
#include "sim_host/trace/candump_writer.hpp"

namespace gw::sim {

class TracedPort final : public hal::CanPort {
 public:
  TracedPort(std::unique_ptr<hal::CanPort> inner, trace::CandumpWriter* writer)
      : inner_(std::move(inner)), writer_(writer) {}

  hal::Status send(const hal::CanFrame& f) override;
  hal::Status receive(hal::CanFrame& f, std::uint64_t timeout_us) override;
  hal::CanErrorState error_state() const override { return inner_->error_state(); }
  void defer_wakes(bool on) override { inner_->defer_wakes(on); }
  void flush_wakes() override { inner_->flush_wakes(); }

  // Blocks up to timeout_us for a frame; true if one is waiting (it is not consumed).
  bool wait_for_frame(std::uint64_t timeout_us);

 private:
  void record(const hal::CanFrame& f);

  std::unique_ptr<hal::CanPort> inner_;
  trace::CandumpWriter* writer_;
  bool has_pending_ = false;
  hal::CanFrame pending_{};
};

}  // namespace gw::sim
