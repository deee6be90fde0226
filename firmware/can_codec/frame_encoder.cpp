#include "firmware/can_codec/frame_encoder.hpp"

namespace gw::fw {

FrameEncoder::FrameEncoder()
    : senders_{} {
  for (std::size_t i = 0; i < dbc::kMessageCount; ++i) {
    senders_[i] = E2eSender(dbc::kMessages[i].e2e_data_id);
  }
}

}  // namespace gw::fw
