// Receiver-side E2E check per message, after the AUTOSAR E2E profile 1 check
// (E2E_P01Check status values). Pure logic: the caller passes the reception time.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw {

enum class E2eStatus : std::uint8_t {
  ok = 0,          // counter advanced by exactly 1
  ok_some_lost,      // advanced by 2..max_delta_counter: frames were lost but data is usable
  initial,         // first valid frame (after start, timeout or a wrong sequence): resync
  repeated,        // same counter again: stale data, not used
  wrong_sequence,   // counter jumped by more than max_delta_counter (or is 15): not used
  wrong_crc,        // CRC mismatch or frame too short: not used
  no_data,          // no usable frame within timeout_ms (counted once per timeout episode)
  count
};

constexpr const char* to_string(E2eStatus s) {
  switch (s) {
    case E2eStatus::ok: return "OK";
    case E2eStatus::ok_some_lost: return "OKSOMELOST";
    case E2eStatus::initial: return "INITIAL";
    case E2eStatus::repeated: return "REPEATED";
    case E2eStatus::wrong_sequence: return "WRONGSEQUENCE";
    case E2eStatus::wrong_crc: return "WRONGCRC";
    case E2eStatus::no_data: return "NODATA";
    case E2eStatus::count: break;
  }
  return "?";
}

// Data may be acted on only for these outcomes.
constexpr bool e2e_usable(E2eStatus s) {
  return s == E2eStatus::ok || s == E2eStatus::ok_some_lost || s == E2eStatus::initial;
}

struct E2eConfig {
  std::uint16_t data_id = 0;
  std::uint8_t max_delta_counter = 1;  // profile 1 MaxDeltaCounter
  std::uint32_t timeout_ms = 0;        // 0 disables the timeout
};

class E2eReceiver {
 public:
  constexpr E2eReceiver() = default;
  explicit constexpr E2eReceiver(const E2eConfig& config) : config_(config) {}

  // Forget the sequence and restart the timeout clock at now_ms (counters are kept).
  void reset(std::uint32_t now_ms);

  // Checks one received frame.
  E2eStatus check(const std::uint8_t* data, std::uint8_t len, std::uint32_t now_ms);

  // Timeout supervision, to be called periodically: kNoData while no usable frame arrived
  // within timeout_ms (counted once on entering the timeout), otherwise kOk.
  E2eStatus poll(std::uint32_t now_ms);

  [[nodiscard]] std::uint32_t count(E2eStatus s) const {
    return s < E2eStatus::count ? counts_[static_cast<std::size_t>(s)] : 0U;
  }
  // Everything that was not usable, for EcuStatus.E2eErrors.
  [[nodiscard]] std::uint32_t error_count() const;
  [[nodiscard]] bool timed_out() const { return timed_out_; }
  [[nodiscard]] const E2eConfig& config() const { return config_; }

 private:
  E2eStatus record(E2eStatus s);

  E2eConfig config_{};
  std::uint32_t last_usable_ms_ = 0;
  std::uint32_t counts_[static_cast<std::size_t>(E2eStatus::count)] = {};
  std::uint8_t last_counter_ = 0;
  bool synced_ = false;
  bool timed_out_ = false;
};

inline constexpr std::size_t kE2eReceiverBudgetBytes = 48;
static_assert(sizeof(E2eReceiver) <= kE2eReceiverBudgetBytes, "E2eReceiver exceeds its RAM budget");

}  // namespace gw::fw
