// libFuzzer target: the scenario loader (sim_host/scenario), TOML text to a validated
// Scenario. Any text either loads or is refused with a ScenarioError naming the source; any
// other exception escapes, and libFuzzer reports it as a crash. A loaded scenario holds only
// finite numbers where the runs divide or step by them.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const sim::Scenario s = sim::parse_scenario(text, "fuzz.toml");
    for (double x : {s.route.length_m, s.route.step_m, s.route.speed_limit_mps, s.route.t_max_s,
                     s.rates.control_period_s, s.rates.v2v_hz, s.rates.spat_hz, s.cacc.headway_s})
      if (!std::isfinite(x) || x <= 0.0) fuzz::fail("a loaded scenario has a non-finite or non-positive quantity");
    if (s.platoon.empty()) fuzz::fail("a loaded scenario has an empty platoon");
  } catch (const sim::ScenarioError& e) {
    if (std::string(e.what()).rfind("fuzz.toml", 0) != 0) fuzz::fail("a scenario error that does not name the file");
  }
  return 0;
}
