// Table 1 vehicles with the loss coefficients of the bundled scenarios, for tests that must
// not depend on the scenario files.
#pragma once

#include "firmware/model/vehicle_params.hpp"

namespace gw::test {

inline gw::model::VehicleParams paper_light() {
  gw::model::VehicleParams p;
  p.vehicle_class = gw::model::VehicleClass::light;
  p.mass_kg = 1400.0; p.drag_coefficient = 0.36; p.frontal_area_m2 = 4.5; p.rolling_coeff = 0.008;
  p.air_density = 1.2; p.gear_ratio = 3.92; p.wheel_radius_m = 0.282; p.driveline_eff = 0.95;
  p.accel_max_mps2 = 4.0; p.accel_min_mps2 = -4.0; p.length_m = 4.5; p.driveline_lag_s = 0.1;
  p.motor = {0.05, 1.0, 2.0e-6, 60.0, 500.0, 400.0};
  return p;
}

inline gw::model::VehicleParams paper_heavy() {
  gw::model::VehicleParams p = paper_light();
  p.vehicle_class = gw::model::VehicleClass::heavy;
  p.mass_kg = 1900.0; p.drag_coefficient = 0.7; p.frontal_area_m2 = 8.5;
  p.accel_max_mps2 = 2.5; p.accel_min_mps2 = -2.5; p.length_m = 6.5;
  p.motor = {0.14, 4.0, 4.0e-6, 400.0, 500.0, 400.0};
  return p;
}

}  // namespace gw::test
