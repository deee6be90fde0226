// Longitudinal force, torque, power and energy of an electric vehicle (paper §2, eqs. 1–5).
// Pure functions, no state, usable by the firmware (DP cost) and the host plant alike.
#pragma once

#include "firmware/model/motor_map.hpp"
#include "firmware/model/vehicle_params.hpp"

namespace gw::model {

// Which recuperation formula to use (docs/spec.md §1, "Recuperation").
enum class RecuperationModel : unsigned char {
  // E = P·Δt/3600·η_re: the wheels' (negative) power, reduced by the recuperation
  // efficiency. Physically consistent; the default.
  fiori2016 = 0,
  // E = P·Δt/3600/η_re: the paper's eq. (5) as printed. With P < 0 this returns more energy
  // than the wheels deliver; kept only so the paper's literal form can be reproduced.
  paper_literal = 1,
};

// Paper eq. (2): F_a = ½·C_d·A·ρ·v².
double aero_drag_n(const VehicleParams& p, double v_mps);
// Paper eq. (2): F_rl = μ·m·g·cosθ.
double rolling_resistance_n(const VehicleParams& p, double grade_rad);
// Paper eq. (2): F_g = m·g·sinθ.
double grade_resistance_n(const VehicleParams& p, double grade_rad);
// The grade's part of eq. (2), F_rl and F_g: it depends on the grade alone, so a caller whose
// grade is fixed (a plant, a road segment) computes it once instead of a cosine and a sine
// per step. The overloads below that take it give the same result, to the bit, as those
// that take the grade.
struct GradeLoad {
  double rolling_n = 0.0;  // F_rl = μ·m·g·cosθ
  double grade_n = 0.0;    // F_g = m·g·sinθ
};
GradeLoad grade_load(const VehicleParams& p, double grade_rad);
// Paper eq. (2): f = F_a + F_rl + F_g.
double resistance_n(const VehicleParams& p, double v_mps, double grade_rad);
double resistance_n(const VehicleParams& p, double v_mps, const GradeLoad& g);
// Paper eq. (3): T = r/(ε0·η_d)·(f + m·a)   [N·m, motor side].
double motor_torque_nm(const VehicleParams& p, double v_mps, double a_mps2, double grade_rad);
double motor_torque_nm(const VehicleParams& p, double v_mps, double a_mps2, const GradeLoad& g);
// Paper eq. (3): ω = v·ε0/r   [rad/s].
double motor_speed_radps(const VehicleParams& p, double v_mps);
// Paper eq. (4): P = (m·a + μ·m·g·cosθ + ½·C_d·ρ·A·v² + m·g·sinθ)·v   [W].
double wheel_power_w(const VehicleParams& p, double v_mps, double a_mps2, double grade_rad);
double wheel_power_w(const VehicleParams& p, double v_mps, double a_mps2, const GradeLoad& g);
// Fiori et al. 2016 (VT-CPEM, Applied Energy 168), eq. (11): η_rb = exp(−0.0411/|a|) for
// a < 0; 0 when not decelerating (nothing to recover).
double recuperation_efficiency(double a_mps2);

// Battery-side energy of one step of length dt_s at speed v and acceleration a [Wh]
// (paper eq. 5). Traction (P > 0): E = P·Δt/3600/η_tr(T, ω) from the motor map.
// Recuperation (P < 0): per `recup`.
struct StepEnergy {
  double battery_wh = 0.0;     // signed: > 0 drawn, < 0 recovered
  double mechanical_wh = 0.0;  // P·Δt/3600, signed
  double motor_eff = 0.0;      // η_tr used for a traction step, 0 otherwise
};
StepEnergy step_energy(const VehicleParams& p, const MotorMap& map, double v_mps, double a_mps2,
                       double dt_s, double grade_rad, RecuperationModel recup);
StepEnergy step_energy(const VehicleParams& p, const MotorMap& map, double v_mps, double a_mps2,
                       double dt_s, const GradeLoad& g, RecuperationModel recup);

// Running account of a trajectory's energy and its average motor efficiency.
// Avg(η_tr) (paper §3.3, Condition 2) is the energy-weighted mean over traction steps,
// Σ E_mech / Σ E_battery: the fraction of the battery's traction energy the motor turns into
// wheel work. A plain mean over steps would let long light-load cruising hide the
// inefficient high-torque phases that Condition 2 is meant to catch.
struct EnergyAccount {
  double total_wh = 0.0;
  double traction_wh = 0.0;
  double recovered_wh = 0.0;  // ≥ 0
  double traction_mech_wh = 0.0;

  void add(const StepEnergy& e);
  double avg_motor_eff() const { return traction_wh > 0.0 ? traction_mech_wh / traction_wh : 0.0; }
};

}  // namespace gw::model
