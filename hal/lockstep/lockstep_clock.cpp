#include "hal/lockstep/lockstep_clock.hpp"

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::hal {

LockstepClock::LockstepClock(CanPort& bus, const Clock& host, std::uint64_t period_ns)
    : bus_(&bus), host_(&host), port_(*this), period_ns_(period_ns) {}

bool LockstepClock::is_release_frame(const CanFrame& f, Release& r) {
  if (f.id != dbc::SimSync::kId || f.extended || f.rtr || f.fd) return false;
  dbc::SimSync m;
  if (dbc::unpack(f.data, f.len, m) != dbc::Status::ok) return false;
  r.index = m.command == dbc::SimSyncCommand::run ? m.tick : hold_releases_++;
  r.time_ns = now_ns_ + period_ns_;
  return true;
}

Wake LockstepClock::next_release(Release& r, std::uint64_t timeout_us) {
  tick_over_ = false;
  if (release_queued_) {
    r = queued_;
    return Wake::release;
  }
  for (;;) {
    if (count_ == kQueueCapacity) return Wake::frames;
    CanFrame f;
    if (bus_->receive(f, timeout_us) != Status::ok) return count_ > 0 ? Wake::frames : Wake::none;
    queue_[(head_ + count_) % kQueueCapacity] = f;
    ++count_;
    if (is_release_frame(f, queued_)) {
      release_queued_ = true;
      r = queued_;
      return Wake::release;
    }
  }
}

Status LockstepClock::deliver(CanFrame& frame) {
  if (tick_over_ || count_ == 0) return Status::timeout;
  frame = queue_[head_];
  head_ = (head_ + 1) % kQueueCapacity;
  --count_;
  if (count_ == 0 && release_queued_) {
    release_queued_ = false;
    tick_over_ = true;
    now_ns_ += period_ns_;
    ++releases_;
  }
  return Status::ok;
}

}  // namespace gw::hal
