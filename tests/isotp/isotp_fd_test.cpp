// ISO-TP over CAN FD (ISO 15765-2:2016): the byte sequences below are written out by hand
// from the standard's rules (§9.6.2 SF with the escape for CAN_DL > 8, §9.6.3 FF filling
// TX_DL with FF_DLmin and the 32-bit escape above 4095, §9.6.4 CFs of TX_DL, RX_DL taken from
// the FF's CAN_DL, §10.4.2.2 padding to the next CAN FD data length), then full plan tables
// round-trip at every TX_DL.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "firmware/isotp/isotp_channel.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "hal/can_status.hpp"
#include "hal/ringbus/inproc_bus.hpp"
#include "recording_port.hpp"

namespace gw::fw::isotp {
namespace {

using test::frame;
using test::hex;

hal::CanFrame fd_frame(std::uint32_t id, std::vector<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = id;
  f.fd = true;
  f.fd_flags = hal::kCanFdBrs;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

// n bytes 1, 2, 3, ... (mod 256) from `first` on.
std::vector<std::uint8_t> counting(std::size_t n, std::uint8_t first = 1) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(first + i);
  return v;
}

std::string hex_bytes(const std::vector<std::uint8_t>& v) {
  hal::CanFrame f;
  for (std::uint8_t b : v) f.data[f.len++] = b;
  return hex(f);
}

Config fd_config(std::uint8_t tx_dl) {
  Config c;
  c.tx_id = 0x7E0;
  c.rx_id = 0x7E8;
  c.fd = true;
  c.tx_dl = tx_dl;
  return c;
}

TEST(IsoTpFdPci, DataLengthsAndLimits) {
  for (int dl : {8, 12, 16, 20, 24, 32, 48, 64}) EXPECT_TRUE(valid_tx_dl(static_cast<std::uint8_t>(dl))) << dl;
  for (int dl : {0, 7, 9, 10, 11, 13, 33, 63, 65}) EXPECT_FALSE(valid_tx_dl(static_cast<std::uint8_t>(dl))) << dl;
  // ISO 11898-1:2015 DLC 9..15 lengths: the next one up.
  const std::uint8_t want[65] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  12, 12, 12, 12, 16, 16, 16, 16,
                                 20, 20, 20, 20, 24, 24, 24, 24, 32, 32, 32, 32, 32, 32, 32, 32, 48,
                                 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 48, 64, 64,
                                 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64, 64};
  for (std::uint8_t n = 0; n <= 64; ++n) {
    EXPECT_EQ(fd_frame_len(n), want[n]) << int(n);
    EXPECT_TRUE(hal::is_fd_length(fd_frame_len(n))) << int(n);
  }
  EXPECT_EQ(sf_max_data(8), 7);
  EXPECT_EQ(sf_max_data(12), 10);
  EXPECT_EQ(sf_max_data(64), 62);
  EXPECT_EQ(ff_dl_min(8), 8U);
  EXPECT_EQ(ff_dl_min(12), 11U);
  EXPECT_EQ(ff_dl_min(64), 63U);
  EXPECT_EQ(ff_data(64, 4095), 62);
  EXPECT_EQ(ff_data(64, 4096), 58);
  EXPECT_EQ(cf_data(64), 63);
  Config c;
  EXPECT_EQ(config_error(c), nullptr);
  c.tx_dl = 64;
  EXPECT_STREQ(config_error(c), "TX_DL above 8 needs CAN FD frames");
  c.fd = true;
  EXPECT_EQ(config_error(c), nullptr);
  c.tx_dl = 10;
  EXPECT_STREQ(config_error(c), "TX_DL must be 8, 12, 16, 20, 24, 32, 48 or 64");
}

TEST(IsoTpFdPci, SingleFrameForms) {
  // CAN_DL ≤ 8: SF_DL in the nibble.
  const std::uint8_t short_sf[8] = {0x03, 0xA, 0xB, 0xC, 0xCC, 0xCC, 0xCC, 0xCC};
  SingleFrameInfo sf = read_sf_pci(short_sf, 8);
  EXPECT_TRUE(sf.valid);
  EXPECT_EQ(sf.sf_dl, 3);
  EXPECT_EQ(sf.data_offset, 1);
  // CAN_DL 12, escape: 00 0A + 10 bytes.
  std::uint8_t esc[64] = {0x00, 0x0A};
  sf = read_sf_pci(esc, 12);
  EXPECT_TRUE(sf.valid);
  EXPECT_EQ(sf.sf_dl, 10);
  EXPECT_EQ(sf.data_offset, 2);
  esc[1] = 11;  // 11 + 2 > 12: not carried by the frame
  EXPECT_FALSE(read_sf_pci(esc, 12).valid);
  esc[1] = 0;  // SF_DL 0
  EXPECT_FALSE(read_sf_pci(esc, 12).valid);
  esc[1] = 62;
  EXPECT_TRUE(read_sf_pci(esc, 64).valid);
  const std::uint8_t nibble_on_fd[12] = {0x05, 1, 2, 3, 4, 5};  // CAN_DL > 8 needs the escape
  EXPECT_FALSE(read_sf_pci(nibble_on_fd, 12).valid);
  const std::uint8_t esc_on_8[8] = {0x00, 0x05, 1, 2, 3, 4, 5};  // the escape needs CAN_DL > 8
  EXPECT_FALSE(read_sf_pci(esc_on_8, 8).valid);
  std::uint8_t out[2] = {};
  EXPECT_EQ(write_sf_pci(7, out), 1);
  EXPECT_EQ(out[0], 0x07);
  EXPECT_EQ(write_sf_pci(62, out), 2);
  EXPECT_EQ(out[0], 0x00);
  EXPECT_EQ(out[1], 0x3E);
}

TEST(IsoTpFdPci, FirstFrameRxDlAndFfDlMin) {
  std::uint8_t ff[64] = {0x10, 0x3E};  // FF_DL 62 fits an escape SF at RX_DL 64
  EXPECT_FALSE(read_ff_pci(ff, 64).valid);
  ff[1] = 0x3F;  // 63 = FF_DLmin(64)
  FirstFrameInfo info = read_ff_pci(ff, 64);
  EXPECT_TRUE(info.valid);
  EXPECT_EQ(info.rx_dl, 64);
  EXPECT_EQ(info.data_offset, 2);
  ff[1] = 0x0A;  // 10 < FF_DLmin(12) = 11
  EXPECT_FALSE(read_ff_pci(ff, 12).valid);
  ff[1] = 0x0B;
  EXPECT_EQ(read_ff_pci(ff, 12).rx_dl, 12);
  EXPECT_FALSE(read_ff_pci(ff, 10).valid);  // CAN_DL 10 is no CAN FD length
  EXPECT_FALSE(read_ff_pci(ff, 7).valid);   // an FF fills at least 8
  const std::uint8_t esc[64] = {0x10, 0x00, 0x00, 0x01, 0x00, 0x00};  // FF_DL 65536
  info = read_ff_pci(esc, 64);
  EXPECT_TRUE(info.valid);
  EXPECT_EQ(info.ff_dl, 65536U);
  EXPECT_EQ(info.data_offset, 6);
}

TEST(IsoTpFdSender, SingleFramesAtTxDl64) {
  Config cfg = fd_config(64);
  test::RecordingPort port;
  Sender s(cfg, port);
  const auto msg5 = counting(5);
  ASSERT_TRUE(s.start(msg5.data(), 5, 0));  // fits the 4-bit SF_DL: a CAN_DL 6 FD frame
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "05 01 02 03 04 05");
  EXPECT_TRUE(port.sent[0].fd);
  EXPECT_EQ(port.sent[0].fd_flags, hal::kCanFdBrs);
  EXPECT_EQ(hal::validate_frame(port.sent[0]), hal::FrameError::none);
  const auto msg7 = counting(7);
  ASSERT_TRUE(s.start(msg7.data(), 7, 0));
  EXPECT_EQ(hex(port.sent[1]), "07 01 02 03 04 05 06 07");
  const auto msg10 = counting(10);  // escape: 00 0A + 10 = 12 bytes, CAN_DL 12 exactly
  ASSERT_TRUE(s.start(msg10.data(), 10, 0));
  EXPECT_EQ(hex(port.sent[2]), "00 0A 01 02 03 04 05 06 07 08 09 0A");
  const auto msg11 = counting(11);  // 13 PDU bytes: CAN_DL 16, three pad bytes
  ASSERT_TRUE(s.start(msg11.data(), 11, 0));
  EXPECT_EQ(hex(port.sent[3]), "00 0B 01 02 03 04 05 06 07 08 09 0A 0B CC CC CC");
  const auto msg62 = counting(62);  // the largest SF at TX_DL 64
  ASSERT_TRUE(s.start(msg62.data(), 62, 0));
  ASSERT_EQ(port.sent[4].len, 64);
  EXPECT_EQ(port.sent[4].data[0], 0x00);
  EXPECT_EQ(port.sent[4].data[1], 62);
  EXPECT_EQ(port.sent[4].data[63], 62);
  EXPECT_EQ(s.result(), Result::ok);
  EXPECT_EQ(s.frames_sent(), 1U);
  // With padding, a short SF is padded to 8 (§10.4.2.1), as on classic CAN.
  cfg.padding = true;
  Sender p(cfg, port);
  ASSERT_TRUE(p.start(msg5.data(), 5, 0));
  EXPECT_EQ(hex(port.sent[5]), "05 01 02 03 04 05 CC CC");
}

TEST(IsoTpFdSender, FirstAndConsecutiveFramesFillTxDl) {
  Config cfg = fd_config(64);
  test::RecordingPort port;
  Sender s(cfg, port);
  const auto msg = counting(100);  // 63 bytes would still be an FF (> 62)
  ASSERT_TRUE(s.start(msg.data(), 100, 0));
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(port.sent[0].len, 64);  // 10 64 + 62 data bytes
  EXPECT_EQ(hex(port.sent[0]).substr(0, 17), "10 64 01 02 03 04");
  EXPECT_EQ(port.sent[0].data[63], 62);
  s.on_flow_control(frame(0x7E8, {0x30, 0x00, 0x00}), 0);  // a classic FC is fine too
  ASSERT_EQ(port.sent.size(), 2U);
  // 38 bytes left: 21 + 38 = 39 PDU bytes, CAN_DL 48, nine pad bytes.
  std::vector<std::uint8_t> want = {0x21};
  for (std::uint8_t b = 63; b <= 100; ++b) want.push_back(b);
  for (int i = 0; i < 9; ++i) want.push_back(0xCC);
  EXPECT_EQ(hex(port.sent[1]), hex_bytes(want));
  EXPECT_EQ(s.result(), Result::ok);
}

TEST(IsoTpFdSender, EscapeFirstFrameAbove4095) {
  Config cfg = fd_config(64);
  test::RecordingPort port;
  Sender s(cfg, port);
  static std::uint8_t msg[5000];
  for (std::uint32_t i = 0; i < sizeof msg; ++i) msg[i] = static_cast<std::uint8_t>(i);
  cfg.max_frames_per_poll = 200;
  ASSERT_TRUE(s.start(msg, sizeof msg, 0));
  // 5000 = 0x1388: 10 00 00 00 13 88 + 58 data bytes.
  EXPECT_EQ(hex(port.sent[0]).substr(0, 23), "10 00 00 00 13 88 00 01");
  EXPECT_EQ(port.sent[0].len, 64);
  EXPECT_EQ(port.sent[0].data[63], 57);
  s.on_flow_control(fd_frame(0x7E8, {0x30, 0x00, 0x00}), 0);
  // 4942 bytes left = 78 CFs of 63 + one of 28 (29 PDU bytes → CAN_DL 32).
  ASSERT_EQ(port.sent.size(), 80U);
  for (std::size_t i = 1; i < 80; ++i) {
    EXPECT_EQ(port.sent[i].data[0], 0x20 | (i & 0x0F)) << i;  // SN 1..15, 0, 1, ...
    EXPECT_EQ(port.sent[i].len, i < 79 ? 64 : 32) << i;
  }
  EXPECT_EQ(port.sent[1].data[1], 58);
  EXPECT_EQ(port.sent[79].data[28], static_cast<std::uint8_t>(4999));
  EXPECT_EQ(port.sent[79].data[29], 0xCC);
  EXPECT_EQ(s.result(), Result::ok);
  // Classic, TX_DL 8, same message: escape FF with 2 data bytes, 4998 / 7 = 714 CFs.
  Config classic;
  classic.tx_id = 0x7E0;
  classic.max_frames_per_poll = 1000;
  Sender c(classic, port);
  port.sent.clear();
  ASSERT_TRUE(c.start(msg, sizeof msg, 0));
  EXPECT_EQ(hex(port.sent[0]), "10 00 00 00 13 88 00 01");
  EXPECT_FALSE(port.sent[0].fd);
  c.on_flow_control(frame(0x7E8, {0x30, 0x00, 0x00}), 0);
  EXPECT_EQ(port.sent.size(), 715U);
  EXPECT_EQ(c.result(), Result::ok);
}

TEST(IsoTpFdSender, RefusesAnUnusableConfiguration) {
  Config cfg;
  cfg.tx_dl = 64;  // without fd
  test::RecordingPort port;
  Sender s(cfg, port);
  const auto msg = counting(20);
  EXPECT_FALSE(s.start(msg.data(), 20, 0));
  cfg.fd = true;
  cfg.tx_dl = 40;
  EXPECT_FALSE(s.start(msg.data(), 20, 0));
  EXPECT_TRUE(port.sent.empty());
}

struct FdReceiverFixture : ::testing::Test {
  FdReceiverFixture() {
    cfg.tx_id = 0x7E8;
    cfg.rx_id = 0x7E0;
    cfg.fd = true;
  }
  Config cfg;
  test::RecordingPort port;
  std::uint8_t buf[256] = {};
};

TEST_F(FdReceiverFixture, EscapeSingleFrame) {
  Receiver r(cfg, port, buf, sizeof buf);
  std::vector<std::uint8_t> b = {0x00, 0x0B};
  for (std::uint8_t i = 1; i <= 11; ++i) b.push_back(i);
  b.insert(b.end(), {0xCC, 0xCC, 0xCC});
  r.on_frame(fd_frame(0x7E0, b), 0);
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(r.size(), 11U);
  EXPECT_EQ(r.data()[10], 11);
  EXPECT_TRUE(port.sent.empty());
}

TEST_F(FdReceiverFixture, RxDlFromTheFirstFrameGovernsTheConsecutiveFrames) {
  Receiver r(cfg, port, buf, sizeof buf);
  // FF at CAN_DL 16: RX_DL 16, FF_DL 40 = 14 + 15 + 11.
  std::vector<std::uint8_t> ff = {0x10, 0x28};
  for (std::uint8_t i = 1; i <= 14; ++i) ff.push_back(i);
  r.on_frame(fd_frame(0x7E0, ff), 0);
  ASSERT_TRUE(r.receiving());
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "30 00 00");
  EXPECT_TRUE(port.sent[0].fd);  // our FC goes out in our link layer's format
  std::vector<std::uint8_t> cf1 = {0x21};
  for (std::uint8_t i = 15; i <= 29; ++i) cf1.push_back(i);
  std::vector<std::uint8_t> cf1_long = cf1;
  cf1_long.insert(cf1_long.end(), {0xCC, 0xCC, 0xCC, 0xCC});  // CAN_DL 20 > RX_DL
  r.on_frame(fd_frame(0x7E0, cf1_long), 1);
  std::vector<std::uint8_t> cf1_short(cf1.begin(), cf1.begin() + 12);  // CAN_DL 12 < RX_DL, not the last
  r.on_frame(fd_frame(0x7E0, cf1_short), 2);
  hal::CanFrame classic = frame(0x7E0, {0x21, 15, 16, 17, 18, 19, 20, 21});  // classic CF in an FD transfer
  r.on_frame(classic, 3);
  EXPECT_EQ(r.stats().malformed, 3U);
  EXPECT_EQ(r.bytes_received(), 14U);
  r.on_frame(fd_frame(0x7E0, cf1), 4);
  EXPECT_EQ(r.bytes_received(), 29U);
  // Last CF: 11 bytes owed, 12 PDU bytes: CAN_DL 12 < RX_DL is allowed for the last one.
  std::vector<std::uint8_t> cf2 = {0x22};
  for (std::uint8_t i = 30; i <= 40; ++i) cf2.push_back(i);
  r.on_frame(fd_frame(0x7E0, cf2), 5);
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(r.size(), 40U);
  for (std::uint8_t i = 0; i < 40; ++i) EXPECT_EQ(r.data()[i], i + 1) << int(i);
}

TEST_F(FdReceiverFixture, InvalidFdFirstFramesAreIgnored) {
  Receiver r(cfg, port, buf, sizeof buf);
  std::vector<std::uint8_t> ff(64, 0xCC);
  ff[0] = 0x10;
  ff[1] = 62;  // < FF_DLmin(64) = 63
  r.on_frame(fd_frame(0x7E0, ff), 0);
  std::vector<std::uint8_t> ff10(10, 0);  // CAN_DL 10 is no TX_DL
  ff10[0] = 0x10;
  ff10[1] = 20;
  r.on_frame(fd_frame(0x7E0, ff10), 0);
  EXPECT_EQ(r.stats().malformed, 2U);
  EXPECT_FALSE(r.receiving());
  EXPECT_TRUE(port.sent.empty());
}

TEST_F(FdReceiverFixture, HeldOffFdFirstFrameKeepsItsRxDl) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(fd_frame(0x7E0, {0x02, 1, 2}), 0);
  ASSERT_TRUE(r.has_message());
  std::vector<std::uint8_t> ff = {0x10, 0x50};  // FF_DL 80 at RX_DL 64: 62 + 18
  for (std::uint8_t i = 1; i <= 62; ++i) ff.push_back(i);
  r.on_frame(fd_frame(0x7E0, ff), 10);
  EXPECT_EQ(port.sent.back().data[0], 0x31);  // WAIT
  r.release(20);
  EXPECT_EQ(port.sent.back().data[0], 0x30);  // the held FF taken with CTS
  std::vector<std::uint8_t> cf = {0x21};
  for (std::uint8_t i = 63; i <= 80; ++i) cf.push_back(i);
  cf.push_back(0xCC);  // 20 bytes: CAN_DL 20
  r.on_frame(fd_frame(0x7E0, cf), 30);
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(r.size(), 80U);
  EXPECT_EQ(r.data()[79], 80);
}

// A full plan table (kMaxTablePoints points, 15 030 bytes serialised) from one node to the
// other over the in-process bus, at every TX_DL; the frame count is the standard's.
TrajectoryTable full_table() {
  static double v[kMaxTablePoints], t[kMaxTablePoints], a[kMaxTablePoints];
  for (int k = 0; k < kMaxTablePoints; ++k) {
    v[k] = 5.0 + 10.0 * (k % 97) / 97.0;
    t[k] = 0.5 * k;
    a[k] = -1.0 + 2.0 * (k % 13) / 13.0;
  }
  TrajectoryTable table;
  EXPECT_EQ(table.assign(0.0, 2.0, kMaxTablePoints, v, t, a, 0), TableError::ok);
  return table;
}

std::uint32_t expected_frames(std::uint32_t size, std::uint8_t tx_dl) {
  const std::uint32_t first = ff_data(tx_dl, size);
  return 1U + (size - first + cf_data(tx_dl) - 1U) / cf_data(tx_dl);
}

TEST(IsoTpFdTransfer, FullPlanTableRoundTripsAtEveryTxDl) {
  const TrajectoryTable table = full_table();
  static std::uint8_t wire[kMaxSerializedTableBytes];
  std::size_t size = 0;
  ASSERT_EQ(table.serialize(wire, sizeof wire, &size), TableError::ok);
  ASSERT_EQ(size, kMaxSerializedTableBytes);
  for (int dl : {8, 12, 16, 20, 24, 32, 48, 64}) {
    for (bool fd : {false, true}) {
      if (dl > 8 && !fd) continue;
      SCOPED_TRACE("TX_DL " + std::to_string(dl) + (fd ? " FD" : " classic"));
      const std::string bus = "isotp-fd-" + std::to_string(dl) + (fd ? "f" : "c");
      std::string error;
      auto pa = hal::open_inproc_port(bus, error);
      auto pb = hal::open_inproc_port(bus, error);
      auto spy = hal::open_inproc_port(bus, error);
      Config ca;
      ca.tx_id = 0x602;
      ca.rx_id = 0x603;
      ca.fd = fd;
      ca.tx_dl = static_cast<std::uint8_t>(dl);
      ca.padding = true;
      Config cb = ca;
      cb.tx_id = 0x603;
      cb.rx_id = 0x602;
      auto a = std::make_unique<Endpoint<kPlanRxCapacity>>(ca, *pa);
      auto b = std::make_unique<Endpoint<kPlanRxCapacity>>(cb, *pb);
      ASSERT_TRUE(a->channel().sender().start(wire, static_cast<std::uint32_t>(size), 0));
      std::uint64_t now = 0;
      for (int ticks = 0; !b->channel().receiver().has_message() && ticks < 10000; ++ticks) {
        now += 1000;
        hal::CanFrame f;
        while (pb->receive(f, 0) == hal::Status::ok) b->channel().on_frame(f, now);
        b->channel().poll(now);
        while (pa->receive(f, 0) == hal::Status::ok) a->channel().on_frame(f, now);
        a->channel().poll(now);
      }
      ASSERT_TRUE(b->channel().receiver().has_message());
      EXPECT_EQ(a->channel().sender().result(), Result::ok);
      const std::uint32_t frames = expected_frames(static_cast<std::uint32_t>(size), static_cast<std::uint8_t>(dl));
      EXPECT_EQ(a->channel().sender().frames_sent(), frames);
      TrajectoryTable got;
      ASSERT_EQ(got.deserialize(b->channel().receiver().data(), b->channel().receiver().size()), TableError::ok);
      EXPECT_TRUE(got == table);
      std::uint32_t data_frames = 0;
      hal::CanFrame f;
      while (spy->receive(f, 0) == hal::Status::ok) {
        EXPECT_EQ(f.fd, fd);
        EXPECT_EQ(hal::validate_frame(f), hal::FrameError::none);
        if (f.id == 0x602) {
          ++data_frames;
          EXPECT_LE(f.len, dl);
        }
      }
      EXPECT_EQ(data_frames, frames);
    }
  }
  // The figures of docs/canfd.md: 15 030 bytes take 2 148 classic frames and 239 at TX_DL 64.
  EXPECT_EQ(expected_frames(15030, 8), 2148U);
  EXPECT_EQ(expected_frames(15030, 64), 239U);
}

}  // namespace
}  // namespace gw::fw::isotp

namespace gw::fw::isotp {
namespace {

// The real-time pacing of the ECU: polled every 1 ms, STmin 2 ms (classic) / 3 ms (CAN FD)
// announced by the receiver's FC 30 ms after the FF; a full plan table goes out completely.
TEST(IsoTpFdTransfer, StMinPacedFullTableAsTheRealTimeEcuPollsIt) {
  static std::uint8_t table[15030];
  for (std::uint32_t i = 0; i < sizeof table; ++i) table[i] = static_cast<std::uint8_t>(i);
  for (bool fd : {false, true}) {
    Config cfg;
    cfg.tx_id = 0x602;
    cfg.rx_id = 0x603;
    cfg.fd = fd;
    cfg.tx_dl = fd ? 64 : 8;
    cfg.padding = true;
    cfg.max_frames_per_poll = 8;
    test::RecordingPort port;
    Sender s(cfg, port);
    std::uint64_t now = 5'000'000;
    ASSERT_TRUE(s.start(table, sizeof table, now));
    for (int i = 0; i < 30; ++i) s.poll(now += 1000);
    hal::CanFrame fc = frame(0x603, {0x30, 0x00, static_cast<std::uint8_t>(fd ? 3 : 2), 0xCC, 0xCC, 0xCC, 0xCC, 0xCC});
    fc.fd = fd;
    s.on_flow_control(fc, now);
    for (int i = 0; i < 20000 && s.busy(); ++i) s.poll(now += 1000);
    EXPECT_EQ(s.result(), Result::ok) << to_string(s.result());
    EXPECT_EQ(port.sent.size(), fd ? 239U : 2148U);
  }
}

}  // namespace
}  // namespace gw::fw::isotp
