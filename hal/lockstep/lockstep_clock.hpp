// Lockstep time behind the HAL: the host's SimSync frame (can_dbc/greenwave.dbc) is the
// release, and delivering it steps time by one base period, as PX4's lockstep
// hrt_absolute_time() or ArduPilot SITL's micros64() hand simulated time to modules that never
// branch on it. The firmware receives its frames through port(); wait_release() reads the bus
// until the next SimSync and queues what came before it, so the firmware sees, in bus order,
// the frames of the tick (at the previous tick's time), then the SimSync (time steps), then
// nothing more until it waits for the next release. Release numbers: a Run SimSync's Tick
// (the host's tick, so the 100 ms tasks fall on the ticks every transport uses), the count of
// Hold SimSyncs before release. Firmware rules: no heap, no OS header; the measurement clocks
// are the host's (the `host` clock given at construction).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"

namespace gw::hal {

class LockstepClock final : public Clock {
 public:
  // Frames one wait can queue ahead of the SimSync (one tick's frames on a channel are ≈ 20;
  // a babbling node can send more: the queue then hands them over as Wake::frames).
  static constexpr std::size_t kQueueCapacity = 64;

  // bus: the node's channel; host: the measurement clocks; period_ns: the base period that
  // one SimSync advances. All must outlive the clock.
  LockstepClock(CanPort& bus, const Clock& host, std::uint64_t period_ns);
  LockstepClock(const LockstepClock&) = delete;
  LockstepClock& operator=(const LockstepClock&) = delete;

  // The firmware's view of the channel: sends go straight to the bus, receives come from
  // the queue wait_release() filled.
  CanPort& port() { return port_; }

  std::uint64_t now_ns() const override { return now_ns_; }
  // Time moves only by SimSync: a sleep into the future is a wait for releases (frames
  // before them are dropped from the firmware's view), so the firmware does not call it.
  bool sleep_until_ns(std::uint64_t deadline_ns) override { return deadline_ns <= now_ns_; }
  // Inline, as every virtual here: the class has no key function, so host code built with
  // RTTI (UBSan's vptr check) gets its type info although this library is built without.
  Wake wait_release(Release& r, std::uint64_t timeout_us) override { return next_release(r, timeout_us); }
  bool idle_until_ns(std::uint64_t, std::uint64_t) override { return false; }
  bool free_running() const override { return false; }
  std::uint64_t monotonic_raw_ns() const override { return host_->monotonic_raw_ns(); }
  std::uint64_t thread_cpu_time_ns() const override { return host_->thread_cpu_time_ns(); }
  CpuMark cpu_mark() const override { return host_->cpu_mark(); }

  std::uint64_t releases() const { return releases_; }  // SimSyncs delivered

 private:
  class QueuePort final : public CanPort {
   public:
    explicit QueuePort(LockstepClock& owner) : owner_(&owner) {}
    Status send(const CanFrame& frame) override { return owner_->bus_->send(frame); }
    Status receive(CanFrame& frame, std::uint64_t) override { return owner_->deliver(frame); }
    CanErrorState error_state() const override { return owner_->bus_->error_state(); }

   private:
    LockstepClock* owner_;
  };

  Wake next_release(Release& r, std::uint64_t timeout_us);
  Status deliver(CanFrame& frame);
  // A SimSync the firmware's decoder accepts (standard ID, its DLC, every signal in range).
  bool is_release_frame(const CanFrame& f, Release& r);

  CanPort* bus_;
  const Clock* host_;
  QueuePort port_;
  std::uint64_t period_ns_;
  std::uint64_t now_ns_ = 0;
  std::uint64_t releases_ = 0;
  std::uint64_t hold_releases_ = 0;
  CanFrame queue_[kQueueCapacity] = {};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  bool release_queued_ = false;  // the queue's last frame is a SimSync not yet delivered
  Release queued_{};
  bool tick_over_ = false;       // the SimSync was delivered: nothing more until the next wait
};

}  // namespace gw::hal
