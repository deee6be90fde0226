// vcan broadcast semantics, checked on both ring backends (inproc: and ubus: within one
// process; the multi-process case is in ubus_multiprocess_test.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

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

// Writers on several threads at once take turns on the ring's write lock: a reader gets
// every frame once, whole, in each sender's order (fewer frames than the ring holds, so
// none is overwritten before it is read).
TEST_P(BusSemantics, ConcurrentWritersNeitherLoseNorTearFrames) {
  constexpr int kWriters = 4;
  constexpr std::uint32_t kEach = 900;  // 3 600 < the ring's 4 096 slots
  auto rx = open();
  std::vector<std::unique_ptr<CanPort>> tx;
  for (int w = 0; w < kWriters; ++w) tx.push_back(open());
  std::vector<std::thread> threads;
  std::atomic<int> ready{0};
  for (int w = 0; w < kWriters; ++w)
    threads.emplace_back([&, w] {
      ready.fetch_add(1);
      while (ready.load() < kWriters) {  // all start together
      }
      for (std::uint32_t i = 0; i < kEach; ++i) {
        CanFrame f;
        f.id = 0x100 + static_cast<std::uint32_t>(w);
        f.len = 8;
        for (int b = 0; b < 4; ++b) f.data[b] = f.data[b + 4] = static_cast<std::uint8_t>(i >> (8 * b));
        while (tx[static_cast<std::size_t>(w)]->send(f) != Status::ok) {
        }
      }
    });
  for (auto& t : threads) t.join();
  std::uint32_t next[kWriters] = {};
  CanFrame f;
  for (std::uint32_t n = 0; n < kWriters * kEach; ++n) {
    ASSERT_EQ(rx->receive(f, 0), Status::ok) << n;
    ASSERT_GE(f.id, 0x100U);
    ASSERT_LT(f.id, 0x100U + kWriters);
    std::uint32_t i = 0, j = 0;
    for (int b = 0; b < 4; ++b) {
      i |= std::uint32_t{f.data[b]} << (8 * b);
      j |= std::uint32_t{f.data[b + 4]} << (8 * b);
    }
    EXPECT_EQ(i, j) << "torn frame";
    EXPECT_EQ(i, next[f.id - 0x100]++) << "sender order";
  }
  EXPECT_EQ(rx->receive(f, 0), Status::timeout);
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
