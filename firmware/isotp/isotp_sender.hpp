// ISO 15765-2:2016 sender (§9.6, §9.8): SF, or FF + CFs paced by the receiver's flow control,
// in frames of the configured TX_DL (classic CAN or CAN FD). start() refuses a configuration
// that config_error() rejects.
// Zero-copy: the message bytes stay the caller's and must stay valid until done() (a
// trajectory cache slot is). Driven by poll(now_us) from a periodic task; frames go out
// through the CanPort; FC frames come in through on_flow_control().
#pragma once

#include <cstdint>

#include "firmware/isotp/isotp_config.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace gw::fw::isotp {

class Sender {
 public:
  Sender(const Config& cfg, hal::CanPort& port) : cfg_(cfg), port_(port) {}

  // Starts a transfer (false if one is running or size is 0) and sends what it can now.
  bool start(const std::uint8_t* data, std::uint32_t size, std::uint64_t now_us);
  void poll(std::uint64_t now_us);
  void on_flow_control(const hal::CanFrame& fc, std::uint64_t now_us);
  void abort() { finish(Result::error); }

  bool busy() const { return state_ != State::idle; }
  Result result() const { return result_; }
  std::uint32_t bytes_sent() const { return offset_; }
  std::uint32_t frames_sent() const { return frames_sent_; }

 private:
  enum class State : std::uint8_t { idle, send_single, send_first, wait_fc, send_consecutive };

  bool send_pdu(const std::uint8_t* pdu, std::uint8_t n, std::uint64_t now_us);
  void finish(Result r);

  const Config& cfg_;
  hal::CanPort& port_;
  const std::uint8_t* data_ = nullptr;
  std::uint32_t size_ = 0;
  std::uint32_t offset_ = 0;
  std::uint32_t frames_sent_ = 0;
  std::uint64_t as_deadline_ = 0;   // N_As: the current frame must be out by then
  std::uint64_t bs_deadline_ = 0;   // N_Bs: FC expected by then
  std::uint64_t next_cf_us_ = 0;    // STmin pacing
  std::uint32_t st_min_us_ = 0;
  std::uint8_t block_size_ = 0;
  std::uint8_t block_sent_ = 0;
  std::uint8_t sn_ = 0;
  std::uint8_t wait_count_ = 0;
  bool as_armed_ = false;
  State state_ = State::idle;
  Result result_ = Result::ok;
};

}  // namespace gw::fw::isotp
