// The ECU's own model of its vehicle, used to predict (paper §3.3: "predict its own trajectory
// if it follows its predecessor"): ṡ = v, v̇ = a, ȧ = (u − a)/τ (paper eq. 8) integrated by
// the exact zero-order hold over one control period, in closed form:
//   a⁺ = u + (a − u)·e^{−T/τ}
//   v⁺ = v + u·T + (a − u)·τ·(1 − e^{−T/τ})
//   s⁺ = s + v·T + ½·u·T² + (a − u)·τ·(T − τ·(1 − e^{−T/τ}))
// (the same discretisation the host plant computes with a matrix exponential). No reverse:
// a vehicle that would roll backwards stops and is held, as the plant does.
#pragma once

namespace gw::fw {

struct LagState {
  double s_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;
};

class LagModel {
 public:
  LagModel(double tau_s, double period_s);
  LagState step(const LagState& x, double u_mps2) const;

 private:
  double period_;
  double tau_;
  double decay_;  // e^{−T/τ}
};

}  // namespace gw::fw
