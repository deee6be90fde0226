// Longitudinal plant of one vehicle: state x = (s, v, a) with the driveline lag of the
// CACC model (paper eq. 8, Ploeg et al. 2011): ṡ = v, v̇ = a, ȧ = (u − a)/τ.
// Integrated by the exact zero-order-hold discretisation x⁺ = Φx + Γu, Φ = e^{AΔt},
// Γ = ∫₀^Δt e^{Aσ}dσ·B, computed once with Eigen's matrix exponential (Van Loan's block
// method). Exact for piecewise-constant u, so results do not depend on the step size
// (tests/plant shows it).
//
// Limits: the command u is clamped to [a_min, a_max]; as a follows u through a first-order
// lag it then stays inside the same interval. No reverse: if v would cross zero within a step
// the vehicle stops there (v = 0, a = max(a, 0)) and is held until u > 0.
#pragma once

#include <Eigen/Dense>

#include "firmware/model/energy_model.hpp"

namespace gw::sim {

struct PlantState {
  double s_m = 0.0;
  double v_mps = 0.0;
  double a_mps2 = 0.0;
};

class VehiclePlant {
 public:
  VehiclePlant(const gw::model::VehicleParams& params, gw::model::RecuperationModel recup, double dt_s,
               double grade_rad, PlantState initial);

  // Advances one step of dt with command u [m/s²]; accumulates energy.
  void step(double u_mps2);

  const PlantState& state() const { return x_; }
  const gw::model::EnergyAccount& energy() const { return energy_; }
  const gw::model::VehicleParams& params() const { return params_; }
  const gw::model::MotorMap& motor_map() const { return map_; }
  double dt() const { return dt_; }
  double last_command() const { return u_; }

 private:
  // What step() reads and writes every tick comes first, in a few neighbouring cache lines;
  // the motor map's table (tens of KiB, four entries read per step) last.
  gw::model::VehicleParams params_;
  gw::model::RecuperationModel recup_;
  double dt_;
  gw::model::GradeLoad grade_;  // the grade is fixed: its road load is computed once
  Eigen::Matrix3d phi_;
  Eigen::Vector3d gamma_;
  PlantState x_;
  double u_ = 0.0;
  gw::model::EnergyAccount energy_;
  gw::model::MotorMap map_;
};

// Exact ZOH pair (Φ, Γ) of the (s, v, a) lag model for step dt and lag tau.
void zoh_discretise(double tau_s, double dt_s, Eigen::Matrix3d& phi, Eigen::Vector3d& gamma);

}  // namespace gw::sim
