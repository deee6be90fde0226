// The flow control the host gives the last vehicle's plan transfer. The last vehicle has no
// successor to receive its plan (docs/bus_protocol.md "Plan transfer"), so the host answers
// its First Frame on 0x602 the way a successor's receiver with BS 0 and STmin 0 would: one
// FC CTS on 0x603 (ISO 15765-2:2016 §9.6.5), after which the sender sends every CF and its
// transfer completes. The frame is built by the firmware's ISO-TP code (firmware/isotp).
#pragma once

#include "hal/can_frame.hpp"

namespace gw::sim {

// True for an ISO-TP First Frame (PCI type 1, ISO 15765-2:2016 §9.6.3).
bool is_first_frame(const hal::CanFrame& f);

// The answer to first_frame: IsoTpPlanTxFc, FC CTS, BS 0, STmin 0, padded with the ISO-TP
// pad byte to CAN_DL 8, in the First Frame's frame format (classic or CAN FD, its FD flags).
hal::CanFrame plan_flow_control(const hal::CanFrame& first_frame);

}  // namespace gw::sim
