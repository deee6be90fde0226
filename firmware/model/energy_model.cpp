#include "firmware/model/energy_model.hpp"

#include <cmath>

namespace gw::model {

double aero_drag_n(const VehicleParams& p, double v_mps) {
  return 0.5 * p.drag_coefficient * p.frontal_area_m2 * p.air_density * v_mps * v_mps;
}

double rolling_resistance_n(const VehicleParams& p, double grade_rad) {
  return p.rolling_coeff * p.mass_kg * kGravity * std::cos(grade_rad);
}

double grade_resistance_n(const VehicleParams& p, double grade_rad) {
  return p.mass_kg * kGravity * std::sin(grade_rad);
}

GradeLoad grade_load(const VehicleParams& p, double grade_rad) {
  return GradeLoad{rolling_resistance_n(p, grade_rad), grade_resistance_n(p, grade_rad)};
}

double resistance_n(const VehicleParams& p, double v_mps, const GradeLoad& g) {
  return aero_drag_n(p, v_mps) + g.rolling_n + g.grade_n;
}

double resistance_n(const VehicleParams& p, double v_mps, double grade_rad) {
  return resistance_n(p, v_mps, grade_load(p, grade_rad));
}

double motor_torque_nm(const VehicleParams& p, double v_mps, double a_mps2, const GradeLoad& g) {
  return p.wheel_radius_m / (p.gear_ratio * p.driveline_eff) * (resistance_n(p, v_mps, g) + p.mass_kg * a_mps2);
}

double motor_torque_nm(const VehicleParams& p, double v_mps, double a_mps2, double grade_rad) {
  return motor_torque_nm(p, v_mps, a_mps2, grade_load(p, grade_rad));
}

double motor_speed_radps(const VehicleParams& p, double v_mps) {
  return v_mps * p.gear_ratio / p.wheel_radius_m;
}

double wheel_power_w(const VehicleParams& p, double v_mps, double a_mps2, const GradeLoad& g) {
  return (p.mass_kg * a_mps2 + resistance_n(p, v_mps, g)) * v_mps;
}

double wheel_power_w(const VehicleParams& p, double v_mps, double a_mps2, double grade_rad) {
  return wheel_power_w(p, v_mps, a_mps2, grade_load(p, grade_rad));
}

double recuperation_efficiency(double a_mps2) {
  if (!(a_mps2 < 0.0)) return 0.0;
  return std::exp(-0.0411 / -a_mps2);
}

StepEnergy step_energy(const VehicleParams& p, const MotorMap& map, double v_mps, double a_mps2,
                       double dt_s, double grade_rad, RecuperationModel recup) {
  return step_energy(p, map, v_mps, a_mps2, dt_s, grade_load(p, grade_rad), recup);
}

StepEnergy step_energy(const VehicleParams& p, const MotorMap& map, double v_mps, double a_mps2,
                       double dt_s, const GradeLoad& g, RecuperationModel recup) {
  StepEnergy e;
  const double power = wheel_power_w(p, v_mps, a_mps2, g);
  e.mechanical_wh = power * dt_s / 3600.0;
  if (power > 0.0) {
    e.motor_eff = map.efficiency(motor_torque_nm(p, v_mps, a_mps2, g), motor_speed_radps(p, v_mps));
    e.battery_wh = e.mechanical_wh / e.motor_eff;
  } else if (power < 0.0) {
    const double eta_re = recuperation_efficiency(a_mps2);
    if (recup == RecuperationModel::fiori2016) {
      e.battery_wh = e.mechanical_wh * eta_re;
    } else {
      // Paper's literal /η_re; with η_re → 0 (a → 0⁻) nothing is recovered rather than ∞.
      e.battery_wh = eta_re > 1e-6 ? e.mechanical_wh / eta_re : 0.0;
    }
  }
  return e;
}

void EnergyAccount::add(const StepEnergy& e) {
  total_wh += e.battery_wh;
  if (e.battery_wh > 0.0) {
    traction_wh += e.battery_wh;
    traction_mech_wh += e.mechanical_wh;
  } else {
    recovered_wh -= e.battery_wh;
  }
}

}  // namespace gw::model
