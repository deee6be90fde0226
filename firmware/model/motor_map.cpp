#include "firmware/model/motor_map.hpp"

namespace gw::model {

void MotorMap::fill(const MotorLossModel& loss) {
  torque_max_ = loss.torque_max_nm > 0.0 ? loss.torque_max_nm : 1.0;
  speed_max_ = loss.speed_max_radps > 0.0 ? loss.speed_max_radps : 1.0;
  for (int i = 0; i < kTorquePoints; ++i) {
    for (int j = 0; j < kSpeedPoints; ++j) {
      eta_[i][j] = static_cast<float>(
          loss_model_efficiency(loss, i * torque_step(), j * speed_step()));
    }
  }
}

namespace {
double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
double abs_value(double x) { return x < 0.0 ? -x : x; }
}  // namespace

double MotorMap::efficiency(double torque_nm, double speed_radps) const {
  const double t = clamp(abs_value(torque_nm), 0.0, torque_max_) / torque_step();
  const double w = clamp(abs_value(speed_radps), 0.0, speed_max_) / speed_step();
  int i = static_cast<int>(t);
  int j = static_cast<int>(w);
  if (i > kTorquePoints - 2) i = kTorquePoints - 2;
  if (j > kSpeedPoints - 2) j = kSpeedPoints - 2;
  const double ft = t - i;
  const double fw = w - j;
  const double e00 = eta_[i][j], e01 = eta_[i][j + 1];
  const double e10 = eta_[i + 1][j], e11 = eta_[i + 1][j + 1];
  const double eta = (1.0 - ft) * ((1.0 - fw) * e00 + fw * e01) + ft * ((1.0 - fw) * e10 + fw * e11);
  return eta < kMinEfficiency ? kMinEfficiency : eta;
}

}  // namespace gw::model
