// The forward sweep of the DP planner (paper eq. 6): stage 0 from the exact start speed, then
// one (stage, class) work unit at a time. See dp_planner.hpp, "Time handling".
#include <limits>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kV = kMaxVelocityPoints;

unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

// Stage 0 leaves the exact (possibly off-grid) start speed v0, so it is priced directly; every
// class starts with the same paths.
void DpPlanner::first_step() {
  std::array<double, kStates>& cost = cost_[1];
  std::array<double, kStates>& time = time_[1];
  cost.fill(kInf);
  time.fill(0.0);
  const int j_max = speed_index_limit(1);
  const int light = light_at_point(1);
  const double t_limit = problem_.t_max_s - (steps_ - 1) * problem_.ds_m / v_top_;
  const double t_min = t_min_at(1);
  for (int j = 0; j <= j_max; ++j) {
    const StepTerms s = step_terms(problem_, problem_.v0_mps, j * dv_);
    ++transitions_;
    if (!s.valid) continue;
    const double t = problem_.t0_s + s.dt_s;
    if (t > t_limit || t < t_min) continue;
    double c = weighted_cost(problem_.weights, s);
    if (light >= 0 && !problem_.lights[u(light)].is_green(t)) c += problem_.weights.red_penalty;
    for (int b = 0; b < kTimeClasses; ++b) {
      cost[u(b * kV + j)] = c;
      time[u(b * kV + j)] = t;
    }
  }
}

// Class b of stage k → k+1. The first class of a stage clears the next row; at a light's
// point every class of the next row is fed (a path may change its time price there).
void DpPlanner::sweep_class(int k, int b) {
  const int cur = k & 1;
  const int nxt = (k + 1) & 1;
  const double* cost = cost_[u(cur)].data() + b * kV;
  const double* time = time_[u(cur)].data() + b * kV;
  std::array<std::uint8_t, kStates>& back = back_[u(k)];
  if (b == 0) {
    cost_[u(nxt)].fill(kInf);
    score_[u(nxt)].fill(kInf);
  }
  const int i_max = speed_index_limit(k);
  const int j_max = speed_index_limit(k + 1);
  const int light = light_at_point(k + 1);
  // Arrival no later than t_max even at top speed for the rest of the route; no earlier than
  // the point's t_min.
  const double t_limit = problem_.t_max_s - (steps_ - k - 1) * problem_.ds_m / v_top_;
  const double t_min = t_min_at(k + 1);
  std::uint64_t transitions = 0;
  if (light < 0) {
    const double lambda = lambda_[u(b)];
    double* next_cost = cost_[u(nxt)].data() + b * kV;
    double* next_time = time_[u(nxt)].data() + b * kV;
    double* next_score = score_[u(nxt)].data() + b * kV;
    std::uint8_t* next_back = back.data() + b * kV;
    for (int i = 0; i <= i_max; ++i) {
      const double c0 = cost[i];
      if (c0 == kInf) continue;
      const double t0 = time[i];
      const int lo = j_lo_[u(i)];
      const int hi = j_hi_[u(i)] < j_max ? j_hi_[u(i)] : j_max;
      if (lo > hi) continue;
      const double* cost_row = cost_table_[u(i)].data() + (kMaxSpeedOffset - i);
      const double* dt_row = dt_table_[u(i)].data() + (kMaxSpeedOffset - i);
      transitions += static_cast<std::uint64_t>(hi - lo + 1);
      for (int j = lo; j <= hi; ++j) {
        const double t = t0 + dt_row[j];
        const double c = c0 + cost_row[j];
        const double s = c + lambda * t;
        // Branch-free select (same values as the branchy form): the compiler if-converts it.
        const bool take = (s < next_score[j]) & (t <= t_limit) & (t >= t_min);
        next_score[j] = take ? s : next_score[j];
        next_cost[j] = take ? c : next_cost[j];
        next_time[j] = take ? t : next_time[j];
        next_back[j] = take ? static_cast<std::uint8_t>(j - i + kMaxSpeedOffset) : next_back[j];
      }
    }
  } else {
    const gw::model::SignalTiming& signal = problem_.lights[u(light)];
    const double red_penalty = problem_.weights.red_penalty;
    std::array<std::uint8_t, kStates>& light_back = light_back_[u(light)];
    for (int i = 0; i <= i_max; ++i) {
      const double c0 = cost[i];
      if (c0 == kInf) continue;
      const double t0 = time[i];
      const int lo = j_lo_[u(i)];
      const int hi = j_hi_[u(i)] < j_max ? j_hi_[u(i)] : j_max;
      if (lo > hi) continue;
      const double* cost_row = cost_table_[u(i)].data() + (kMaxSpeedOffset - i);
      const double* dt_row = dt_table_[u(i)].data() + (kMaxSpeedOffset - i);
      transitions += static_cast<std::uint64_t>(hi - lo + 1);
      for (int j = lo; j <= hi; ++j) {
        const double t = t0 + dt_row[j];
        if (t > t_limit || t < t_min) continue;
        double c = c0 + cost_row[j];
        if (!signal.is_green(t)) c += red_penalty;
        for (int b2 = 0; b2 < kTimeClasses; ++b2) {
          const unsigned to = u(b2 * kV + j);
          const double s = c + lambda_[u(b2)] * t;
          if (s < score_[u(nxt)][to]) {
            score_[u(nxt)][to] = s;
            cost_[u(nxt)][to] = c;
            time_[u(nxt)][to] = t;
            back[to] = static_cast<std::uint8_t>(j - i + kMaxSpeedOffset);
            light_back[to] = static_cast<std::uint8_t>(b);
          }
        }
      }
    }
  }
  transitions_ += transitions;
}

}  // namespace gw::fw
