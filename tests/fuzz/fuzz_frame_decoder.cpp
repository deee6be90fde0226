// libFuzzer target: the receive gate (firmware/can_codec/frame_decoder) on sequences of
// frames — any identifier (often a DBC message's), classic or FD, extended, RTR, any length
// 0..64 — for both nodes. Each frame gets exactly one verdict (accepted, or one counted drop
// reason), an accepted frame is a DBC message of this node with its DBC length, and the
// firmware allocates nothing.
//
// Input: records of [flags u8][id u32][len u8][dt_ms u8][data: min(len % 65, left)]:
//   flags bit 0 extended, bit 1 RTR, bit 2 FD, bit 3 BRS, bit 4 id = kMessages[id % count].id,
//   bit 5 stamp a valid E2E CRC/counter (counter = data[1]) when the message has E2E,
//   bit 6 run the E2E timeout supervision after this frame; the first byte picks the node.
#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "hal/can_port.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  fuzz::ByteReader in(data, size);
  const auto node = (in.u8() & 1U) ? dbc::Node::ecu : dbc::Node::host;
  fuzz::in_firmware() = true;
  fw::FrameDecoder dec(node, 0);
  fuzz::in_firmware() = false;
  std::uint32_t now = 0;
  std::uint32_t frames = 0, handled = 0;
  while (!in.empty()) {
    const std::uint8_t flags = in.u8();
    hal::CanFrame f;
    const std::uint32_t raw_id = in.u32();
    f.extended = flags & 0x01U;
    f.rtr = flags & 0x02U;
    f.fd = flags & 0x04U;
    f.fd_flags = (flags & 0x08U) ? 0x01U : 0x00U;
    f.id = (flags & 0x10U) ? dbc::kMessages[raw_id % dbc::kMessageCount].id
                           : raw_id & (f.extended ? hal::kCanEffMask : hal::kCanSffMask);
    f.len = static_cast<std::uint8_t>(in.u8() % (hal::CanFrame::kMaxFdLen + 1));
    now += in.u8();
    in.bytes(f.data, f.len);
    const int index = dbc::find_message_index(f.id);
    if ((flags & 0x20U) && index >= 0 && dbc::kMessages[index].has_e2e && f.len >= fw::kE2eMinLength)
      (void)fw::e2e_protect(dbc::kMessages[index].e2e_data_id, static_cast<std::uint8_t>(f.data[1] % 15U), f.data,
                            f.len);
    fw::DecodeResult r;
    int calls = 0;
    {
      fuzz::FirmwareNoAlloc guard;
      r = dec.decode(f, now, [&calls](const auto&) { ++calls; });
      if (flags & 0x40U) (void)dec.poll_timeouts(now);
    }
    ++frames;
    handled += static_cast<std::uint32_t>(calls);
    if (r.accepted) {
      if (index < 0 || r.message_index != index) fuzz::fail("accepted a frame that is not a DBC message");
      if (f.len != dbc::kMessages[index].dlc && !dbc::kMessages[index].is_iso_tp)
        fuzz::fail("accepted a frame whose length differs from the DBC");
      if (f.extended || f.rtr) fuzz::fail("accepted an extended or RTR frame");
      if (f.fd && !dbc::kMessages[index].is_fd) fuzz::fail("accepted a CAN FD frame of a classic DBC message");
      if (dbc::kMessages[index].is_iso_tp && f.len > (f.fd ? dbc::kMessages[index].dlc : 8U))
        fuzz::fail("accepted an ISO-TP frame longer than its format allows");
      if (((dbc::kMessages[index].receivers >> static_cast<unsigned>(node)) & 1U) == 0)
        fuzz::fail("accepted a message this node does not receive");
      if (!r.iso_tp && calls != 1) fuzz::fail("accepted frame not handed over exactly once");
    } else if (calls != 0) {
      fuzz::fail("a dropped frame reached the handler");
    }
    if (dec.accepted() + dec.total_drops() != frames) fuzz::fail("a frame got no verdict, or two");
  }
  (void)handled;
  return 0;
}
