#include "tests/planner/legacy/legacy_class_speeds.hpp"

#include <cmath>

namespace gw::fw::legacy {

namespace {
constexpr int kMaxCandidates = 64;
constexpr int kWindowsPerLight = 4;
// Aim 3 % inside a green window: the class lineage's start-up and braking shift its arrival.
constexpr double kWindowAim = 0.03;
}  // namespace

std::array<double, kTimeClasses> class_target_speeds(const PlanningProblem& p, double v_star, double v_top) {
  std::array<double, kMaxCandidates> cand{};
  int n = 0;
  for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) {
    const gw::model::SignalTiming& light = p.lights[static_cast<unsigned>(l)];
    const double d = light.position_m - p.s0_m;
    if (!(d > 0.0)) continue;
    double t = p.t0_s;
    for (int w = 0; w < kWindowsPerLight && n + 2 <= kMaxCandidates; ++w) {
      const double g0 = light.next_green_start(t);
      const double g1 = g0 + light.time_to_change(g0);
      if (g0 > p.t_max_s) break;
      // Paper §4 windows: arriving in [g0, g1) is green.
      if (g0 > p.t0_s) cand[static_cast<unsigned>(n++)] = d / ((g0 - p.t0_s) * (1.0 + kWindowAim));
      cand[static_cast<unsigned>(n++)] = d / ((g1 - p.t0_s) * (1.0 - kWindowAim));
      t = g1;
    }
  }
  std::array<double, kTimeClasses> out{};
  out[0] = v_star;
  int filled = 1;
  // Nearest to v_star (in ratio) first: selection without sorting storage.
  while (filled < kTimeClasses) {
    int best = -1;
    double best_score = 0.0;
    for (int c = 0; c < n; ++c) {
      const double v = cand[static_cast<unsigned>(c)];
      if (!(v > 0.0) || v > v_top) continue;
      const double score = std::fabs(std::log(v / v_star));
      if (best < 0 || score < best_score) {
        best = c;
        best_score = score;
      }
    }
    if (best < 0) break;
    out[static_cast<unsigned>(filled++)] = cand[static_cast<unsigned>(best)];
    cand[static_cast<unsigned>(best)] = -1.0;
  }
  for (int c = 1; filled < kTimeClasses; ++c) out[static_cast<unsigned>(filled++)] = kClassSpeedFactors[static_cast<unsigned>(c)] * v_star;
  return out;
}

}  // namespace gw::fw::legacy
