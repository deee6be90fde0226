// vcan broadcast semantics, checked on both ring backends (inproc: and ubus: within one
// process; the multi-process case is in ubus_multiprocess_test.cpp).
#include <gtest/gtest.h>

#include <string>

#include "tests/hal/ring_bus_fixture.hpp"

namespace gw::hal {
namespace {

using test::one_byte_frame;
class BusSemantics : public test::RingBusTest {};

TEST_P(BusSemantics, EveryOtherNodeGetsEachFrameInOrderSenderDoesNot) {
  auto a = open();
  auto b = open();
  auto c = open();
  for (std::uint8_t i = 0; i < 5; ++i) ASSERT_EQ(a->send(one_byte_frame(0x100, i)), Status::ok);
  ASSERT_EQ(b->send(one_byte_frame(0x200, 9)), Status::ok);
  for (auto* rx : {b.get(), c.get()}) {
    CanFrame f;
    for (std::uint8_t i = 0; i < 5; ++i) {
      ASSERT_EQ(rx->receive(f, 0), Status::ok);
      EXPECT_EQ(f.id, 0x100U);
      EXPECT_EQ(f.data[0], i);  // per-sender order
    }
    if (rx == c.get()) {
      ASSERT_EQ(rx->receive(f, 0), Status::ok);
      EXPECT_EQ(f.id, 0x200U);
    }
    EXPECT_EQ(rx->receive(f, 0), Status::timeout);  // b never sees its own 0x200
  }
  CanFrame f;
  ASSERT_EQ(a->receive(f, 0), Status::ok);  // a sees b's frame, not its own five
  EXPECT_EQ(f.id, 0x200U);
  EXPECT_EQ(a->receive(f, 1000), Status::timeout);
}

TEST_P(BusSemantics, ReceiveOwnFiltersAndLateJoin) {
  auto a = open();
  a->set_receive_own(true);
  ASSERT_EQ(a->send(one_byte_frame(0x10, 1)), Status::ok);  // before b joined: b never sees it
  auto b = open();
  const CanFilter only_0x2x{0x020, 0x7F0};
  ASSERT_EQ(b->set_filters(&only_0x2x, 1), Status::ok);
  ASSERT_EQ(a->send(one_byte_frame(0x11, 2)), Status::ok);
  ASSERT_EQ(a->send(one_byte_frame(0x25, 3)), Status::ok);
  CanFrame f;
  ASSERT_EQ(a->receive(f, 0), Status::ok);
  EXPECT_EQ(f.data[0], 1);
  ASSERT_EQ(a->receive(f, 0), Status::ok);
  EXPECT_EQ(f.data[0], 2);
  ASSERT_EQ(b->receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x25U);
  EXPECT_EQ(b->receive(f, 0), Status::timeout);
}

TEST_P(BusSemantics, FdAndExtendedFramesSurviveBitExact) {
  auto a = open();
  auto b = open();
  CanFrame fd;
  fd.id = 0x1ABCDEF0;
  fd.extended = true;
  fd.fd = true;
  fd.fd_flags = kCanFdBrs;
  fd.len = 64;
  for (std::uint8_t i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(i * 3 + 1);
  ASSERT_EQ(a->send(fd), Status::ok);
  CanFrame r;
  ASSERT_EQ(b->receive(r, 0), Status::ok);
  EXPECT_EQ(r.id, fd.id);
  EXPECT_TRUE(r.extended && r.fd && !r.rtr);
  EXPECT_EQ(r.fd_flags, kCanFdBrs);
  ASSERT_EQ(r.len, 64);
  for (int i = 0; i < 64; ++i) EXPECT_EQ(r.data[i], fd.data[i]) << i;
}

TEST_P(BusSemantics, InvalidFrameRejectedAndCounted) {
  auto a = open();
  CanFrame bad = one_byte_frame(0x800, 0);
  EXPECT_EQ(a->send(bad), Status::invalid_frame);
  bad = one_byte_frame(0x100, 0);
  bad.len = 9;
  EXPECT_EQ(a->send(bad), Status::invalid_frame);
  EXPECT_EQ(a->error_state().dropped, 2U);
}

TEST_P(BusSemantics, IdleNodeOverrunsWithoutBlockingTheSender) {
  auto idle = open();
  auto tx = open();
  auto rx = open();
  // 10000 frames into a 4096-slot ring: the sender never blocks; the idle node loses the
  // oldest 10000 - 4096 = 5904 and reads the newest 4096.
  for (int i = 0; i < 10000; ++i) {
    ASSERT_EQ(tx->send(one_byte_frame(0x1, static_cast<std::uint8_t>(i))), Status::ok);
    CanFrame f;
    ASSERT_EQ(rx->receive(f, 0), Status::ok);  // a node that keeps up loses nothing
    ASSERT_EQ(f.data[0], static_cast<std::uint8_t>(i));
  }
  CanFrame f;
  int got = 0;
  while (idle->receive(f, 0) == Status::ok) ++got;
  EXPECT_EQ(got, 4096);
  EXPECT_EQ(idle->error_state().rx_overruns, 5904U);
  EXPECT_EQ(rx->error_state().rx_overruns, 0U);
}

INSTANTIATE_TEST_SUITE_P(Backends, BusSemantics, ::testing::Values("inproc", "ubus"));

TEST(HalFactory, BadUrisGiveClearErrors) {
  std::string error;
  EXPECT_EQ(open_can_port("vcan0", error), nullptr);
  EXPECT_NE(error.find("has no scheme"), std::string::npos) << error;
  EXPECT_EQ(open_can_port("tcp:x", error), nullptr);
  EXPECT_NE(error.find("unknown scheme 'tcp'"), std::string::npos) << error;
  EXPECT_EQ(open_can_port("ubus:../etc", error), nullptr);
  EXPECT_NE(error.find("invalid channel name"), std::string::npos) << error;
  EXPECT_EQ(open_can_port("inproc:", error), nullptr);
  EXPECT_NE(error.find("missing channel name"), std::string::npos) << error;
}

}  // namespace
}  // namespace gw::hal
