// End to end over the in-process bus: a paper-route-sized table (25 000 bytes) from one
// ECU's channel to another's, driven the way a 10 ms task would drive it.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "firmware/isotp/isotp_channel.hpp"
#include "hal/ringbus/inproc_bus.hpp"

namespace gw::fw::isotp {
namespace {

struct Node {
  std::unique_ptr<hal::CanPort> port;
  std::unique_ptr<Endpoint<kPlanRxCapacity>> ep;
  std::uint32_t frames_out = 0;
};

void pump(Node& n, std::uint64_t now) {
  hal::CanFrame f;
  while (n.port->receive(f, 0) == hal::Status::ok) n.ep->channel().on_frame(f, now);
  n.ep->channel().poll(now);
}

Node make_node(const std::string& bus, std::uint32_t tx, std::uint32_t rx, std::uint8_t bs) {
  std::string error;
  Node n;
  n.port = hal::open_inproc_port(bus, error);
  Config cfg;
  cfg.tx_id = tx;
  cfg.rx_id = rx;
  cfg.block_size = bs;
  cfg.padding = true;
  n.ep = std::make_unique<Endpoint<kPlanRxCapacity>>(cfg, *n.port);
  return n;
}

TEST(IsoTpTransfer, TwentyFiveKilobytesOverInprocWithBlockSize8) {
  Node a = make_node("isotp-25k", 0x700, 0x708, 0);
  Node b = make_node("isotp-25k", 0x708, 0x700, 8);
  std::string error;
  auto spy = hal::open_inproc_port("isotp-25k", error);  // a third node counting FCs
  static std::uint8_t table[25000];
  for (std::uint32_t i = 0; i < sizeof table; ++i) table[i] = static_cast<std::uint8_t>(i * 7U + (i >> 8));
  ASSERT_TRUE(a.ep->channel().sender().start(table, sizeof table, 0));
  std::uint64_t now = 0;
  int ticks = 0;
  while (!b.ep->channel().receiver().has_message() && ticks < 100000) {
    now += 1000;  // 1 ms steps
    pump(b, now);
    pump(a, now);
    ++ticks;
  }
  int fcs = 0;
  hal::CanFrame f;
  while (spy->receive(f, 0) == hal::Status::ok) {
    if (f.id == 0x708) {
      EXPECT_EQ(f.data[0], 0x30);  // always CTS
      ++fcs;
    }
  }
  const Receiver& r = b.ep->channel().receiver();
  ASSERT_TRUE(r.has_message()) << to_string(a.ep->channel().sender().result());
  ASSERT_EQ(r.size(), 25000U);
  for (std::uint32_t i = 0; i < 25000; ++i) ASSERT_EQ(r.data()[i], table[i]) << i;
  EXPECT_EQ(a.ep->channel().sender().result(), Result::ok);
  // Escape FF carries 2 bytes; ceil(24998 / 7) = 3572 CFs; 1 + 3572 = 3573 frames.
  EXPECT_EQ(a.ep->channel().sender().frames_sent(), 3573U);
  // FCs: one after the FF plus one after every 8th CF except the last (3572 % 8 = 4):
  // floor(3571 / 8) = 446, so 447.
  EXPECT_EQ(fcs, 447);
  EXPECT_EQ(spy->error_state().rx_overruns, 0U);
  EXPECT_EQ(r.stats().completed, 1U);
  EXPECT_EQ(a.port->error_state().rx_overruns + b.port->error_state().rx_overruns, 0U);
}

TEST(IsoTpTransfer, BothDirectionsAtOnce) {
  Node a = make_node("isotp-duplex", 0x700, 0x708, 4);
  Node b = make_node("isotp-duplex", 0x708, 0x700, 0);
  static std::uint8_t ab[5000], ba[3000];
  for (int i = 0; i < 5000; ++i) ab[i] = static_cast<std::uint8_t>(i);
  for (int i = 0; i < 3000; ++i) ba[i] = static_cast<std::uint8_t>(255 - i % 256);
  ASSERT_TRUE(a.ep->channel().sender().start(ab, sizeof ab, 0));  // escape FF (5000 > 4095)
  ASSERT_TRUE(b.ep->channel().sender().start(ba, sizeof ba, 0));  // 12-bit FF
  std::uint64_t now = 0;
  for (int t = 0; t < 10000 && !(a.ep->channel().receiver().has_message() &&
                                 b.ep->channel().receiver().has_message());
       ++t) {
    now += 1000;
    pump(a, now);
    pump(b, now);
  }
  ASSERT_TRUE(b.ep->channel().receiver().has_message());
  ASSERT_TRUE(a.ep->channel().receiver().has_message());
  EXPECT_EQ(b.ep->channel().receiver().size(), 5000U);
  EXPECT_EQ(a.ep->channel().receiver().size(), 3000U);
  EXPECT_EQ(b.ep->channel().receiver().data()[4999], static_cast<std::uint8_t>(4999));
  EXPECT_EQ(a.ep->channel().receiver().data()[2999], static_cast<std::uint8_t>(255 - 2999 % 256));
}

}  // namespace
}  // namespace gw::fw::isotp
