#include "firmware/strategy/lag_model.hpp"

#include <cmath>

namespace gw::fw {

LagModel::LagModel(double tau_s, double period_s) : period_(period_s), tau_(tau_s), decay_(std::exp(-period_s / tau_s)) {}

LagState LagModel::step(const LagState& x, double u) const {
  const double d = x.a_mps2 - u;
  const double one_minus = 1.0 - decay_;
  LagState n;
  n.a_mps2 = u + d * decay_;
  n.v_mps = x.v_mps + u * period_ + d * tau_ * one_minus;
  n.s_m = x.s_m + x.v_mps * period_ + 0.5 * u * period_ * period_ + d * tau_ * (period_ - tau_ * one_minus);
  if (n.v_mps < 0.0) {
    const double frac = x.v_mps / (x.v_mps - n.v_mps);
    n.s_m = x.s_m + 0.5 * x.v_mps * frac * period_;
    n.v_mps = 0.0;
    n.a_mps2 = n.a_mps2 > 0.0 ? n.a_mps2 : 0.0;
  }
  if (x.v_mps <= 0.0 && n.v_mps <= 0.0) {
    n = x;
    n.v_mps = 0.0;
    n.a_mps2 = u > 0.0 && n.a_mps2 > 0.0 ? n.a_mps2 : 0.0;
  }
  return n;
}

}  // namespace gw::fw
