#include "sim_host/host_sim/host_channel.hpp"

#include "can_dbc/greenwave_dbc.hpp"

#include <time.h>

namespace gw::sim {

std::uint64_t wall_clock_us() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec) / 1000ULL;
}

HostChannel::HostChannel(int node, std::unique_ptr<hal::CanPort> port, HostTrace* trace, std::size_t trace_index)
    : node_(node), port_(std::move(port)), trace_(trace), trace_index_(trace_index) {
  // The host blocks on a channel only for the ECU's EcuTickDone (lockstep gather): the ECU's
  // earlier frames of the tick stay queued instead of waking the host once each.
  port_->set_wakeup_filter(hal::CanFilter{dbc::EcuTickDone::kId, hal::kCanSffMask | hal::kCanEffFlag | hal::kCanRtrFlag});
}

bool HostChannel::send(const hal::CanFrame& f) {
  if (port_->send(f) != hal::Status::ok) {
    ++send_failures_;
    return false;
  }
  if (trace_) trace_->record(trace_index_, trace_time_us(), f);
  return true;
}

hal::Status HostChannel::receive(hal::CanFrame& f, std::uint64_t timeout_us) {
  const hal::Status st = port_->receive(f, timeout_us);
  if (st == hal::Status::ok && trace_) trace_->record(trace_index_, trace_time_us(), f);
  return st;
}


}  // namespace gw::sim
