// SocketCAN backend: the pure frame conversions always; the socket only where AF_CAN exists.
#include <gtest/gtest.h>
#include <linux/can/error.h>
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
  EXPECT_EQ(s.level, ErrorLevel::kErrorWarning);
  EXPECT_EQ(s.tx_error_counter, 97);
  EXPECT_EQ(s.rx_error_counter, 12);
  k.data[1] = CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_RX_OVERFLOW;
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::kErrorPassive);
  EXPECT_EQ(s.rx_overruns, 1U);
  k.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::kBusOff);
  k.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  socketcan::apply_error_frame(k, s);
  EXPECT_EQ(s.level, ErrorLevel::kErrorActive);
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
  ASSERT_EQ(a->send(f), Status::kOk);
  CanFrame r;
  ASSERT_EQ(b->receive(r, 1'000'000), Status::kOk);
  EXPECT_EQ(r.id, 0x321U);
  EXPECT_EQ(r.data[1], 0xFE);
  ASSERT_EQ(a->receive(r, 1'000'000), Status::kOk);  // own frame, CAN_RAW_RECV_OWN_MSGS
  EXPECT_EQ(r.id, 0x321U);
  const CanFilter none_match{0x100, 0x7FF};
  ASSERT_EQ(b->set_filters(&none_match, 1), Status::kOk);
  ASSERT_EQ(a->send(f), Status::kOk);
  EXPECT_EQ(b->receive(r, 100'000), Status::kTimeout);
}

}  // namespace
}  // namespace gw::hal
