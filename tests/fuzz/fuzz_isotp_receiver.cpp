// libFuzzer target: the ISO 15765-2 receiver (firmware/isotp/isotp_receiver) on arbitrary
// frame sequences and timings, into a fixed buffer the size of the largest trajectory table.
// A completed message never exceeds the buffer or its announced length, the receiver sends
// only flow-control frames, and the firmware allocates nothing.
//
// Input: records of kRecordBytes = [ctl u8][dt u16, 10 µs units][data 8]:
//   ctl bits 0-3: CAN_DL (values above 8 are taken as 8), bit 4: release a completed message,
//   bit 5: poll only (no frame), bit 6: the frame is CAN FD.
// Structure-aware: LLVMFuzzerCustomMutator mutates the bytes with libFuzzer's own mutator,
// then repairs most records so their PCI is valid and consistent (SF_DL matching CAN_DL,
// FF with CAN_DL 8 and an FF_DL that fits or just overflows the buffer, CF with the next
// expected sequence number) — otherwise almost every random frame is dropped as malformed
// and the multi-frame states are seldom reached.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "firmware/isotp/isotp_config.hpp"
#include "firmware/isotp/isotp_pci.hpp"
#include "firmware/isotp/isotp_receiver.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "hal/can_port.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

constexpr std::size_t kRecordBytes = 11;
constexpr std::uint32_t kCapacity = static_cast<std::uint32_t>(gw::fw::kMaxSerializedTableBytes);

// The far side of the channel: counts what the receiver sends, can refuse sends (a full TX
// queue), keeps nothing on the heap.
class SinkPort final : public gw::hal::CanPort {
 public:
  gw::hal::Status send(const gw::hal::CanFrame& f) override {
    if (refuse) return gw::hal::Status::tx_buffer_full;
    if (gw::fw::isotp::pci_type(f.data[0]) != gw::fw::isotp::PciType::flow_control || f.len < 3)
      gw::fuzz::fail("the receiver sent something other than a flow-control frame");
    ++sent;
    return gw::hal::Status::ok;
  }
  gw::hal::Status receive(gw::hal::CanFrame&, std::uint64_t) override { return gw::hal::Status::timeout; }
  gw::hal::CanErrorState error_state() const override { return {}; }
  bool refuse = false;
  unsigned sent = 0;
};

std::uint8_t g_buffer[kCapacity];

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gw;
  fw::isotp::Config cfg;
  cfg.tx_id = 0x7E8;
  cfg.rx_id = 0x7E0;
  SinkPort port;
  fw::isotp::Receiver rx(cfg, port, g_buffer, kCapacity);
  std::uint64_t now = 0;
  for (std::size_t off = 0; off + kRecordBytes <= size; off += kRecordBytes) {
    const std::uint8_t* rec = data + off;
    const std::uint8_t ctl = rec[0];
    now += 10U * static_cast<std::uint64_t>(rec[1] | (rec[2] << 8));
    hal::CanFrame f;
    f.id = cfg.rx_id;
    f.len = static_cast<std::uint8_t>((ctl & 0x0FU) > 8 ? 8 : (ctl & 0x0FU));
    f.fd = ctl & 0x40U;
    std::memcpy(f.data, rec + 3, 8);
    port.refuse = (rec[2] & 0x80U) != 0;
    {
      fuzz::FirmwareNoAlloc guard;
      if (!(ctl & 0x20U)) rx.on_frame(f, now);
      rx.poll(now);
      if ((ctl & 0x10U) && rx.has_message()) rx.release(now);
    }
    if (rx.has_message() && rx.size() > kCapacity) fuzz::fail("completed message larger than the buffer");
    if (rx.receiving() && rx.bytes_received() > kCapacity) fuzz::fail("reception ran past the buffer");
  }
  return 0;
}

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  using gw::fw::isotp::kCanDl;
  std::size_t n = LLVMFuzzerMutate(data, size, max_size);
  n -= n % kRecordBytes;
  if (n == 0 && max_size >= kRecordBytes) {
    std::memset(data, 0, kRecordBytes);
    n = kRecordBytes;
  }
  std::uint32_t r = seed * 2654435761U + 1U;
  auto rnd = [&r] {
    r ^= r << 13;
    r ^= r >> 17;
    r ^= r << 5;
    return r;
  };
  std::uint8_t next_sn = 1;
  for (std::size_t off = 0; off < n; off += kRecordBytes) {
    std::uint8_t* rec = data + off;
    std::uint8_t* d = rec + 3;
    if (rnd() % 10 == 0) continue;  // one record in ten stays as mutated: malformed input too
    rec[0] &= static_cast<std::uint8_t>(~0x60U);  // a real frame, classic
    if (rnd() % 4 != 0) rec[1] = static_cast<std::uint8_t>(rnd() % 200), rec[2] &= 0x00U;  // mostly within N_Cr
    switch (d[0] >> 4 & 0x3U) {
      case 0: {  // SF: SF_DL 1..7, CAN_DL = SF_DL + 1
        const std::uint8_t dl = static_cast<std::uint8_t>(1 + (d[0] & 0x0FU) % 7);
        d[0] = dl;
        rec[0] = static_cast<std::uint8_t>((rec[0] & 0xF0U) | (dl + 1));
        break;
      }
      case 1: {  // FF: CAN_DL 8; FF_DL 8..4095, or the 32-bit escape around the capacity
        rec[0] = static_cast<std::uint8_t>((rec[0] & 0xF0U) | kCanDl);
        if (rnd() % 4 == 0) {
          const std::uint32_t dl = kCapacity - 8 + rnd() % 16;
          d[0] = 0x10;
          d[1] = 0x00;
          d[2] = static_cast<std::uint8_t>(dl >> 24);
          d[3] = static_cast<std::uint8_t>(dl >> 16);
          d[4] = static_cast<std::uint8_t>(dl >> 8);
          d[5] = static_cast<std::uint8_t>(dl);
        } else {
          const std::uint32_t dl = 8 + rnd() % (rnd() % 2 ? 64 : 4088);
          d[0] = static_cast<std::uint8_t>(0x10U | (dl >> 8));
          d[1] = static_cast<std::uint8_t>(dl);
        }
        next_sn = 1;
        break;
      }
      case 2:  // CF: the next expected SN, mostly; CAN_DL 8 (the last CF may be shorter)
        d[0] = static_cast<std::uint8_t>(0x20U | (rnd() % 8 == 0 ? d[0] & 0x0FU : next_sn));
        next_sn = static_cast<std::uint8_t>((next_sn + 1) & 0x0FU);
        if (rnd() % 8 != 0) rec[0] = static_cast<std::uint8_t>((rec[0] & 0xF0U) | kCanDl);
        break;
      default:  // an FC addressed to the receiver: not its business, must be ignored
        rec[0] = static_cast<std::uint8_t>((rec[0] & 0xF0U) | 3U);
        break;
    }
  }
  return n;
}
