// Test plant: the follower model of paper eq. (8) (ṡ = v, v̇ = a, ȧ = (u − a)/τ), integrated
// with classical RK4 at a fine step while the command u is held (ZOH from the controller).
#pragma once

namespace gw::test {

struct LagPlant {
  double s = 0.0, v = 0.0, a = 0.0;
  double tau = 0.1;

  void step(double u, double dt) {
    auto f = [&](double vv, double aa, double& ds, double& dv, double& da) {
      ds = vv;
      dv = aa;
      da = (u - aa) / tau;
    };
    double k1s, k1v, k1a, k2s, k2v, k2a, k3s, k3v, k3a, k4s, k4v, k4a;
    f(v, a, k1s, k1v, k1a);
    f(v + 0.5 * dt * k1v, a + 0.5 * dt * k1a, k2s, k2v, k2a);
    f(v + 0.5 * dt * k2v, a + 0.5 * dt * k2a, k3s, k3v, k3a);
    f(v + dt * k3v, a + dt * k3a, k4s, k4v, k4a);
    s += dt / 6.0 * (k1s + 2 * k2s + 2 * k3s + k4s);
    v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    a += dt / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a);
  }
};

}  // namespace gw::test
