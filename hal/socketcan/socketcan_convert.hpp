// Pure conversions between gw::hal::CanFrame and the kernel's struct can_frame /
// struct canfd_frame (linux/can.h), and the mapping of error frames (linux/can/error.h)
// onto CanErrorState. No socket involved, so they are unit-tested on any kernel.
#pragma once

#include <linux/can.h>

#include "hal/can_port.hpp"

namespace gw::hal::socketcan {

// Classic frame. The caller has validated f (validate_frame) and f.fd is false.
can_frame to_can_frame(const CanFrame& f);
// FD frame (CANFD_FDF set, as kernels since 6.0 and can-utils mark FD frames).
canfd_frame to_canfd_frame(const CanFrame& f);
// False (with a reason) when the kernel frame cannot be a data/remote frame we accept:
// an error frame, or a length beyond the limits.
bool from_can_frame(const can_frame& k, CanFrame& f, const char** reason);
bool from_canfd_frame(const canfd_frame& k, CanFrame& f, const char** reason);

bool is_error_frame(canid_t can_id);
// Folds one error frame (CAN_ERR_FLAG set) into the state: bus-off, controller warning /
// passive / active, rx overflow, TX/RX error counters in data[6]/data[7].
void apply_error_frame(const can_frame& k, CanErrorState& state);

}  // namespace gw::hal::socketcan
