// Hand-computed checks of the paper §2 force, torque, power and energy model (eqs. 1–5).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/model/energy_model.hpp"
#include "tests/support/paper_vehicles.hpp"

using namespace gw::model;

namespace {
const VehicleParams kLight = gw::test::paper_light();
const VehicleParams kHeavy = gw::test::paper_heavy();
}  // namespace

TEST(EnergyModel, AeroDragEachClass) {
  // ½·C_d·A·ρ·v² at 10 m/s: light 0.5·0.36·4.5·1.2·100 = 97.2 N; heavy 0.5·0.7·8.5·1.2·100 = 357 N.
  EXPECT_NEAR(aero_drag_n(kLight, 10.0), 97.2, 1e-9);
  EXPECT_NEAR(aero_drag_n(kHeavy, 10.0), 357.0, 1e-9);
}

TEST(EnergyModel, RollingAndGradeResistance) {
  // μ·m·g·cosθ, flat: light 0.008·1400·9.81 = 109.872 N; heavy 0.008·1900·9.81 = 149.112 N.
  EXPECT_NEAR(rolling_resistance_n(kLight, 0.0), 109.872, 1e-9);
  EXPECT_NEAR(rolling_resistance_n(kHeavy, 0.0), 149.112, 1e-9);
  EXPECT_NEAR(grade_resistance_n(kLight, 0.0), 0.0, 1e-12);
  // 2 % grade, θ = atan(0.02) = 0.0199973 rad: m·g·sinθ = 1400·9.81·0.0199960 = 274.63 N.
  const double theta = std::atan(0.02);
  EXPECT_NEAR(grade_resistance_n(kLight, theta), 1400.0 * 9.81 * 0.02 / std::sqrt(1.0 + 0.0004), 1e-9);
  EXPECT_NEAR(grade_resistance_n(kLight, theta), 274.63, 0.01);
  // cos θ = 1/sqrt(1.0004) = 0.9998: rolling drops to 109.850 N.
  EXPECT_NEAR(rolling_resistance_n(kLight, theta), 109.850, 1e-3);
}

TEST(EnergyModel, TorqueAndMotorSpeed) {
  // Light, v = 10 m/s, a = 1 m/s²: f + m·a = 97.2 + 109.872 + 1400 = 1607.072 N.
  // T = r/(ε0·η_d)·(f + m·a) = 0.282/(3.92·0.95)·1607.072 = 0.0757251·1607.072 = 121.6956 N·m.
  EXPECT_NEAR(motor_torque_nm(kLight, 10.0, 1.0, 0.0), 121.6956, 1e-4);
  // ω = v·ε0/r = 10·3.92/0.282 = 139.0071 rad/s.
  EXPECT_NEAR(motor_speed_radps(kLight, 10.0), 139.0071, 1e-4);
  // Heavy, v = 10, a = −1: f + m·a = 357 + 149.112 − 1900 = −1393.888 N → T = −105.5522 N·m.
  EXPECT_NEAR(motor_torque_nm(kHeavy, 10.0, -1.0, 0.0), -105.5522, 1e-4);
}

TEST(EnergyModel, WheelPower) {
  // P = (m·a + f)·v = 1607.072·10 = 16070.72 W (light, 10 m/s, 1 m/s²).
  EXPECT_NEAR(wheel_power_w(kLight, 10.0, 1.0, 0.0), 16070.72, 1e-6);
  // Heavy, 10 m/s, −1 m/s²: (−1900 + 506.112)·10 = −13938.88 W.
  EXPECT_NEAR(wheel_power_w(kHeavy, 10.0, -1.0, 0.0), -13938.88, 1e-6);
}

TEST(EnergyModel, RecuperationEfficiencyFiori2016) {
  // η_rb = exp(−0.0411/|a|): a = −1 → e^−0.0411 = 0.959733; a = −0.1 → e^−0.411 = 0.662987.
  EXPECT_NEAR(recuperation_efficiency(-1.0), 0.959733, 1e-6);
  EXPECT_NEAR(recuperation_efficiency(-0.1), 0.662987, 1e-6);
  EXPECT_EQ(recuperation_efficiency(0.0), 0.0);
  EXPECT_EQ(recuperation_efficiency(0.5), 0.0);
}

TEST(EnergyModel, RecuperationStepBothForms) {
  const MotorMap map(kHeavy.motor);
  // Heavy, 10 m/s, −1 m/s², 1 s: P·Δt/3600 = −13938.88/3600 = −3.871911 Wh.
  const auto e = step_energy(kHeavy, map, 10.0, -1.0, 1.0, 0.0, RecuperationModel::fiori2016);
  EXPECT_NEAR(e.mechanical_wh, -3.871911, 1e-6);
  // Physically consistent: −3.871911 · 0.959733 = −3.716000 Wh recovered (less than delivered).
  EXPECT_NEAR(e.battery_wh, -3.871911 * 0.959733, 1e-5);
  // Paper's literal /η_re: −3.871911 / 0.959733 = −4.034376 Wh (more than the wheels deliver).
  const auto lit = step_energy(kHeavy, map, 10.0, -1.0, 1.0, 0.0, RecuperationModel::paper_literal);
  EXPECT_NEAR(lit.battery_wh, -3.871911 / 0.959733, 1e-5);
  EXPECT_LT(lit.battery_wh, e.battery_wh);
}

// Constant-speed cruise over 1 km at 10 m/s (a = 0, 100 s), both vehicles.
TEST(EnergyModel, CruiseOneKilometreBothClasses) {
  for (const auto& p : {kLight, kHeavy}) {
    const MotorMap map(p.motor);
    // Light: f = 97.2 + 109.872 = 207.072 N → P = 2070.72 W → 100 s → 57.52 Wh at the wheels.
    // Heavy: f = 357 + 149.112 = 506.112 N → P = 5061.12 W → 140.5867 Wh.
    const double f = p.vehicle_class == VehicleClass::light ? 207.072 : 506.112;
    const double mech_wh = f * 1000.0 / 3600.0;
    // Motor operating point: T = f·0.282/3.724, ω = 139.0071 rad/s; η from the map.
    const double torque = f * 0.282 / 3.724;
    const double eta = map.efficiency(torque, 139.0071);
    EnergyAccount acc;
    for (int k = 0; k < 100; ++k) acc.add(step_energy(p, map, 10.0, 0.0, 1.0, 0.0, RecuperationModel::fiori2016));
    EXPECT_NEAR(acc.total_wh, mech_wh / eta, 1e-6 * acc.total_wh);  // ω rounded to 1e-4 rad/s
    EXPECT_NEAR(acc.avg_motor_eff(), eta, 1e-6);
    EXPECT_NEAR(acc.recovered_wh, 0.0, 1e-12);
  }
  // With the loss coefficients of the paper scenarios the light car's η here is the loss model's
  // 15.680·139.007 / (15.680·139.007 + 0.05·15.680² + 1·139.007 + 2e-6·139.007³ + 60)
  // = 2179.65 / (2179.65 + 12.29 + 139.01 + 5.37 + 60) = 0.9096; the 5 N·m map interpolates it to < 0.5 %.
  const MotorMap light_map(kLight.motor);
  EXPECT_NEAR(light_map.efficiency(207.072 * 0.282 / 3.724, 139.0071), 0.9096, 0.0045);
  // 57.52 Wh at the wheels / 0.9096 = 63.24 Wh from the battery.
  EXPECT_NEAR(57.52 / light_map.efficiency(207.072 * 0.282 / 3.724, 139.0071), 63.24, 0.32);
}

// A grade's road load computed once (GradeLoad) gives every quantity to the bit what the
// grade gives. The grade overloads delegate to the GradeLoad ones, so both are checked
// against eqs. (2)–(5) written out here in the order the model evaluates them (the form the
// results of every run were produced with before GradeLoad existed), over speeds,
// accelerations and grades in and past the model's range.
TEST(EnergyModel, GradeLoadGivesTheGradeResultsToTheBit) {
  const MotorMap light_map(kLight.motor), heavy_map(kHeavy.motor);
  for (const auto* p : {&kLight, &kHeavy}) {
    const MotorMap& map = p == &kLight ? light_map : heavy_map;
    for (double grade : {0.0, std::atan(0.02), -std::atan(0.05), 0.3}) {
      const GradeLoad g = grade_load(*p, grade);
      const double rolling = p->rolling_coeff * p->mass_kg * kGravity * std::cos(grade);
      const double slope = p->mass_kg * kGravity * std::sin(grade);
      EXPECT_EQ(g.rolling_n, rolling);
      EXPECT_EQ(g.grade_n, slope);
      for (double v = 0.0; v < 40.0; v += 0.37) {
        const double f = 0.5 * p->drag_coefficient * p->frontal_area_m2 * p->air_density * v * v + rolling + slope;
        for (double a = -4.0; a < 3.0; a += 0.29) {
          const double torque = p->wheel_radius_m / (p->gear_ratio * p->driveline_eff) * (f + p->mass_kg * a);
          const double power = (p->mass_kg * a + f) * v;
          for (const double r : {resistance_n(*p, v, g), resistance_n(*p, v, grade)}) ASSERT_EQ(r, f) << v;
          for (const double t : {motor_torque_nm(*p, v, a, g), motor_torque_nm(*p, v, a, grade)}) ASSERT_EQ(t, torque);
          for (const double w : {wheel_power_w(*p, v, a, g), wheel_power_w(*p, v, a, grade)}) ASSERT_EQ(w, power);
          const double mech = power * 0.01 / 3600.0;
          const double eff = power > 0.0 ? map.efficiency(torque, motor_speed_radps(*p, v)) : 0.0;
          for (auto recup : {RecuperationModel::fiori2016, RecuperationModel::paper_literal}) {
            double battery = 0.0;
            if (power > 0.0) {
              battery = mech / eff;
            } else if (power < 0.0) {
              const double eta = recuperation_efficiency(a);
              battery = recup == RecuperationModel::fiori2016 ? mech * eta : (eta > 1e-6 ? mech / eta : 0.0);
            }
            const StepEnergy by_load = step_energy(*p, map, v, a, 0.01, g, recup);
            const StepEnergy by_grade = step_energy(*p, map, v, a, 0.01, grade, recup);
            for (const StepEnergy& x : {by_load, by_grade}) {
              ASSERT_EQ(x.battery_wh, battery) << v << " " << a << " " << grade;
              ASSERT_EQ(x.mechanical_wh, mech);
              ASSERT_EQ(x.motor_eff, eff);
            }
          }
        }
      }
    }
  }
}
