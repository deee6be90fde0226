// Loss model of a traction motor, from which the efficiency map is generated (docs/spec.md §2):
//   η(T, ω) = Tω / (Tω + k_c·T² + k_i·ω + k_w·ω³ + C)
// k_c: copper (I²R) losses, torque ∝ current → ∝ T²            [W/(N·m)²]
// k_i: iron (hysteresis) losses ∝ ω                              [W·s/rad]
// k_w: windage and eddy losses ∝ ω³                              [W·s³/rad³]
// C  : constant losses (inverter, auxiliaries of the drive)     [W]
// The paper publishes no maps; this form is the standard one of Larminie & Lowry,
// "Electric Vehicle Technology Explained", §7.2 (eq. 7.23).
#pragma once

namespace gw::model {

struct MotorLossModel {
  double copper_k_c = 0.0;
  double iron_k_i = 0.0;
  double windage_k_w = 0.0;
  double constant_c_w = 0.0;
  double torque_max_nm = 0.0;  // map's torque axis spans [0, torque_max]
  double speed_max_radps = 0.0;  // map's speed axis spans [0, speed_max]
};

// Efficiency straight from the loss model (used to fill the map, and by tests).
// Returns 0 where no mechanical power is produced (T·ω ≤ 0).
double loss_model_efficiency(const MotorLossModel& m, double torque_nm, double speed_radps);

}  // namespace gw::model
