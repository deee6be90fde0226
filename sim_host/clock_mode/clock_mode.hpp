// The one clock-mode choice of a run, made where a process is set up (greenwave run,
// greenwave-ecu): lockstep (the host's SimSync is each release, hal/lockstep) or real time
// (CLOCK_MONOTONIC releases every base period, hal/posix). Below this point nothing asks: the
// firmware runs the releases of whatever hal::Clock it is given.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/lockstep/lockstep_clock.hpp"
#include "hal/posix/posix_clock.hpp"

namespace gw::sim {

enum class ClockMode : std::uint8_t { lockstep, realtime };
const char* to_string(ClockMode m);
// "lockstep" / "realtime"; anything else is empty.
std::optional<ClockMode> parse_clock_mode(std::string_view s);

// One ECU's clock over its channel: the clock to init the node with, and the port the node
// must use (the lockstep clock sits between the channel and the firmware).
class EcuClock {
 public:
  EcuClock(ClockMode mode, hal::CanPort& channel);
  hal::Clock& clock() { return lockstep_ ? static_cast<hal::Clock&>(*lockstep_) : host_; }
  hal::CanPort& port() { return lockstep_ ? lockstep_->port() : *channel_; }
  // Real time: releases dropped after an overlong one (hal::PosixClock::skipped_releases).
  std::uint64_t skipped_releases() const { return host_.skipped_releases(); }
  // Real time in one process beside the host: a release now (hal::PosixClock::release_now).
  hal::Release release_now() { return host_.release_now(); }

 private:
  hal::CanPort* channel_;
  hal::PosixClock host_;
  std::unique_ptr<hal::LockstepClock> lockstep_;
};

}  // namespace gw::sim
