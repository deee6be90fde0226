// Pre-timed traffic signal (paper §3.1 and §4). The cycle starts with the effective green
// (yellow absorbed) at t = offset: green is [t_green, t_red), red is [t_red, t_green) of the
// next cycle, exactly the half-open intervals of the paper's red-light indicator μ.
#pragma once

namespace gw::model {

enum class SignalPhase : unsigned char { green = 0, red = 1 };

struct SignalTiming {
  double position_m = 0.0;
  double green_s = 0.0;
  double red_s = 0.0;
  double offset_s = 0.0;  // time at which a green phase starts (docs/spec.md §2 default: 0)

  double cycle_s() const { return green_s + red_s; }
  // Seconds into the current cycle, in [0, cycle).
  double cycle_time(double t_s) const;
  // Start of the cycle t lies in: its green starts there and ends green_s later.
  double cycle_start(double t_s) const { return t_s - cycle_time(t_s); }
  SignalPhase phase_at(double t_s) const;
  bool is_green(double t_s) const { return phase_at(t_s) == SignalPhase::green; }
  // Time until the phase at t changes (> 0).
  double time_to_change(double t_s) const;
  // Earliest t' ≥ t at which the light is green (t itself if green now).
  double next_green_start(double t_s) const;
};

// The same signal with its green window shrunk by `margin_s` at both ends (same cycle): what
// a planner should aim for when the vehicle can only track its plan to within the margin.
SignalTiming shrink_green(const SignalTiming& s, double margin_s);

}  // namespace gw::model
