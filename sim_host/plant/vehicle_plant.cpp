#include "sim_host/plant/vehicle_plant.hpp"

#include <algorithm>

#include <unsupported/Eigen/MatrixFunctions>

namespace gw::sim {

void zoh_discretise(double tau_s, double dt_s, Eigen::Matrix3d& phi, Eigen::Vector3d& gamma) {
  // Van Loan: exp([[A, B], [0, 0]]·Δt) = [[Φ, Γ], [0, 1]].
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m(2, 2) = -1.0 / tau_s;
  m(2, 3) = 1.0 / tau_s;
  const Eigen::Matrix4d e = (m * dt_s).exp();
  phi = e.topLeftCorner<3, 3>();
  gamma = e.topRightCorner<3, 1>();
}

VehiclePlant::VehiclePlant(const gw::model::VehicleParams& params, gw::model::RecuperationModel recup, double dt_s,
                           double grade_rad, PlantState initial)
    : params_(params),
      recup_(recup),
      dt_(dt_s),
      grade_(gw::model::grade_load(params, grade_rad)),
      x_(initial),
      map_(params.motor) {
  zoh_discretise(params.driveline_lag_s, dt_s, phi_, gamma_);
}

void VehiclePlant::step(double u_mps2) {
  u_ = std::clamp(u_mps2, params_.accel_min_mps2, params_.accel_max_mps2);
  const Eigen::Vector3d x0(x_.s_m, x_.v_mps, x_.a_mps2);
  Eigen::Vector3d x1 = phi_ * x0 + gamma_ * u_;
  if (x1(1) < 0.0) {
    // Stopped inside the step: keep the distance covered up to v = 0 (v decreases roughly
    // linearly over a short step, so the stop point is at the v-weighted fraction) and hold.
    const double frac = x0(1) / (x0(1) - x1(1));
    x1(0) = x0(0) + 0.5 * x0(1) * frac * dt_;
    x1(1) = 0.0;
    x1(2) = std::max(x1(2), 0.0);
  }
  if (x0(1) <= 0.0 && x1(1) <= 0.0) {
    x1 = x0;  // standstill held by the brakes until traction is commanded
    x1(1) = 0.0;
    x1(2) = std::max(x1(2), 0.0);
    if (u_ <= 0.0) x1(2) = 0.0;
  }
  // Energy of the step at its midpoint (second-order accurate in dt).
  const double v_mid = 0.5 * (x0(1) + x1(1));
  const double a_mid = 0.5 * (x0(2) + x1(2));
  if (v_mid > 0.0) energy_.add(gw::model::step_energy(params_, map_, v_mid, a_mid, dt_, grade_, recup_));
  x_ = {x1(0), x1(1), x1(2)};
}

}  // namespace gw::sim
