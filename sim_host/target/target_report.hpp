// The target ECU image's report (its console at the host's Stop, ecu_image_main.cpp) as the
// same JSON a greenwave-ecu process writes with --stats-json (ecu_stats_json), so that
// `greenwave profile`, bus_report.json and summary.json read both alike. Times on the target
// are its SysTick clock: under QEMU -icount shift=N, ns = instructions × 2^N; "target" adds the
// instruction counts per task and the conversion to the stated core clock (docs/target.md).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace gw::sim {

// Null when the console has no complete report ("ecu-image done" missing: the image faulted
// or was killed); `why` then says what the console shows.
nlohmann::json target_stats_json(const std::string& console, int icount_shift, std::string& why);

// The target's core clock the instruction counts are converted at, and the cycles per
// instruction assumed (docs/target.md "Timing": a Cortex-M7 at 600 MHz, dual-issue, CPI 1
// stated as a round figure between its best case 0.5 and a flash-wait-state-bound 1.5).
inline constexpr double kTargetCoreHz = 600e6;
inline constexpr double kTargetCpi = 1.0;

}  // namespace gw::sim
