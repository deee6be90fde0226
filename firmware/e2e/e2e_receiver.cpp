#include "firmware/e2e/e2e_receiver.hpp"

#include "firmware/e2e/e2e_profile.hpp"

namespace gw::fw {

void E2eReceiver::reset(std::uint32_t now_ms) {
  synced_ = false;
  timed_out_ = false;
  last_usable_ms_ = now_ms;
}

E2eStatus E2eReceiver::record(E2eStatus s) {
  ++counts_[static_cast<std::size_t>(s)];
  return s;
}

E2eStatus E2eReceiver::check(const std::uint8_t* data, std::uint8_t len, std::uint32_t now_ms) {
  if (data == nullptr || len < kE2eMinLength || data[kE2eCrcByte] != e2e_compute_crc(config_.data_id, data, len)) {
    return record(E2eStatus::wrong_crc);  // sequence state untouched: a corrupted frame says nothing
  }
  const std::uint8_t counter = e2e_counter_of(data);
  if (counter >= kE2eCounterModulo) {
    synced_ = false;
    return record(E2eStatus::wrong_sequence);
  }
  E2eStatus status = E2eStatus::initial;
  if (synced_) {
    // Counter distance modulo 15 (profile 1 counter range 0..14).
    const auto delta = static_cast<std::uint8_t>((counter + kE2eCounterModulo - last_counter_) % kE2eCounterModulo);
    if (delta == 0U) {
      return record(E2eStatus::repeated);  // neither the reference nor the timeout clock moves
    }
    if (delta == 1U) {
      status = E2eStatus::ok;
    } else if (delta <= config_.max_delta_counter) {
      status = E2eStatus::ok_some_lost;
    } else {
      // Too many frames lost: this frame is not used, but it becomes the new reference so a
      // following in-sequence frame is OK again (resynchronisation).
      last_counter_ = counter;
      return record(E2eStatus::wrong_sequence);
    }
  }
  last_counter_ = counter;
  synced_ = true;
  timed_out_ = false;
  last_usable_ms_ = now_ms;
  return record(status);
}

E2eStatus E2eReceiver::poll(std::uint32_t now_ms) {
  if (config_.timeout_ms == 0U) {
    return E2eStatus::ok;
  }
  // Unsigned difference is wrap-safe for a 32-bit millisecond clock.
  if (now_ms - last_usable_ms_ < config_.timeout_ms) {
    return E2eStatus::ok;
  }
  if (!timed_out_) {
    timed_out_ = true;
    synced_ = false;  // the next frame restarts the sequence (INITIAL)
    ++counts_[static_cast<std::size_t>(E2eStatus::no_data)];
  }
  return E2eStatus::no_data;
}

std::uint32_t E2eReceiver::error_count() const {
  return count(E2eStatus::repeated) + count(E2eStatus::wrong_sequence) + count(E2eStatus::wrong_crc) +
         count(E2eStatus::no_data);
}

}  // namespace gw::fw
