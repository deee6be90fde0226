#include "firmware/can_codec/frame_decoder.hpp"

namespace gw::fw {

namespace {
constexpr std::uint8_t node_bit(dbc::Node n) { return static_cast<std::uint8_t>(1U << static_cast<unsigned>(n)); }
}  // namespace

FrameDecoder::FrameDecoder(dbc::Node self, std::uint32_t now_ms) : self_(self) {
  for (std::size_t i = 0; i < dbc::kMessageCount; ++i) {
    const dbc::MessageInfo& m = dbc::kMessages[i];
    if (m.has_e2e) {
      e2e_[i] = E2eReceiver(E2eConfig{m.e2e_data_id, m.e2e_max_delta_counter, m.e2e_timeout_ms});
    }
    e2e_[i].reset(now_ms);
  }
}

DecodeResult FrameDecoder::drop(DecodeResult r, DropReason reason) {
  ++drops_[static_cast<std::size_t>(reason)];
  r.accepted = false;
  r.reason = reason;
  r.iso_tp = false;
  return r;
}

DecodeResult FrameDecoder::precheck(const hal::CanFrame& frame, std::uint32_t now_ms) {
  DecodeResult r;
  if (frame.extended || frame.rtr) {
    return drop(r, DropReason::bad_format);
  }
  r.message_index = dbc::find_message_index(frame.id);
  if (r.message_index < 0) {
    return drop(r, DropReason::unknown_id);
  }
  const auto index = static_cast<std::size_t>(r.message_index);
  const dbc::MessageInfo& info = dbc::kMessages[index];
  // A CAN FD frame only where the DBC declares the message CAN FD (VFrameFormat).
  if (frame.fd && !info.is_fd) {
    return drop(r, DropReason::bad_format);
  }
  if ((info.receivers & node_bit(self_)) == 0U) {
    return drop(r, DropReason::not_receiver);
  }
  if (info.is_iso_tp) {
    // ISO 15765-2 frames may be unpadded: any length 1..8 is structurally valid; a CAN FD
    // message also takes CAN FD frames up to its DLC (TX_DL up to 64, ISO 15765-2:2016) and
    // classic frames of a classic-CAN plan transfer.
    const std::uint8_t max_len = frame.fd ? info.dlc : (info.dlc < 8U ? info.dlc : std::uint8_t{8});
    if (frame.len == 0U || frame.len > max_len) {
      return drop(r, DropReason::wrong_dlc);
    }
    r.iso_tp = true;
  } else if (frame.fd != info.is_fd) {
    return drop(r, DropReason::bad_format);
  } else if (frame.len != info.dlc) {
    return drop(r, DropReason::wrong_dlc);
  }
  if (info.has_e2e) {
    r.e2e = e2e_[index].check(frame.data, frame.len, now_ms);
    if (r.e2e == E2eStatus::wrong_crc) {
      return drop(r, DropReason::bad_crc);
    }
    if (!e2e_usable(r.e2e)) {
      return drop(r, DropReason::bad_sequence);
    }
  }
  r.accepted = true;
  ++accepted_;
  return r;
}

std::size_t FrameDecoder::poll_timeouts(std::uint32_t now_ms) {
  std::size_t timed_out = 0;
  for (std::size_t i = 0; i < dbc::kMessageCount; ++i) {
    const dbc::MessageInfo& m = dbc::kMessages[i];
    if (m.has_e2e && (m.receivers & node_bit(self_)) != 0U && e2e_[i].poll(now_ms) == E2eStatus::no_data) {
      ++timed_out;
    }
  }
  return timed_out;
}

std::uint32_t FrameDecoder::total_drops() const {
  std::uint32_t sum = 0;
  for (const std::uint32_t d : drops_) {
    sum += d;
  }
  return sum;
}

std::uint32_t FrameDecoder::e2e_error_total() const {
  std::uint32_t sum = 0;
  for (const E2eReceiver& r : e2e_) {
    sum += r.error_count();
  }
  return sum;
}

}  // namespace gw::fw
