// A CanPort that forwards to another one chosen at init(). The ISO-TP channels bind a port
// reference at construction, but the node's port is only known at init (the node is a static
// object of the ECU image); this indirection lets both be true.
#pragma once

#include <cstdint>

#include "hal/can_port.hpp"

namespace gw::fw {

class PortRef final : public hal::CanPort {
 public:
  void bind(hal::CanPort* target) { target_ = target; }
  bool bound() const { return target_ != nullptr; }

  hal::Status send(const hal::CanFrame& frame) override {
    const hal::Status s = target_ != nullptr ? target_->send(frame) : hal::Status::closed;
    if (s == hal::Status::ok) ++sent_;
    return s;
  }
  // Frames sent successfully through this reference (wraps at 2^32; use differences).
  std::uint32_t sent() const { return sent_; }
  hal::Status receive(hal::CanFrame& frame, std::uint64_t timeout_us) override {
    return target_ != nullptr ? target_->receive(frame, timeout_us) : hal::Status::closed;
  }
  hal::CanErrorState error_state() const override {
    return target_ != nullptr ? target_->error_state() : hal::CanErrorState{};
  }

 private:
  hal::CanPort* target_ = nullptr;
  std::uint32_t sent_ = 0;
};

}  // namespace gw::fw
