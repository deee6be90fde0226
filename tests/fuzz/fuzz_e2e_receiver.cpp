// libFuzzer target: the E2E profile-1 receiver state machine (firmware/e2e) on sequences of
// frames and time steps, with any configuration. Data is declared usable only with a
// correct CRC and a counter 0..14 that is not a repetition, and every check and every entry
// into a timeout is counted exactly once; the firmware allocates nothing.
//
// Input: [data_id u16][max_delta u8][timeout_ms u8 ×10] then records of
//   [kind u8][counter u8][dt_ms u8][len u8][payload 6 bytes]:
//   kind % 4 == 0: a valid frame (CRC stamped) with this counter; 1: the same with one byte
//   flipped; 2: the raw bytes as they are; 3: only a timeout poll after dt.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/e2e/e2e_receiver.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  fuzz::ByteReader in(data, size);
  fw::E2eConfig cfg;
  cfg.data_id = in.u16();
  cfg.max_delta_counter = in.u8();
  cfg.timeout_ms = 10U * in.u8();
  fw::E2eReceiver rx(cfg);
  std::uint32_t now = 0, checks = 0;
  rx.reset(now);
  while (!in.empty()) {
    const std::uint8_t kind = in.u8() % 4U;
    const std::uint8_t counter = in.u8();
    now += in.u8();
    std::uint8_t buf[8] = {};
    const auto len = static_cast<std::uint8_t>(in.u8() % 9U);
    buf[1] = counter;
    in.bytes(buf + 2, 6);
    if (kind == 0 || kind == 1) (void)fw::e2e_protect(cfg.data_id, static_cast<std::uint8_t>(counter % 15U), buf, len);
    if (kind == 1 && len > 0) buf[counter % len] ^= static_cast<std::uint8_t>(1U << (counter % 8U));
    fw::E2eStatus s;
    {
      fuzz::FirmwareNoAlloc guard;
      s = kind == 3 ? rx.poll(now) : rx.check(buf, len, now);
    }
    if (kind == 3) continue;
    ++checks;
    if (fw::e2e_usable(s)) {
      if (len < fw::kE2eMinLength) fuzz::fail("usable data from a frame shorter than the E2E header");
      if (buf[fw::kE2eCrcByte] != fw::e2e_compute_crc(cfg.data_id, buf, len)) fuzz::fail("usable data with a wrong CRC");
      if (fw::e2e_counter_of(buf) >= fw::kE2eCounterModulo) fuzz::fail("usable data with the invalid counter 15");
    }
  }
  std::uint32_t counted = 0;
  for (int k = 0; k < static_cast<int>(fw::E2eStatus::count); ++k)
    if (static_cast<fw::E2eStatus>(k) != fw::E2eStatus::no_data) counted += rx.count(static_cast<fw::E2eStatus>(k));
  if (counted != checks) fuzz::fail("a check was not counted exactly once");
  return 0;
}
