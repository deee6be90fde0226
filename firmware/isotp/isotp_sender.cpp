#include "firmware/isotp/isotp_sender.hpp"

#include <cstring>

#include "firmware/isotp/isotp_frame.hpp"
#include "firmware/isotp/isotp_pci.hpp"

namespace gw::fw::isotp {

bool Sender::start(const std::uint8_t* data, std::uint32_t size, std::uint64_t now_us) {
  if (busy() || size == 0 || data == nullptr || config_error(cfg_) != nullptr) return false;
  data_ = data;
  size_ = size;
  offset_ = 0;
  frames_sent_ = 0;
  sn_ = 0;
  wait_count_ = 0;
  as_armed_ = false;
  result_ = Result::in_progress;
  state_ = size <= sf_max_data(cfg_.tx_dl) ? State::send_single : State::send_first;
  poll(now_us);
  return true;
}

void Sender::finish(Result r) {
  result_ = r;
  state_ = State::idle;
}

// One attempt to put a frame on the bus. A refused send is retried on the next poll until
// N_As (§9.8.2) runs out.
bool Sender::send_pdu(const std::uint8_t* pdu, std::uint8_t n, std::uint64_t now_us) {
  if (!as_armed_) {
    as_deadline_ = now_us + cfg_.n_as_us;
    as_armed_ = true;
  }
  if (port_.send(make_frame(cfg_, pdu, n)) == hal::Status::ok) {
    as_armed_ = false;
    ++frames_sent_;
    return true;
  }
  if (now_us >= as_deadline_) finish(Result::timeout_a);
  return false;
}

void Sender::poll(std::uint64_t now_us) {
  std::uint8_t pdu[kMaxTxDl] = {};
  switch (state_) {
    case State::idle:
      return;
    case State::send_single: {
      // SF_DL in the low nibble, or the escape when it needs a CAN_DL > 8 (§9.6.2.1).
      const std::uint8_t pci = write_sf_pci(static_cast<std::uint8_t>(size_), pdu);
      std::memcpy(pdu + pci, data_, size_);
      if (send_pdu(pdu, static_cast<std::uint8_t>(size_ + pci), now_us)) {
        offset_ = size_;
        finish(Result::ok);
      }
      return;
    }
    case State::send_first: {
      const std::uint8_t pci = write_ff_pci(size_, pdu);
      const auto n = static_cast<std::uint8_t>(cfg_.tx_dl - pci);  // the FF fills TX_DL
      std::memcpy(pdu + pci, data_, n);
      if (send_pdu(pdu, cfg_.tx_dl, now_us)) {
        offset_ = n;
        sn_ = 1;
        state_ = State::wait_fc;
        bs_deadline_ = now_us + cfg_.n_bs_us;
      }
      return;
    }
    case State::wait_fc:
      if (now_us >= bs_deadline_) finish(Result::timeout_bs);
      return;
    case State::send_consecutive:
      break;
  }
  for (std::uint16_t budget = cfg_.max_frames_per_poll; budget > 0; --budget) {
    if (now_us < next_cf_us_) return;
    const std::uint32_t left = size_ - offset_;
    const std::uint8_t full = cf_data(cfg_.tx_dl);
    const auto n = static_cast<std::uint8_t>(left < full ? left : full);
    pdu[0] = static_cast<std::uint8_t>(0x20U | sn_);
    std::memcpy(pdu + 1, data_ + offset_, n);
    if (!send_pdu(pdu, static_cast<std::uint8_t>(n + 1U), now_us)) return;
    offset_ += n;
    sn_ = static_cast<std::uint8_t>((sn_ + 1U) & 0x0FU);  // SN wraps 15 -> 0, §9.6.4.3
    if (offset_ == size_) {
      finish(Result::ok);
      return;
    }
    next_cf_us_ = now_us + st_min_us_;
    if (block_size_ != 0 && ++block_sent_ == block_size_) {
      state_ = State::wait_fc;
      bs_deadline_ = now_us + cfg_.n_bs_us;
      return;
    }
  }
}

void Sender::on_flow_control(const hal::CanFrame& fc, std::uint64_t now_us) {
  // An FC outside WaitFc, or one too short to hold FS/BS/STmin, is ignored (§9.6.5.1).
  if (state_ != State::wait_fc || fc.len < 3 || pci_type(fc.data[0]) != PciType::flow_control) return;
  switch (static_cast<FlowStatus>(fc.data[0] & 0x0F)) {
    case FlowStatus::continue_to_send:
      block_size_ = fc.data[1];
      block_sent_ = 0;
      st_min_us_ = st_min_to_us(fc.data[2]);
      wait_count_ = 0;
      state_ = State::send_consecutive;
      next_cf_us_ = now_us;  // STmin separates CFs; the first may follow the FC at once
      poll(now_us);
      return;
    case FlowStatus::wait:
      if (++wait_count_ > cfg_.wft_max) {
        finish(Result::wft_overrun);
      } else {
        bs_deadline_ = now_us + cfg_.n_bs_us;  // each WAIT restarts N_Bs, §9.7.2
      }
      return;
    case FlowStatus::overflow:
      finish(Result::buffer_overflow);
      return;
  }
  finish(Result::invalid_fs);
}

}  // namespace gw::fw::isotp
