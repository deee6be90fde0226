// Motor efficiency map η_tr(T, ω) as a fixed-size lookup table (paper §2: "interpolated from
// the motor map, which is a lookup table"). Filled once from the loss model; queried with
// bilinear interpolation.
//
// Outside the grid the query is clamped to the nearest edge (|T| and ω are taken, then
// limited to [0, T_max] × [0, ω_max]). Torque beyond T_max is a demand the motor cannot
// produce; the plant's acceleration limits keep it inside, so clamping only guards against
// numerical overshoot. The axis origin rows (T = 0 or ω = 0) hold η = 0 per the loss model;
// a small floor kMinEfficiency keeps E = P/η finite for traction at near-zero torque/speed.
#pragma once

#include "firmware/model/motor_loss_model.hpp"

namespace gw::model {

class MotorMap {
 public:
  static constexpr int kTorquePoints = 101;  // 5 N·m steps over 500 N·m: η bends sharply at low torque
  static constexpr int kSpeedPoints = 41;
  static constexpr double kMinEfficiency = 0.05;

  MotorMap() = default;
  explicit MotorMap(const MotorLossModel& loss) { fill(loss); }

  void fill(const MotorLossModel& loss);

  // Bilinear interpolation on the grid, clamped at the edges; never below kMinEfficiency.
  double efficiency(double torque_nm, double speed_radps) const;

  double torque_step() const { return torque_max_ / (kTorquePoints - 1); }
  double speed_step() const { return speed_max_ / (kSpeedPoints - 1); }
  double torque_max() const { return torque_max_; }
  double speed_max() const { return speed_max_; }
  // Raw table value at grid indices (row = torque index, column = speed index).
  float at(int torque_index, int speed_index) const { return eta_[torque_index][speed_index]; }

 private:
  double torque_max_ = 1.0;
  double speed_max_ = 1.0;
  float eta_[kTorquePoints][kSpeedPoints] = {};
};

}  // namespace gw::model
