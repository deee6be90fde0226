// A bounded restart of a failed ISO-TP transmission. ISO 15765-2:2016 reports a failed
// transfer to its user (N_USData.con with N_Result, §8.3.7) and leaves recovery to it; this is
// that user-side rule, kept apart from the sender so it can be tested on its own:
//
// - A transmission that ended with N_TIMEOUT_A (the link kept refusing the frame), N_TIMEOUT_Bs
//   (no flow control in time: a lost FF or FC, or a receiver that did not run) or N_WFT_OVRN
//   (the receiver asked to wait more than N_WFTmax times) is *transient*: it is started again
//   from its First Frame after `backoff_us`, at most `max_retries` times.
// - N_BUFFER_OVFLW (the receiver's buffer is too small), N_INVALID_FS and N_ERROR are final:
//   the same message would get the same answer.
//
// The receiver needs nothing new for it: a First Frame while a reception is in progress ends
// that reception and starts the new one (§9.8.3, unexpected arrival of N_PDU), so a
// half-received message is dropped and the restart is taken; after N_Cr it is idle anyway.
// With BS 0 the sender hears nothing after the first FC: a CF lost later is seen by the
// receiver only (wrong SN, N_Cr) and no restart can follow it. ISO-TP has no acknowledgement
// of a message's end.
#pragma once

#include <cstdint>

#include "firmware/isotp/isotp_config.hpp"

namespace gw::fw::isotp {

constexpr bool transient(Result r) {
  return r == Result::timeout_a || r == Result::timeout_bs || r == Result::wft_overrun;
}

struct RetryRule {
  std::uint8_t max_retries = 0;  // restarts after the first attempt
  std::uint32_t backoff_us = 0;  // from the failed attempt's end to the restart
};

class TransferRetry {
 public:
  enum class Verdict : std::uint8_t { done, retry, give_up };

  // A new message: its retries start from zero.
  void begin() {
    retries_ = 0;
    pending_ = false;
  }
  // The attempt ended with r at now_us: ok → done; transient with retries left → retry (due at
  // now_us + backoff_us); anything else → give_up.
  Verdict on_end(Result r, std::uint64_t now_us, const RetryRule& rule) {
    if (r == Result::ok) return Verdict::done;
    if (!transient(r) || retries_ >= rule.max_retries) return Verdict::give_up;
    pending_ = true;
    due_us_ = now_us + rule.backoff_us;
    return Verdict::retry;
  }
  // True once, when a pending restart is due: the caller starts the message again.
  bool take_due(std::uint64_t now_us) {
    if (!pending_ || now_us < due_us_) return false;
    pending_ = false;
    ++retries_;
    return true;
  }
  bool pending() const { return pending_; }
  std::uint8_t retries() const { return retries_; }

 private:
  std::uint64_t due_us_ = 0;
  std::uint8_t retries_ = 0;
  bool pending_ = false;
};

}  // namespace gw::fw::isotp
