#include "firmware/model/motor_loss_model.hpp"

namespace gw::model {

double loss_model_efficiency(const MotorLossModel& m, double torque_nm, double speed_radps) {
  const double p_mech = torque_nm * speed_radps;
  if (!(p_mech > 0.0)) return 0.0;
  const double losses = m.copper_k_c * torque_nm * torque_nm + m.iron_k_i * speed_radps +
                        m.windage_k_w * speed_radps * speed_radps * speed_radps + m.constant_c_w;
  return p_mech / (p_mech + losses);
}

}  // namespace gw::model
