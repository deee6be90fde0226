#include "tools/trace/signal_decode.hpp"

#include <cmath>

namespace gw::tools {

SignalFormat signal_format(const gw::dbc::SignalInfo& s) {
  double p = 1.0;
  for (int d = 0; d <= 9; ++d, p *= 10.0) {
    const double m = s.factor * p, a = s.offset * p;
    const double mr = std::nearbyint(m), ar = std::nearbyint(a);
    // Exact within the double's precision, and no overflow for the raw range.
    if (std::fabs(m - mr) <= 1e-9 * std::fabs(mr) && std::fabs(a - ar) <= 1e-9 * std::max(1.0, std::fabs(ar)) &&
        mr != 0.0) {
      const double big = std::max(std::fabs(static_cast<double>(s.raw_min)), std::fabs(static_cast<double>(s.raw_max)));
      if (big * std::fabs(mr) + std::fabs(ar) > 9e15) break;
      return SignalFormat{d, static_cast<std::int64_t>(mr), static_cast<std::int64_t>(ar)};
    }
  }
  return SignalFormat{};
}

}  // namespace gw::tools
