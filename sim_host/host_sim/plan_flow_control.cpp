#include "sim_host/host_sim/plan_flow_control.hpp"

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/isotp/isotp_config.hpp"
#include "firmware/isotp/isotp_frame.hpp"
#include "firmware/isotp/isotp_pci.hpp"

namespace gw::sim {

namespace isotp = gw::fw::isotp;

bool is_first_frame(const hal::CanFrame& f) { return f.len > 0 && isotp::pci_type(f.data[0]) == isotp::PciType::first; }

hal::CanFrame plan_flow_control(const hal::CanFrame& first_frame) {
  isotp::Config c;  // pad_byte: the ISO-TP stack's, as the ECUs' plan receivers use it
  c.tx_id = dbc::IsoTpPlanTxFc::kId;
  c.padding = true;
  c.fd = first_frame.fd;
  std::uint8_t pdu[3] = {};
  const std::uint8_t n = isotp::write_fc_pci(isotp::FlowStatus::continue_to_send, 0, 0, pdu);
  hal::CanFrame fc = isotp::make_frame(c, pdu, n);
  fc.fd_flags = first_frame.fd_flags;  // the FF's frame format, flags as they came
  return fc;
}

}  // namespace gw::sim
