// Vehicle parameter set (paper §2, Table 1) plus the limits and CACC geometry the paper
// leaves open (docs/spec.md §2). Plain data: values come from the scenario file (the ECU's
// calibration), never from code.
#pragma once

#include "firmware/model/motor_loss_model.hpp"

namespace gw::model {

enum class VehicleClass : unsigned char { light = 0, heavy = 1 };

struct VehicleParams {
  VehicleClass vehicle_class = VehicleClass::light;
  double mass_kg = 0.0;          // m
  double drag_coefficient = 0.0; // C_d
  double frontal_area_m2 = 0.0;  // A
  double rolling_coeff = 0.0;    // μ (paper calls it the friction coefficient)
  double air_density = 0.0;      // ρ [kg/m³]
  double gear_ratio = 0.0;       // ε0
  double wheel_radius_m = 0.0;   // r
  double driveline_eff = 0.0;    // η_d
  double accel_max_mps2 = 0.0;   // paper §4: 4 (light), 2.5 (heavy)
  double accel_min_mps2 = 0.0;   // docs/spec.md §2 default: −a_max
  double length_m = 0.0;         // L (Ploeg et al. 2011 default 4.5 / 6.5)
  double driveline_lag_s = 0.0;  // τ in ȧ = (u − a)/τ
  MotorLossModel motor{};        // loss model the motor map is generated from
};

inline constexpr double kGravity = 9.81;  // g [m/s²], as used by the paper's force model

}  // namespace gw::model
