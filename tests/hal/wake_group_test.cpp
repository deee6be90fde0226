// Wake groups on the ring buses (inproc: and ubus:, ?wake=<group>): readers of many channels
// sleep on one group word, a writer deferring its wakes rings them all with one flush, no
// wake-up is lost under a lockstep-shaped stress (threads, and for ubus processes), a
// deferred wake without a flush wakes nobody, every other wake stays immediate, and bad
// group names are refused with a message naming them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hal/factory/bus_uri.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "hal/ringbus/ring_port.hpp"
#include "hal/ringbus/ubus.hpp"
#include "tests/hal/ring_bus_fixture.hpp"

namespace gw::hal {
namespace {

constexpr std::uint32_t kSyncId = 0x010;  // the readers' wake frame (the SimSync's role)
constexpr std::uint32_t kDoneId = 0x011;  // the host's wake frame (the EcuTickDone's role)
constexpr CanFilter kSyncOnly{kSyncId, kCanSffMask | kCanEffFlag | kCanRtrFlag};
constexpr CanFilter kDoneOnly{kDoneId, kCanSffMask | kCanEffFlag | kCanRtrFlag};

CanFrame frame(std::uint32_t id, std::uint8_t byte0) { return test::one_byte_frame(id, byte0); }
ring::RingPort& ring(CanPort& p) { return dynamic_cast<ring::RingPort&>(p); }
void wait_until_asleep(const ring::RingPort& p) {
  while (!p.asleep_on_wake_filter()) std::this_thread::yield();
}

class WakeGroupTest : public test::RingBusTest {
 protected:
  void TearDown() override {
    for (int k = 0; k < kMaxChannels; ++k) ubus_remove(channel(k));
    ubus_remove(group());
  }
  static constexpr int kMaxChannels = 8;
  std::string channel(int k) const { return channel_ + "-c" + std::to_string(k); }
  std::string group() const { return channel_ + "-wake"; }
  std::unique_ptr<CanPort> open_on(int k, bool grouped = true) {
    std::string error;
    auto p = open_can_port(GetParam() + ":" + channel(k) + (grouped ? "?wake=" + group() : ""), error);
    EXPECT_NE(p, nullptr) << error;
    return p;
  }
};

TEST_P(WakeGroupTest, OneFlushWakesEveryGroupedReaderAndRingsTheGroupOnce) {
  constexpr int kChannels = 5;
  std::vector<std::unique_ptr<CanPort>> readers, writers;
  for (int k = 0; k < kChannels; ++k) {
    readers.push_back(open_on(k));
    writers.push_back(open_on(k));
    readers.back()->set_wakeup_filter(kSyncOnly);
    ASSERT_TRUE(ring(*readers.back()).sleeps_on_group()) << "futex_waitv missing on this kernel?";
    writers.back()->defer_wakes(true);
  }
  const ring::WakeGroup* g = ring(*writers[0]).wake_group();
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g, ring(*readers[kChannels - 1]).wake_group()) << "one group object per process";
  std::atomic<bool> flushed{false};
  std::vector<int> woken_after_flush(kChannels, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < kChannels; ++k)
    threads.emplace_back([&, k] {
      CanFrame f;
      ASSERT_EQ(readers[k]->receive(f, 10'000'000), Status::ok);  // only a lost wake-up reaches 10 s
      woken_after_flush[k] = flushed.load() ? 1 : 0;
      EXPECT_EQ(f.id, kSyncId);
    });
  for (auto& r : readers) wait_until_asleep(ring(*r));
  const std::uint32_t word_before = g->header()->word.load();
  for (int k = 0; k < kChannels; ++k) ASSERT_EQ(writers[k]->send(frame(kSyncId, 1)), Status::ok);
  // Deferred: the wake frames are published but nobody is woken until the flush.
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  for (auto& r : readers) EXPECT_TRUE(ring(*r).asleep_on_wake_filter());
  flushed = true;
  for (auto& w : writers) w->flush_wakes();  // the first rings, the others find nothing pending
  for (auto& t : threads) t.join();
  EXPECT_EQ(g->header()->word.load() - word_before, 1U) << "the group is rung once per flush";
  for (int k = 0; k < kChannels; ++k) {
    EXPECT_EQ(woken_after_flush[k], 1) << "reader " << k << " woken before the flush";
    EXPECT_EQ(ring(*readers[k]).wait_timeouts(), 0U);
  }
}

TEST_P(WakeGroupTest, DeferredWakeWithoutFlushWakesNobody) {
  auto reader = open_on(0);
  auto writer = open_on(0);
  reader->set_wakeup_filter(kSyncOnly);
  writer->defer_wakes(true);
  std::thread late([&] {
    wait_until_asleep(ring(*reader));
    (void)writer->send(frame(kSyncId, 7));
  });
  const auto t0 = std::chrono::steady_clock::now();
  CanFrame f;
  ASSERT_EQ(reader->receive(f, 200'000), Status::ok);  // the frame, read after the timeout
  late.join();
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(200));
  EXPECT_EQ(f.id, kSyncId);
  EXPECT_EQ(ring(*reader).wait_timeouts(), 1U);
  writer->flush_wakes();  // nobody sleeps now: the ring is a no-op
}

TEST_P(WakeGroupTest, TurningDeferralOffFlushes) {
  auto reader = open_on(0);
  auto writer = open_on(0);
  reader->set_wakeup_filter(kSyncOnly);
  writer->defer_wakes(true);
  std::thread t([&] {
    CanFrame f;
    ASSERT_EQ(reader->receive(f, 10'000'000), Status::ok);
  });
  wait_until_asleep(ring(*reader));
  ASSERT_EQ(writer->send(frame(kSyncId, 1)), Status::ok);
  writer->defer_wakes(false);
  t.join();
  EXPECT_EQ(ring(*reader).wait_timeouts(), 0U);
}

TEST_P(WakeGroupTest, WritersNotDeferringOnTheGroupWakeAGroupedReaderAtOnce) {
  auto reader = open_on(0);
  reader->set_wakeup_filter(kSyncOnly);
  auto same_group = open_on(0);              // on the group, not deferring
  auto no_group = open_on(0, false);         // no group at all
  auto deferring_no_group = open_on(0, false);
  deferring_no_group->defer_wakes(true);     // nothing to defer to: immediate
  for (CanPort* w : {same_group.get(), no_group.get(), deferring_no_group.get()}) {
    std::thread t([&] {
      CanFrame f;
      ASSERT_EQ(reader->receive(f, 10'000'000), Status::ok);
      EXPECT_EQ(f.id, kSyncId);
    });
    wait_until_asleep(ring(*reader));
    ASSERT_EQ(w->send(frame(kSyncId, 1)), Status::ok);
    t.join();
  }
  EXPECT_EQ(ring(*reader).wait_timeouts(), 0U);
}

TEST_P(WakeGroupTest, UngroupedPortsAreUnchanged) {
  auto reader = open_on(0, false);
  auto writer = open_on(0, false);
  reader->set_wakeup_filter(kSyncOnly);
  EXPECT_EQ(ring(*reader).wake_group(), nullptr);
  EXPECT_FALSE(ring(*reader).sleeps_on_group());
  writer->defer_wakes(true);
  std::thread t([&] {
    CanFrame f;
    ASSERT_EQ(reader->receive(f, 10'000'000), Status::ok);
    EXPECT_EQ(f.id, 0x100U);
    ASSERT_EQ(reader->receive(f, 10'000'000), Status::ok);
    EXPECT_EQ(f.id, kSyncId);
  });
  wait_until_asleep(ring(*reader));
  ASSERT_EQ(writer->send(frame(0x100, 1)), Status::ok);
  ASSERT_EQ(writer->send(frame(kSyncId, 2)), Status::ok);
  t.join();
  EXPECT_EQ(ring(*reader).wait_timeouts(), 0U);
}

// Lockstep-shaped: per tick the host sends every channel 3 frames and the wake frame with
// deferred wakes, flushes once, then gathers each reader's answer, whose wake frame wakes the
// host at once (the readers do not defer). A lost wake-up shows as a 10 s timeout.
void lockstep_host(std::vector<std::unique_ptr<CanPort>>& host, int ticks) {
  for (auto& h : host) {
    h->set_wakeup_filter(kDoneOnly);
    h->defer_wakes(true);
  }
  CanFrame f;
  for (int tick = 0; tick < ticks; ++tick) {
    const auto b = static_cast<std::uint8_t>(tick);
    for (auto& h : host) {
      for (std::uint32_t id : {0x200U, 0x201U, 0x202U}) ASSERT_EQ(h->send(frame(id, b)), Status::ok);
      ASSERT_EQ(h->send(frame(kSyncId, b)), Status::ok);
    }
    for (auto& h : host) h->flush_wakes();
    for (auto& h : host) {
      do {
        ASSERT_EQ(h->receive(f, 10'000'000), Status::ok) << "tick " << tick;
      } while (f.id != kDoneId);
      ASSERT_EQ(f.data[0], b);
    }
  }
}

// One reader's side: wake on the wake frame, check the burst, answer. Returns the failures.
int lockstep_reader(CanPort& p, int ticks) {
  int failures = 0;
  CanFrame f;
  for (int tick = 0; tick < ticks; ++tick) {
    int got = 0;
    do {
      if (p.receive(f, 10'000'000) != Status::ok) return failures + 1;
      ++got;
    } while (f.id != kSyncId);
    failures += got != 4 || f.data[0] != static_cast<std::uint8_t>(tick);
    (void)p.send(frame(0x012, static_cast<std::uint8_t>(tick)));
    (void)p.send(frame(kDoneId, static_cast<std::uint8_t>(tick)));
  }
  return failures + static_cast<int>(ring(p).wait_timeouts());
}

TEST_P(WakeGroupTest, NoWakeupIsLostUnderAThreadStress) {
  constexpr int kChannels = kMaxChannels, kTicks = 1500;
  std::vector<std::unique_ptr<CanPort>> host, readers;
  for (int k = 0; k < kChannels; ++k) {
    host.push_back(open_on(k));
    readers.push_back(open_on(k));
    readers.back()->set_wakeup_filter(kSyncOnly);
  }
  std::vector<int> failures(kChannels, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < kChannels; ++k) threads.emplace_back([&, k] { failures[k] = lockstep_reader(*readers[k], kTicks); });
  lockstep_host(host, kTicks);
  for (auto& t : threads) t.join();
  for (int k = 0; k < kChannels; ++k) EXPECT_EQ(failures[k], 0) << "reader " << k;
  for (auto& h : host) EXPECT_EQ(ring(*h).wait_timeouts(), 0U);
  // At most one sleep per tick and reader: the deferred burst never woke anyone early.
  for (auto& r : readers) EXPECT_LE(ring(*r).sleeps(), static_cast<std::uint64_t>(kTicks));
}

TEST_P(WakeGroupTest, NoWakeupIsLostUnderAProcessStress) {
  if (GetParam() != "ubus") GTEST_SKIP() << "processes share ubus channels only";
  constexpr int kChannels = 6, kTicks = 1500;
  std::vector<std::unique_ptr<CanPort>> host;
  for (int k = 0; k < kChannels; ++k) host.push_back(open_on(k));
  std::vector<pid_t> pids;
  for (int k = 0; k < kChannels; ++k) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      std::string error;
      auto p = open_can_port("ubus:" + channel(k) + "?wake=" + group(), error);
      if (!p) _exit(100);
      p->set_wakeup_filter(kSyncOnly);
      _exit(std::min(lockstep_reader(*p, kTicks), 99));
    }
    pids.push_back(pid);
  }
  for (int k = 0; k < kChannels; ++k)
    while (ubus_ports_opened(channel(k)) < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  lockstep_host(host, kTicks);
  for (pid_t pid : pids) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  }
  for (auto& h : host) EXPECT_EQ(ring(*h).wait_timeouts(), 0U);
}

TEST_P(WakeGroupTest, BadGroupNamesAreRefusedNamingThem) {
  const std::string s = GetParam() + ":" + channel(0);
  struct Case {
    std::string uri, says;
  };
  for (const Case& c : {Case{s + "?wake=", "missing wake group name"},
                        Case{s + "?wake=a/b", "invalid wake group name 'a/b'"},
                        Case{s + "?wake=" + std::string(65, 'x'), "invalid wake group name"},
                        Case{s + "?wake=..", "invalid wake group name '..'"},
                        Case{s + "?group=x", "unknown option 'group'"},
                        Case{s + "?", "unknown option"},
                        Case{s + "?wake=" + channel(0), "cannot be the channel itself"}}) {
    std::string error;
    EXPECT_EQ(open_can_port(c.uri, error), nullptr) << c.uri;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.uri << ": " << error;
    EXPECT_NE(error.find(c.uri.substr(0, 20)), std::string::npos) << "names the URI: " << error;
  }
  BusUri u;
  std::string error;
  ASSERT_TRUE(parse_bus_uri(s + "?wake=g1", u, error)) << error;
  EXPECT_EQ(u.name, channel(0));
  EXPECT_EQ(u.wake_group, "g1");
  EXPECT_EQ(format_bus_uri(u), s + "?wake=g1");
  ASSERT_TRUE(parse_bus_uri(s, u, error)) << error;
  EXPECT_EQ(u.wake_group, "");
  EXPECT_EQ(format_bus_uri(u), s);
}

TEST(WakeGroupUbus, AStaleGroupFileIsInitialisedAgainAndAChannelFileIsNoGroup) {
  setenv("GREENWAVE_UBUS_DIR", ::testing::TempDir().c_str(), 1);
  const std::string ch = "wgs" + std::to_string(getpid()), grp = ch + "-wake";
  {
    std::ofstream junk(ubus_path(grp), std::ios::binary);
    junk << std::string(100, 'z');
  }
  std::string error;
  auto p = open_can_port("ubus:" + ch + "?wake=" + grp, error);
  ASSERT_NE(p, nullptr) << error;
  EXPECT_NE(ring(*p).wake_group()->token(), 0U);
  // A live channel's file used as a wake group: refused, naming the file.
  auto other = open_can_port("ubus:" + ch + "x?wake=" + ch, error);
  EXPECT_EQ(other, nullptr);
  EXPECT_NE(error.find(ubus_path(ch)), std::string::npos) << error;
  p.reset();
  ubus_remove(ch);
  ubus_remove(ch + "x");
  ubus_remove(grp);
}

INSTANTIATE_TEST_SUITE_P(RingBuses, WakeGroupTest, ::testing::Values("inproc", "ubus"));

}  // namespace
}  // namespace gw::hal
