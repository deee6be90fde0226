#include "sim_host/clock_mode/clock_mode.hpp"

#include "firmware/scheduler/task_table.hpp"

namespace gw::sim {

namespace {
constexpr std::uint64_t kBasePeriodNs = std::uint64_t{gw::fw::kBasePeriodUs} * 1000U;
}

const char* to_string(ClockMode m) { return m == ClockMode::lockstep ? "lockstep" : "realtime"; }

std::optional<ClockMode> parse_clock_mode(std::string_view s) {
  if (s == "lockstep") return ClockMode::lockstep;
  if (s == "realtime") return ClockMode::realtime;
  return std::nullopt;
}

EcuClock::EcuClock(ClockMode mode, hal::CanPort& channel)
    : channel_(&channel), host_(mode == ClockMode::realtime ? kBasePeriodNs : 0U) {
  if (mode == ClockMode::lockstep) lockstep_ = std::make_unique<hal::LockstepClock>(channel, host_, kBasePeriodNs);
}

}  // namespace gw::sim
