// CanPort::set_wakeup_filter on the ring buses (inproc: and ubus:): a blocked receive() is
// woken only by a frame that passes the filter; frames before it stay queued, in order,
// nothing is lost; without a free WakeSlot a port falls back to waking on every frame.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "hal/ringbus/ring_port.hpp"
#include "tests/hal/ring_bus_fixture.hpp"

namespace gw::hal {
namespace {

constexpr std::uint32_t kWakeId = 0x010;
constexpr CanFilter kWakeOnly{kWakeId, kCanSffMask | kCanEffFlag | kCanRtrFlag};

CanFrame frame(std::uint32_t id, std::uint8_t byte0) { return test::one_byte_frame(id, byte0); }

class WakeupFilter : public test::RingBusTest {
 protected:
  static ring::RingPort& ring(CanPort& p) { return dynamic_cast<ring::RingPort&>(p); }
  static void wait_until_asleep(const ring::RingPort& p) {
    while (!p.asleep_on_wake_filter()) std::this_thread::yield();
  }
};

TEST_P(WakeupFilter, BlockedReceiveWakesOnlyForTheFilteredFrameAndThenReturnsAllInOrder) {
  auto reader = open();
  auto writer = open();
  reader->set_wakeup_filter(kWakeOnly);
  ASSERT_GE(ring(*reader).wake_slot(), 0);

  std::atomic<bool> wake_sent{false};
  bool wake_sent_when_returned = false;
  std::vector<std::uint32_t> ids;
  std::thread t([&] {
    CanFrame f;
    ASSERT_EQ(reader->receive(f, 10'000'000), Status::ok);  // 10 s: only a lost wake-up would reach it
    wake_sent_when_returned = wake_sent.load();
    ids.push_back(f.id);
    while (reader->receive(f, 0) == Status::ok) ids.push_back(f.id);
  });
  wait_until_asleep(ring(*reader));
  ASSERT_EQ(writer->send(frame(0x100, 1)), Status::ok);
  ASSERT_EQ(writer->send(frame(0x200, 2)), Status::ok);
  // Give a wrongly woken reader time to return before the wake frame goes out; a correct
  // reader is still asleep after it (the check below does not depend on this being long).
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_TRUE(ring(*reader).asleep_on_wake_filter());
  wake_sent = true;
  ASSERT_EQ(writer->send(frame(kWakeId, 3)), Status::ok);
  t.join();
  EXPECT_TRUE(wake_sent_when_returned) << "woken by a frame that does not pass the wake-up filter";
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x100, 0x200, kWakeId}));
  EXPECT_EQ(ring(*reader).wait_timeouts(), 0U);
  EXPECT_EQ(reader->error_state().rx_overruns, 0U);
}

TEST_P(WakeupFilter, QueuedFramesAreReturnedWithoutBlockingEvenIfNoneIsAWakeFrame) {
  auto reader = open();
  auto writer = open();
  reader->set_wakeup_filter(kWakeOnly);
  ASSERT_EQ(writer->send(frame(0x100, 1)), Status::ok);
  CanFrame f;
  ASSERT_EQ(reader->receive(f, 10'000'000), Status::ok);
  EXPECT_EQ(f.id, 0x100U);
  EXPECT_EQ(ring(*reader).sleeps(), 0U);
  // Nothing queued, no wake frame: the timeout ends the wait, and a frame that arrived
  // meanwhile without waking it is still returned (receive re-reads after the sleep).
  std::thread late([&] {
    wait_until_asleep(ring(*reader));
    (void)writer->send(frame(0x300, 2));
  });
  ASSERT_EQ(reader->receive(f, 200'000), Status::ok);
  late.join();
  EXPECT_EQ(f.id, 0x300U);
  EXPECT_EQ(ring(*reader).wait_timeouts(), 1U);
}

TEST_P(WakeupFilter, NoWakeupIsLostOverManyTicks) {
  // Lockstep-shaped ping-pong: the "host" sends a burst of 6 frames ending in the wake frame,
  // the "ECU" (wakes on it) reads the burst and answers with 2 frames, the host wakes on the
  // second. A lost wake-up would show as a sleep ending by its 10 s timeout.
  auto host = open();
  auto ecu = open();
  ecu->set_wakeup_filter(kWakeOnly);
  host->set_wakeup_filter(CanFilter{0x011, kCanSffMask | kCanEffFlag | kCanRtrFlag});
  constexpr int kTicks = 3000;
  std::thread ecu_thread([&] {
    CanFrame f;
    for (int tick = 0; tick < kTicks; ++tick) {
      int got = 0;
      for (;;) {
        ASSERT_EQ(ecu->receive(f, 10'000'000), Status::ok);
        ++got;
        if (f.id == kWakeId) break;
      }
      ASSERT_EQ(got, 6);
      ASSERT_EQ(f.data[0], static_cast<std::uint8_t>(tick));
      (void)ecu->send(frame(0x012, static_cast<std::uint8_t>(tick)));
      (void)ecu->send(frame(0x011, static_cast<std::uint8_t>(tick)));
    }
  });
  CanFrame f;
  for (int tick = 0; tick < kTicks; ++tick) {
    const auto b = static_cast<std::uint8_t>(tick);
    for (std::uint32_t id : {0x200U, 0x201U, 0x202U, 0x203U, 0x204U}) ASSERT_EQ(host->send(frame(id, b)), Status::ok);
    ASSERT_EQ(host->send(frame(kWakeId, b)), Status::ok);
    ASSERT_EQ(host->receive(f, 10'000'000), Status::ok);
    EXPECT_EQ(f.id, 0x012U);
    ASSERT_EQ(host->receive(f, 10'000'000), Status::ok);
    ASSERT_EQ(f.id, 0x011U);
    ASSERT_EQ(f.data[0], b);
  }
  ecu_thread.join();
  EXPECT_EQ(ring(*ecu).wait_timeouts(), 0U);
  EXPECT_EQ(ring(*host).wait_timeouts(), 0U);
  // At most one sleep per tick and side: the frames before the wake frame never woke anyone.
  EXPECT_LE(ring(*ecu).sleeps(), static_cast<std::uint64_t>(kTicks));
  EXPECT_LE(ring(*host).sleeps(), static_cast<std::uint64_t>(kTicks));
}

TEST_P(WakeupFilter, WithoutAFreeSlotAPortWakesOnEveryFrameAndAClosedPortFreesItsSlot) {
  std::vector<std::unique_ptr<CanPort>> holders;
  for (std::uint32_t i = 0; i < ring::kWakeSlots; ++i) {
    holders.push_back(open());
    holders.back()->set_wakeup_filter(kWakeOnly);
    EXPECT_EQ(ring(*holders.back()).wake_slot(), static_cast<int>(i));
  }
  auto extra = open();
  extra->set_wakeup_filter(kWakeOnly);
  EXPECT_EQ(ring(*extra).wake_slot(), -1);
  auto writer = open();
  // The fallback still receives everything (woken by any frame).
  std::thread t([&] {
    CanFrame f;
    ASSERT_EQ(extra->receive(f, 10'000'000), Status::ok);
    EXPECT_EQ(f.id, 0x100U);
  });
  while (ring(*extra).sleeps() == 0) std::this_thread::yield();
  ASSERT_EQ(writer->send(frame(0x100, 1)), Status::ok);
  t.join();
  EXPECT_EQ(ring(*extra).wait_timeouts(), 0U);
  // Closing a holder frees its slot; clearing the filter frees it too.
  holders[3].reset();
  extra->set_wakeup_filter(kWakeOnly);
  EXPECT_EQ(ring(*extra).wake_slot(), 3);
  extra->clear_wakeup_filter();
  EXPECT_EQ(ring(*extra).wake_slot(), -1);
}

INSTANTIATE_TEST_SUITE_P(RingBuses, WakeupFilter, ::testing::Values("inproc", "ubus"));

}  // namespace
}  // namespace gw::hal
