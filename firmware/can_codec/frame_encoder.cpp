#include "firmware/can_codec/frame_encoder.hpp"

namespace gw::fw {

FrameEncoder::FrameEncoder()
    : senders_{} {
  for (std::size_t i = 0; i < dbc::kMessageCount; ++i) {
    senders_[i] = E2eSender(dbc::kMessages[i].e2e_data_id);
  }
}

dbc::Status FrameEncoder::encode_spat_light(std::size_t light, const dbc::SpatLight0& m, hal::CanFrame& out) {
  if (light >= dbc::kSpatLightCount) {
    return dbc::Status::unknown_id;
  }
  hal::CanFrame f;
  f.id = dbc::kSpatLightIds[light];
  f.len = dbc::SpatLight0::kDlc;
  const dbc::Status s = dbc::pack(m, f.data);
  if (s != dbc::Status::ok) {
    return s;
  }
  (void)senders_[dbc::kSpatLightIndices[light]].protect(f.data, f.len);
  out = f;
  return dbc::Status::ok;
}

}  // namespace gw::fw
