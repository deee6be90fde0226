#include "sim_host/baseline/sumo_yellow.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace gw::sim {

double sumo_default_yellow_s(double v) {
  if (v < kSumoYellowUrbanMaxMps)
    return kSumoYellowMinS + std::max(0.0, std::floor((v - kSumoYellowBaseSpeedMps) * kSumoYellowSPerMps));
  return std::trunc(kSumoYellowStoppingOffsetS + v / 2.0 / kSumoYellowMinDecelMps2);
}

std::string yellow_refusal(const Scenario& s, double yellow_s) {
  if (!(yellow_s >= 0.0)) return fmt::format("the yellow must be ≥ 0 s, not {} s", yellow_s);
  for (std::size_t j = 0; j < s.lights.size(); ++j)
    if (yellow_s >= s.lights[j].green_s)
      return fmt::format("{}: light {} has {} s of green, not more than the baseline corridor's {} s yellow, which is "
                         "the end of the green",
                         s.source_path, j + 1, s.lights[j].green_s, yellow_s);
  return {};
}

}  // namespace gw::sim
