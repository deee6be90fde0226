// The paper's reported figures (Zhen et al. 2022, §4 and Table 2), printed beside ours.
// Absolute Wh are not comparable (docs/spec.md §1: the paper's Wh are about 10× the model's own);
// relative I→II changes and the leader structure are.
#pragma once

#include <string_view>

namespace gw::sim {

struct PaperFigures {
  double avg_energy_wh;
  double avg_travel_time_s;
  double hc_energy_wh;
  const char* max_speed;
  const char* leaders;
};

inline constexpr PaperFigures kPaperScenarioI{1812.965, 234.86, 2953.2, "< 51 km/h",
                                              "1st, 12th (Condition 1), 16th HC (Condition 2)"};
inline constexpr PaperFigures kPaperScenarioII{1473.99, 305.85, 1265.7, "~ 42 km/h",
                                               "1st, 11th (Condition 1), 16th HC (Condition 2)"};
// Paper §4: from I to II, energy −339 Wh/veh (≈ −19 %), travel time +71 s/veh (≈ +30 %).
inline constexpr double kPaperEnergyChangePct = (1473.99 - 1812.965) / 1812.965 * 100.0;
inline constexpr double kPaperTimeChangePct = (305.85 - 234.86) / 234.86 * 100.0;

// Figures for a scenario name, or nullptr if it is not one of the paper's.
inline const PaperFigures* paper_figures_for(std::string_view scenario) {
  if (scenario == "paper-I") return &kPaperScenarioI;
  if (scenario == "paper-II") return &kPaperScenarioII;
  return nullptr;
}

}  // namespace gw::sim
