#include "sim_host/ecu_main/traced_port.hpp"

#include <chrono>

namespace gw::sim {

void TracedPort::record(const hal::CanFrame& f) {
  if (writer_ == nullptr) return;
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  (void)writer_->record(static_cast<std::uint64_t>(us), f);
}

hal::Status TracedPort::send(const hal::CanFrame& f) {
  const hal::Status s = inner_->send(f);
  if (s == hal::Status::ok) record(f);
  return s;
}

hal::Status TracedPort::receive(hal::CanFrame& f, std::uint64_t timeout_us) {
  if (has_pending_) {
    has_pending_ = false;
    f = pending_;
    return hal::Status::ok;
  }
  const hal::Status s = inner_->receive(f, timeout_us);
  if (s == hal::Status::ok) record(f);
  return s;
}

bool TracedPort::wait_for_frame(std::uint64_t timeout_us) {
  if (has_pending_) return true;
  if (inner_->receive(pending_, timeout_us) != hal::Status::ok) return false;
  record(pending_);
  has_pending_ = true;
  return true;
}

}  // namespace gw::sim
