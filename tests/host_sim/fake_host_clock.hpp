// A hal::Clock for host-side unit tests: time moves only when the test says so, and a sleep
// wakes `wake_latency_ns` after its deadline (or at once, that late, when the deadline has
// passed), as a loaded machine wakes a sleeper late.
#pragma once

#include <algorithm>
#include <cstdint>

#include "hal/clock.hpp"

namespace gw::sim::testing {

class FakeHostClock final : public hal::Clock {
 public:
  std::uint64_t now_ns() const override { return now_; }
  bool sleep_until_ns(std::uint64_t deadline_ns) override {
    now_ = std::max(now_, deadline_ns) + wake_latency_ns;
    return true;
  }
  bool free_running() const override { return true; }
  std::uint64_t monotonic_raw_ns() const override { return now_; }
  std::uint64_t thread_cpu_time_ns() const override { return 0; }

  void advance_ns(std::uint64_t d) { now_ += d; }
  std::uint64_t wake_latency_ns = 0;

 private:
  std::uint64_t now_ = 1'000'000'000;
};

}  // namespace gw::sim::testing
