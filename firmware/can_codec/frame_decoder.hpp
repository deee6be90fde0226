// Receive-side gate for every CAN frame: identify the message, check format and DLC, run the
// E2E check, unpack with range checks, and only then hand the typed message to the caller.
// Anything else is dropped and counted by reason (docs/errors.md, "Bad input"): never acted on,
// never a crash. Firmware-safe: fixed arrays, no heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/e2e/e2e_receiver.hpp"
#include "hal/can_frame.hpp"

namespace gw::fw {

enum class DropReason : std::uint8_t {
  unknown_id = 0,  // no message with this identifier in the DBC
  bad_format,      // extended ID, RTR or CAN FD frame: greenwave's channel is classic 11-bit
  not_receiver,    // the DBC does not list this node as a receiver of the message
  wrong_dlc,       // length differs from the DBC
  bad_crc,         // E2E WRONGCRC
  bad_sequence,    // E2E REPEATED or WRONGSEQUENCE
  out_of_range,     // a signal outside [min, max] or not in its value table
  count
};

constexpr const char* to_string(DropReason r) {
  switch (r) {
    case DropReason::unknown_id: return "unknown_id";
    case DropReason::bad_format: return "bad_format";
    case DropReason::not_receiver: return "not_receiver";
    case DropReason::wrong_dlc: return "wrong_dlc";
    case DropReason::bad_crc: return "bad_crc";
    case DropReason::bad_sequence: return "bad_sequence";
    case DropReason::out_of_range: return "out_of_range";
    case DropReason::count: break;
  }
  return "?";
}

struct DecodeResult {
  bool accepted = false;
  DropReason reason = DropReason::unknown_id;  // meaningful when !accepted
  E2eStatus e2e = E2eStatus::ok;              // kOk for messages without E2E
  int message_index = -1;                      // into dbc::kMessages, -1 if unknown
  bool iso_tp = false;                         // accepted raw ISO-TP frame: pass it to the ISO-TP layer
};

class FrameDecoder {
 public:
  // `self` selects the messages this node receives (DBC receivers); now_ms starts the
  // E2E timeout clocks.
  explicit FrameDecoder(dbc::Node self, std::uint32_t now_ms = 0);

  // Decodes one frame received at now_ms. On success calls handler(const Msg&) with the
  // typed message (a generic lambda or an overload set); ISO-TP frames (DLC 1..8) are
  // accepted with result.iso_tp set and the handler is not called.
  template <class Handler>
  DecodeResult decode(const hal::CanFrame& frame, std::uint32_t now_ms, Handler&& handler);

  // Same checks, no handler.
  DecodeResult decode(const hal::CanFrame& frame, std::uint32_t now_ms) {
    return decode(frame, now_ms, [](const auto&) {});
  }

  // E2E timeout supervision of every protected message this node receives; returns how many
  // are currently timed out (NODATA).
  std::size_t poll_timeouts(std::uint32_t now_ms);

  [[nodiscard]] std::uint32_t drops(DropReason r) const {
    return r < DropReason::count ? drops_[static_cast<std::size_t>(r)] : 0U;
  }
  [[nodiscard]] std::uint32_t total_drops() const;
  [[nodiscard]] std::uint32_t accepted() const { return accepted_; }
  [[nodiscard]] std::uint32_t e2e_error_total() const;  // summed over messages, for EcuStatus
  [[nodiscard]] const E2eReceiver& e2e(std::size_t message_index) const { return e2e_[message_index]; }

 private:
  // Format, ID, receiver, DLC and E2E checks; on failure the drop is already counted.
  DecodeResult precheck(const hal::CanFrame& frame, std::uint32_t now_ms);
  DecodeResult drop(DecodeResult r, DropReason reason);

  dbc::Node self_;
  E2eReceiver e2e_[dbc::kMessageCount];
  std::uint32_t drops_[static_cast<std::size_t>(DropReason::count)] = {};
  std::uint32_t accepted_ = 0;
};

template <class Handler>
DecodeResult FrameDecoder::decode(const hal::CanFrame& frame, std::uint32_t now_ms, Handler&& handler) {
  DecodeResult r = precheck(frame, now_ms);
  if (!r.accepted || r.iso_tp) {
    return r;
  }
  const dbc::Status s = dbc::unpack_visit(frame.id, frame.data, frame.len, handler);
  if (s != dbc::Status::ok) {
    // DLC and ID were checked already, so this is a range or value-table violation.
    --accepted_;
    return drop(r, DropReason::out_of_range);
  }
  return r;
}

// One E2eReceiver per DBC message (dbc::kMessageCount = 36) plus the drop counters.
inline constexpr std::size_t kFrameDecoderBudgetBytes = 2048;
static_assert(sizeof(FrameDecoder) <= kFrameDecoderBudgetBytes, "FrameDecoder exceeds its RAM budget");

// The generated E2E layout must be the one gw_e2e implements (profile 1 byte positions).
static_assert(dbc::VehicleState::kE2eCrcByte == kE2eCrcByte && dbc::VehicleState::kE2eCounterBit == 8U,
              "DBC E2E layout differs from firmware/e2e");

}  // namespace gw::fw
