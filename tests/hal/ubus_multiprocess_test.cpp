// Several real processes on one ubus channel: broadcast to every other node, per-sender
// order, no loss, and a node dying does not disturb the others.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/ringbus/ubus.hpp"

extern char** environ;

namespace gw::hal {
namespace {

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class UbusMultiProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("GREENWAVE_UBUS_DIR", ::testing::TempDir().c_str(), 1);
    channel_ = "mp" + std::to_string(getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  }
  void TearDown() override { ubus_remove(channel_); }

  // Starts the nodes, waits until every one has joined (its hello reached us), says go.
  // Nodes numbered >= `nodes` are flooders (see ubus_node_helper.cpp).
  std::vector<pid_t> start(CanPort& parent, int nodes, int count, int dying_node, int flooders = 0) {
    std::vector<pid_t> pids;
    for (int n = 0; n < nodes + flooders; ++n) {
      std::vector<std::string> args{GW_UBUS_HELPER, channel_, std::to_string(n), std::to_string(nodes),
                                    std::to_string(count)};
      if (n == dying_node) args.push_back("--die-after-go");
      pids.push_back(spawn(args));
      EXPECT_GT(pids.back(), 0);
    }
    int joined = 0;
    CanFrame f;
    while (joined < nodes + flooders && parent.receive(f, 10'000'000) == Status::ok) {
      if (f.id == 0x7F0) ++joined;
    }
    EXPECT_EQ(joined, nodes + flooders);
    CanFrame go;
    go.id = 0x7FF;
    EXPECT_EQ(parent.send(go), Status::ok);
    return pids;
  }
  // The parent is a node too: it must see every node's frames in per-sender order, and it
  // acknowledges its progress every 100 frames (the nodes' flow-control window).
  static void collect(CanPort& parent, int nodes, int count) {
    std::vector<std::uint32_t> next(static_cast<std::size_t>(nodes), 0);
    int total = 0;
    CanFrame f;
    while (total < nodes * count && parent.receive(f, 10'000'000) == Status::ok) {
      if (f.id < 0x100 || f.id >= 0x100U + static_cast<std::uint32_t>(nodes)) continue;
      std::uint32_t seq = 0;
      std::memcpy(&seq, f.data, 4);
      ASSERT_EQ(seq, next[f.id - 0x100]) << "sender " << f.id - 0x100;
      ++next[f.id - 0x100];
      ++total;
      if (total % 100 == 0) {
        CanFrame ack;
        ack.id = 0x7E0;
        ack.len = 4;
        std::memcpy(ack.data, &total, 4);
        ASSERT_EQ(parent.send(ack), Status::ok);
      }
    }
    EXPECT_EQ(total, nodes * count);
    EXPECT_EQ(parent.error_state().rx_overruns, 0U);
  }
  std::string channel_;
};

TEST_F(UbusMultiProcess, FiveProcessesSeeEveryOtherFrameInOrder) {
  std::string error;
  auto parent = open_ubus_port(channel_, error);
  ASSERT_NE(parent, nullptr) << error;
  constexpr int kNodes = 5;
  constexpr int kCount = 3000;  // 5 × 3000 = 15000 frames, more than the 4096-slot ring
  const auto pids = start(*parent, kNodes, kCount, -1);
  collect(*parent, kNodes, kCount);
  for (pid_t p : pids) EXPECT_EQ(wait_exit(p), 0) << "node pid " << p;
}

TEST_F(UbusMultiProcess, DeadNodeDoesNotBlockTheOthers) {
  std::string error;
  auto parent = open_ubus_port(channel_, error);
  ASSERT_NE(parent, nullptr) << error;
  // Three exchanging nodes plus a flooder that is SIGKILLed mid-run (possibly inside the
  // publish critical section: the robust mutex recovers). The three must still get all.
  constexpr int kNodes = 3;
  constexpr int kCount = 5000;
  auto pids = start(*parent, kNodes, kCount, -1, 1);
  const pid_t flooder = pids.back();
  pids.pop_back();
  usleep(20'000);
  kill(flooder, SIGKILL);
  EXPECT_EQ(wait_exit(flooder), 128 + SIGKILL);
  collect(*parent, kNodes, kCount);
  for (pid_t p : pids) EXPECT_EQ(wait_exit(p), 0) << "node pid " << p;
  // The channel still works after the kill.
  auto late = open_ubus_port(channel_, error);
  ASSERT_NE(late, nullptr) << error;
  CanFrame ping;
  ping.id = 0x42;
  ASSERT_EQ(parent->send(ping), Status::ok);
  CanFrame f;
  ASSERT_EQ(late->receive(f, 1'000'000), Status::ok);
  EXPECT_EQ(f.id, 0x42U);
}

}  // namespace
}  // namespace gw::hal
