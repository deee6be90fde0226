#include "firmware/isotp/isotp_receiver.hpp"

#include <cstring>

#include "firmware/isotp/isotp_frame.hpp"

namespace gw::fw::isotp {

void Receiver::fail(Result r) {
  last_result_ = r;
  state_ = State::idle;
  received_ = 0;
}

void Receiver::send_fc(FlowStatus fs, std::uint64_t now_us) {
  (void)now_us;
  std::uint8_t pdu[3] = {};
  const std::uint8_t n = write_fc_pci(fs, cfg_.block_size, cfg_.st_min_raw, pdu);
  fc_pending_ = port_.send(make_frame(cfg_, pdu, n)) != hal::Status::ok;
  fc_pending_fs_ = fs;
}

void Receiver::on_frame(const hal::CanFrame& f, std::uint64_t now_us) {
  if (f.len == 0 || f.rtr) {
    ++stats_.malformed;
    return;
  }
  switch (pci_type(f.data[0])) {
    case PciType::single: on_single(f); return;
    case PciType::first: on_first(f, now_us); return;
    case PciType::consecutive: on_consecutive(f, now_us); return;
    case PciType::flow_control: return;  // the sender's business
    case PciType::invalid: break;
  }
  ++stats_.malformed;
}

void Receiver::on_single(const hal::CanFrame& f) {
  // SF_DL 1..7 in the nibble (CAN_DL ≤ 8) or the escape (CAN_DL > 8), carried by the frame
  // (§9.6.2.2); anything else is ignored.
  const SingleFrameInfo sf = read_sf_pci(f.data, f.len);
  if (!sf.valid) {
    ++stats_.malformed;
    return;
  }
  if (has_message()) {
    ++stats_.dropped_busy;
    return;
  }
  if (state_ == State::receiving) ++stats_.unexpected_pdu;  // §9.8.3: a new SF ends the old one
  if (sf.sf_dl > capacity_) {
    ++stats_.overflows;
    fail(Result::buffer_overflow);
    return;
  }
  std::memcpy(buffer_, f.data + sf.data_offset, sf.sf_dl);
  size_ = sf.sf_dl;
  received_ = sf.sf_dl;
  state_ = State::complete;
  last_result_ = Result::ok;
  ++stats_.completed;
}

void Receiver::on_first(const hal::CanFrame& f, std::uint64_t now_us) {
  const FirstFrameInfo ff = read_ff_pci(f.data, f.len);
  if (!ff.valid) {
    ++stats_.malformed;
    return;
  }
  if (has_message()) {  // buffer occupied: hold the sender off with FC.WAIT
    std::memcpy(held_ff_, f.data, f.len);
    held_ff_len_ = f.len;
    held_ff_fd_ = f.fd;
    waits_sent_ = 1;
    next_wait_us_ = now_us + cfg_.wait_interval_us;
    state_ = State::complete_holding_off;
    send_fc(FlowStatus::wait, now_us);
    return;
  }
  if (state_ == State::receiving) ++stats_.unexpected_pdu;  // §9.8.3: a new FF restarts
  begin(f.data, ff, f.fd, now_us);
}

void Receiver::begin(const std::uint8_t* ff_bytes, const FirstFrameInfo& ff, bool fd, std::uint64_t now_us) {
  if (ff.ff_dl > capacity_) {  // §9.6.5.2: FC.OVFLW when FF_DL exceeds the buffer
    ++stats_.overflows;
    send_fc(FlowStatus::overflow, now_us);
    fail(Result::buffer_overflow);
    return;
  }
  // The FF fills RX_DL; FF_DL ≥ FF_DLmin(RX_DL) > RX_DL − 2, so its data never exceeds FF_DL.
  const auto n = static_cast<std::uint8_t>(ff.rx_dl - ff.data_offset);
  std::memcpy(buffer_, ff_bytes + ff.data_offset, n);
  size_ = ff.ff_dl;
  received_ = n;
  rx_dl_ = ff.rx_dl;
  rx_fd_ = fd;
  next_sn_ = 1;
  block_count_ = 0;
  state_ = State::receiving;
  last_result_ = Result::in_progress;
  cr_deadline_ = now_us + cfg_.n_cr_us;
  send_fc(FlowStatus::continue_to_send, now_us);
}

void Receiver::on_consecutive(const hal::CanFrame& f, std::uint64_t now_us) {
  if (state_ != State::receiving) return;  // a CF nobody expects is ignored (§9.8.3)
  const std::uint32_t left = size_ - received_;
  const std::uint8_t full = cf_data(rx_dl_);
  const std::uint32_t n = left < full ? left : full;
  // §9.6.4.4 with the RX_DL of the FF: a CF is never longer than RX_DL, only the last one may
  // be shorter, and it must carry the data still owed; it comes in the FF's frame format.
  // Anything else is ignored.
  const bool last = left <= full;
  if (f.fd != rx_fd_ || f.len > rx_dl_ || (!last && f.len != rx_dl_) || f.len < n + 1U) {
    ++stats_.malformed;
    return;
  }
  if ((f.data[0] & 0x0F) != next_sn_) {  // §9.6.4.3: wrong SN aborts the reception
    ++stats_.wrong_sn;
    fail(Result::wrong_sn);
    return;
  }
  std::memcpy(buffer_ + received_, f.data + 1, n);
  received_ += n;
  next_sn_ = static_cast<std::uint8_t>((next_sn_ + 1U) & 0x0FU);
  cr_deadline_ = now_us + cfg_.n_cr_us;
  if (received_ == size_) {
    state_ = State::complete;
    last_result_ = Result::ok;
    ++stats_.completed;
    return;
  }
  if (cfg_.block_size != 0 && ++block_count_ == cfg_.block_size) {
    block_count_ = 0;
    send_fc(FlowStatus::continue_to_send, now_us);
  }
}

void Receiver::release(std::uint64_t now_us) {
  if (state_ == State::complete) {
    state_ = State::idle;
  } else if (state_ == State::complete_holding_off) {
    state_ = State::idle;  // the held-off FF can now be taken: answer it with CTS
    begin(held_ff_, read_ff_pci(held_ff_, held_ff_len_), held_ff_fd_, now_us);
  }
}

void Receiver::poll(std::uint64_t now_us) {
  if (fc_pending_) send_fc(fc_pending_fs_, now_us);
  if (state_ == State::receiving && now_us >= cr_deadline_) {
    ++stats_.timeouts_cr;
    fail(Result::timeout_cr);
  } else if (state_ == State::complete_holding_off && now_us >= next_wait_us_) {
    if (waits_sent_ >= cfg_.wft_max) {  // N_WFTmax reached: give the held FF up
      ++stats_.wft_overruns;
      last_result_ = Result::wft_overrun;
      state_ = State::complete;
      return;
    }
    ++waits_sent_;
    next_wait_us_ = now_us + cfg_.wait_interval_us;
    send_fc(FlowStatus::wait, now_us);
  }
}

}  // namespace gw::fw::isotp
