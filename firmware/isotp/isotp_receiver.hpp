// ISO 15765-2:2016 receiver (§9.6, §9.8), classic CAN and CAN FD, into a caller-provided
// fixed buffer. A completed message stays in the buffer until release(); an FF that arrives
// meanwhile is held off with FC.WAIT (up to wft_max, §9.7.2) rather than overwriting it.
#pragma once

#include <cstdint>

#include "firmware/isotp/isotp_config.hpp"
#include "firmware/isotp/isotp_pci.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace gw::fw::isotp {

struct ReceiverStats {
  std::uint32_t completed = 0;
  std::uint32_t timeouts_cr = 0;
  std::uint32_t wrong_sn = 0;
  std::uint32_t unexpected_pdu = 0;  // SF/FF that interrupted a reception
  std::uint32_t overflows = 0;       // FF_DL larger than the buffer (FC.OVFLW sent)
  std::uint32_t wft_overruns = 0;
  std::uint32_t malformed = 0;       // ignored: bad SF_DL, CF of the wrong length, FF CAN_DL not a TX_DL, ...
  std::uint32_t dropped_busy = 0;    // SF lost because the previous message was not released
};

class Receiver {
 public:
  Receiver(const Config& cfg, hal::CanPort& port, std::uint8_t* buffer, std::uint32_t capacity)
      : cfg_(cfg), port_(port), buffer_(buffer), capacity_(capacity) {}

  // SF, FF and CF frames addressed to us (the channel routes FC to the sender).
  void on_frame(const hal::CanFrame& f, std::uint64_t now_us);
  void poll(std::uint64_t now_us);

  bool has_message() const { return state_ == State::complete || state_ == State::complete_holding_off; }
  const std::uint8_t* data() const { return buffer_; }
  std::uint32_t size() const { return has_message() ? size_ : 0; }
  void release(std::uint64_t now_us);

  bool receiving() const { return state_ == State::receiving; }
  std::uint32_t bytes_received() const { return received_; }
  Result last_result() const { return last_result_; }
  const ReceiverStats& stats() const { return stats_; }

 private:
  enum class State : std::uint8_t { idle, receiving, complete, complete_holding_off };

  void on_single(const hal::CanFrame& f);
  void on_first(const hal::CanFrame& f, std::uint64_t now_us);
  void on_consecutive(const hal::CanFrame& f, std::uint64_t now_us);
  void begin(const std::uint8_t* ff_bytes, const FirstFrameInfo& ff, bool fd, std::uint64_t now_us);
  void send_fc(FlowStatus fs, std::uint64_t now_us);
  void fail(Result r);

  const Config& cfg_;
  hal::CanPort& port_;
  std::uint8_t* buffer_;
  std::uint32_t capacity_;
  std::uint32_t size_ = 0;      // FF_DL / SF_DL of the current message
  std::uint32_t received_ = 0;
  std::uint64_t cr_deadline_ = 0;
  std::uint8_t next_sn_ = 0;
  std::uint8_t rx_dl_ = kCanDl;  // the CAN_DL of the current message's FF (§9.6.3.2)
  bool rx_fd_ = false;           // the FF came as a CAN FD frame: so must its CFs
  std::uint8_t block_count_ = 0;
  // A pending FC that the port refused, retried by poll().
  bool fc_pending_ = false;
  FlowStatus fc_pending_fs_ = FlowStatus::continue_to_send;
  // The FF held off while the buffer is occupied (kCompleteHoldingOff): RX_DL bytes.
  std::uint8_t held_ff_[kMaxTxDl] = {};
  std::uint8_t held_ff_len_ = 0;
  bool held_ff_fd_ = false;
  std::uint64_t next_wait_us_ = 0;
  std::uint8_t waits_sent_ = 0;
  State state_ = State::idle;
  Result last_result_ = Result::ok;
  ReceiverStats stats_;
};

}  // namespace gw::fw::isotp
