#include "firmware/model/signal_timing.hpp"

#include <cmath>

namespace gw::model {

double SignalTiming::cycle_time(double t_s) const {
  const double c = cycle_s();
  double x = std::fmod(t_s - offset_s, c);
  if (x < 0.0) x += c;
  if (x >= c) x -= c;  // fmod rounding at exact multiples
  return x;
}

SignalPhase SignalTiming::phase_at(double t_s) const {
  return cycle_time(t_s) < green_s ? SignalPhase::green : SignalPhase::red;
}

double SignalTiming::time_to_change(double t_s) const {
  const double x = cycle_time(t_s);
  return x < green_s ? green_s - x : cycle_s() - x;
}

double SignalTiming::next_green_start(double t_s) const {
  return is_green(t_s) ? t_s : t_s + time_to_change(t_s);
}

SignalTiming shrink_green(const SignalTiming& s, double margin_s) {
  SignalTiming r = s;
  r.offset_s = s.offset_s + margin_s;
  r.green_s = s.green_s - 2.0 * margin_s;
  r.red_s = s.red_s + 2.0 * margin_s;
  return r;
}

}  // namespace gw::model
