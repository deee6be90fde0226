// SocketCAN backend: the pure frame conversions always; the socket only where AF_CAN exists.
#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/factory/can_port_factory.hpp"
#include "hal/socketcan/socketcan_convert.hpp"

namespace gw::hal {
namespace {

TEST(HalSocketCanConvert, ClassicExtendedAndRtrMapToKernelIdFlags) {
  CanFrame f;
  f.id = 0x1ABCDEF0;
  f.extended = true;
  f.len = 3;
  f.data[0] = 0xDE;
  f.data[1] = 0xAD;
  f.data[2] = 0xBE;
  const can_frame k = socketcan::to_can_frame(f);
  EXPECT_EQ(k.can_id, 0x9ABCDEF0U);  // 0x1ABCDEF0 | CAN_EFF_FLAG 0x80000000
  EXPECT_EQ(k.can_dlc, 3);
  EXPECT_EQ(k.data[2], 0xBE);
  CanFrame back;
  const char* why = "";
  ASSERT_TRUE(socketcan::from_can_frame(k, back, &why));
  EXPECT_EQ(back.id, 0x1ABCDEF0U);
  EXPECT_TRUE(back.extended);
  EXPECT_EQ(std::memcmp(back.data, f.data, 3), 0);

  CanFrame r;
  r.id = 0x123;
  r.rtr = true;
  r.len = 4;
  const can_frame kr = socketcan::to_can_frame(r);
  EXPECT_EQ(kr.can_id, 0x40000123U);  // CAN_RTR_FLAG
  EXPECT_EQ(kr.can_dlc, 4);
  ASSERT_TRUE(socketcan::from_can_frame(kr, back, &why));
  EXPECT_TRUE(back.rtr);
  EXPECT_EQ(back.len, 4);
}

TEST(HalSocketCanConvert, FdSetsFdfAndKeepsBrsEsi) {
  CanFrame f;
  f.id = 0x7FF;
  f.fd = true;
  f.fd_flags = kCanFdBrs | kCanFdEsi;
  f.len = 12;
  for (std::uint8_t i = 0; i < 12; ++i) f.data[i] = i;
  const canfd_frame k = socketcan::to_canfd_frame(f);
  EXPECT_EQ(k.can_id, 0x7FFU);
  EXPECT_EQ(k.len, 12);
  EXPECT_EQ(k.flags, 0x07);  // BRS 0x01 | ESI 0x02 | FDF 0x04
  CanFrame back;
  const char* why = "";
  ASSERT_TRUE(socketcan::from_canfd_frame(k, back, &why));
  EXPECT_TRUE(back.fd);
  EXPECT_EQ(back.fd_flags, 0x03);  // FDF is implied by fd = true
  EXPECT_EQ(back.data[11], 11);
}

TEST(HalSocketCanConvert, BadKernelFramesAreRefusedWithReason) {
  can_frame k{};
  k.can_id = 0x123;
  k.can_dlc = 9;
  CanFrame f;
  const char* why = "";
  EXPECT_FALSE(socketcan::from_can_frame(k, f, &why));
  EXPECT_STREQ(why, "classic CAN len > 8");
  k.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  k.can_dlc = 8;
  EXPECT_FALSE(socketcan::from_can_frame(k, f, &why));
  EXPECT_STREQ(why, "error frame");
  canfd_frame kf{};
  kf.len = 65;
  EXPECT_FALSE(socketcan::from_canfd_frame(kf, f, &why));
  EXPECT_STREQ(why, "CAN FD len > 64");
}

TEST(HalSocketCanConvert, ErrorFramesDriveTheErrorState) {
  CanErrorState s;
  can_frame k{};
  k.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT;
  k.can_dlc = CAN_ERR_DLC;
  k.data[1] = CAN_ERR_CRTL_TX_WARNING;
  k.data[6] = 97;   // TEC
  k.data[7] = 12;   // REC
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::error_warning);
  EXPECT_EQ(s.tx_error_counter, 97);
  EXPECT_EQ(s.rx_error_counter, 12);
  k.data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_RX_OVERFLOW;
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::error_passive);
  EXPECT_EQ(s.rx_overruns, 1U);
  k.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::bus_off);
  k.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::error_active);
}

bool af_can_available() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return false;
  close(fd);
  return true;
}

TEST(HalSocketCan, OpenReportsWhyItCannot) {
  std::string error;
  if (!af_can_available()) {
    // This kernel has no CONFIG_CAN: the message must say which URI and why.
    EXPECT_EQ(open_can_port("socketcan:vcan0", error), nullptr);
    EXPECT_EQ(error.rfind("socketcan: vcan0: Address family not supported", 0), 0U) << error;
    return;
  }
  EXPECT_EQ(open_can_port("socketcan:nosuchcan9", error), nullptr);
  EXPECT_NE(error.find("socketcan: nosuchcan9: No such device"), std::string::npos) << error;
}

TEST(HalSocketCan, LiveVcanBroadcastAndReceiveOwn) {
  std::string error;
  auto a = af_can_available() ? open_can_port("socketcan:vcan0", error) : nullptr;
  if (!a) GTEST_SKIP() << "no vcan0 here (" << (af_can_available() ? error : "AF_CAN unsupported") << ")";
  auto b = open_can_port("socketcan:vcan0", error);
  ASSERT_NE(b, nullptr) << error;
  a->set_receive_own(true);
  CanFrame f;
  f.id = 0x321;
  f.len = 2;
  f.data[0] = 0xCA;
  f.data[1] = 0xFE;
  ASSERT_EQ(a->send(f), Status::ok);
  CanFrame r;
  ASSERT_EQ(b->receive(r, 1'000'000), Status::ok);
  EXPECT_EQ(r.id, 0x321U);
  EXPECT_EQ(r.data[1], 0xFE);
  ASSERT_EQ(a->receive(r, 1'000'000), Status::ok);  // own frame, CAN_RAW_RECV_OWN_MSGS
  EXPECT_EQ(r.id, 0x321U);
  const CanFilter none_match{0x100, 0x7FF};
  ASSERT_EQ(b->set_filters(&none_match, 1), Status::ok);
  ASSERT_EQ(a->send(f), Status::ok);
  EXPECT_EQ(b->receive(r, 100'000), Status::timeout);
}

// A raw kernel socket on `ifname` with CAN_RAW_FD_FRAMES (independent of the backend), or -1.
int raw_fd_socket(const char* ifname) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return -1;
  const int on = 1;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0 || ioctl(s, SIOCGIFINDEX, &ifr) != 0) {
    close(s);
    return -1;
  }
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(s);
    return -1;
  }
  timeval tv{1, 0};
  setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return s;
}

// vcan1 with MTU 72 (CANFD_MTU), as tests/vm/socketcan_live.sh creates it: the backend sends
// and receives CAN FD frames as canfd_frame through CAN_RAW_FD_FRAMES, seen the same way by a
// plain kernel socket, and still classic frames on the same interface.
TEST(HalSocketCan, LiveFdVcanCarriesCanFdFramesBothWays) {
  std::string error;
  auto a = af_can_available() ? open_can_port("socketcan:vcan1", error) : nullptr;
  if (!a) GTEST_SKIP() << "no vcan1 here (" << (af_can_available() ? error : "AF_CAN unsupported") << ")";
  auto b = open_can_port("socketcan:vcan1", error);
  ASSERT_NE(b, nullptr) << error;
  const int raw = raw_fd_socket("vcan1");
  ASSERT_GE(raw, 0) << std::strerror(errno);
  CanFrame f;
  f.id = 0x602;
  f.fd = true;
  f.fd_flags = kCanFdBrs;
  f.len = 64;
  for (std::uint8_t i = 0; i < 64; ++i) f.data[i] = static_cast<std::uint8_t>(7 * i + 3);
  ASSERT_EQ(a->send(f), Status::ok) << "is vcan1 at MTU 72 (ip link set vcan1 mtu 72)?";
  CanFrame r;
  ASSERT_EQ(b->receive(r, 1'000'000), Status::ok);
  EXPECT_TRUE(r.fd);
  EXPECT_EQ(r.id, 0x602U);
  EXPECT_EQ(r.len, 64);
  EXPECT_EQ(r.fd_flags, kCanFdBrs);
  EXPECT_EQ(std::memcmp(r.data, f.data, 64), 0);
  canfd_frame k{};
  ASSERT_EQ(read(raw, &k, sizeof k), static_cast<ssize_t>(CANFD_MTU));  // a canfd_frame on the wire
  EXPECT_EQ(k.can_id, 0x602U);
  EXPECT_EQ(k.len, 64);
  EXPECT_TRUE(k.flags & CANFD_BRS);
  EXPECT_FALSE(k.flags & CANFD_ESI);
  EXPECT_EQ(std::memcmp(k.data, f.data, 64), 0);

  // The kernel socket sends a 12-byte CAN FD frame with ESI on an extended ID; the backend gets it.
  canfd_frame kt{};
  kt.can_id = 0x1ABCDEF1U | CAN_EFF_FLAG;
  kt.len = 12;
  kt.flags = CANFD_ESI;
  for (std::uint8_t i = 0; i < 12; ++i) kt.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  ASSERT_EQ(write(raw, &kt, sizeof kt), static_cast<ssize_t>(CANFD_MTU)) << std::strerror(errno);
  ASSERT_EQ(b->receive(r, 1'000'000), Status::ok);
  EXPECT_TRUE(r.fd);
  EXPECT_TRUE(r.extended);
  EXPECT_EQ(r.id, 0x1ABCDEF1U);
  EXPECT_EQ(r.len, 12);
  EXPECT_EQ(r.fd_flags, kCanFdEsi);
  EXPECT_EQ(std::memcmp(r.data, kt.data, 12), 0);
  ASSERT_EQ(a->receive(r, 1'000'000), Status::ok);
  EXPECT_EQ(r.len, 12);

  // A classic frame on the same CAN FD interface stays classic (a can_frame, CAN_MTU).
  CanFrame c;
  c.id = 0x100;
  c.len = 8;
  c.data[7] = 0x77;
  ASSERT_EQ(a->send(c), Status::ok);
  ASSERT_EQ(b->receive(r, 1'000'000), Status::ok);
  EXPECT_FALSE(r.fd);
  EXPECT_EQ(r.len, 8);
  EXPECT_EQ(r.data[7], 0x77);
  ASSERT_EQ(read(raw, &k, sizeof k), static_cast<ssize_t>(CAN_MTU));
  close(raw);
}

// On a classic interface (vcan0, MTU 16) a CAN FD frame is refused and counted, not truncated.
TEST(HalSocketCan, LiveClassicVcanRefusesCanFdFrames) {
  std::string error;
  auto a = af_can_available() ? open_can_port("socketcan:vcan0", error) : nullptr;
  if (!a) GTEST_SKIP() << "no vcan0 here (" << (af_can_available() ? error : "AF_CAN unsupported") << ")";
  CanFrame f;
  f.id = 0x602;
  f.fd = true;
  f.len = 12;
  EXPECT_EQ(a->send(f), Status::invalid_frame);
  EXPECT_EQ(a->error_state().dropped, 1U);
  f.fd = false;
  f.len = 8;
  EXPECT_EQ(a->send(f), Status::ok);
}

}  // namespace
}  // namespace gw::hal
