// Many processes opening the same fresh ubus channel at once, round after round: exactly one
// of them initialises the ring, every one of them joins that ring (the node-uid counter
// counts them all), and each sees the frame of every other. In one test the opener that
// initialises is held between the ring's initialisation and its lock's change from exclusive
// to shared (ubus_test_hook.hpp) while the others arrive: an implementation that leaves the
// file unlocked there, even briefly (flock(2) documents such a gap in its conversions), lets
// an arriving opener believe it is alone and initialise the ring a second time.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include "hal/ringbus/ring_layout.hpp"
#include "hal/ringbus/ubus.hpp"
#include "hal/ringbus/ubus_test_hook.hpp"

namespace gw::hal {
namespace {

constexpr int kOpeners = 8;

// Shared between the test and its forked openers (an anonymous MAP_SHARED page).
struct Shared {
  std::atomic<int> inits;   // ring initialisations seen by the hook, this round
  std::atomic<int> joined;  // openers whose port is open, this round
  std::atomic<int> done;    // openers that have seen every other frame, this round
};
static_assert(std::atomic<int>::is_always_lock_free);

Shared* g_shared = nullptr;
unsigned g_hold_us = 0;

void count_and_hold() {
  g_shared->inits.fetch_add(1);
  if (g_hold_us > 0) usleep(g_hold_us);
}

// Waits (polling, 10 s at most) until `counter` reaches `target`; false on timeout.
bool wait_for(const std::atomic<int>& counter, int target) {
  for (int i = 0; i < 100'000; ++i) {
    if (counter.load() >= target) return true;
    usleep(100);
  }
  return false;
}

// One opener: waits for the start (EOF on `start_fd`) and then `me` × `stagger_us`, opens,
// waits until all have, sends
// one frame, then must receive the frame of every other opener of this round. Exit codes:
// 0 fine, 2 open failed, 3 barrier timeout, 4 send failed, 5 a frame missing, 6 a frame
// that is nobody's of this round.
[[noreturn]] void opener(const std::string& channel, int me, int round, int start_fd, unsigned stagger_us) {
  char c;
  while (read(start_fd, &c, 1) > 0) {
  }
  if (stagger_us > 0) usleep(static_cast<unsigned>(me) * stagger_us);
  std::string error;
  auto port = open_ubus_port(channel, error);
  if (!port) _exit(2);
  g_shared->joined.fetch_add(1);
  if (!wait_for(g_shared->joined, kOpeners)) _exit(3);
  CanFrame f;
  f.id = 0x100U + static_cast<std::uint32_t>(me);
  f.len = 2;
  f.data[0] = static_cast<std::uint8_t>(round);
  f.data[1] = static_cast<std::uint8_t>(me);
  if (port->send(f) != Status::ok) _exit(4);
  std::vector<bool> seen(kOpeners, false);
  seen[static_cast<std::size_t>(me)] = true;
  for (int got = 1; got < kOpeners;) {
    CanFrame r;
    if (port->receive(r, 5'000'000) != Status::ok) _exit(5);
    const std::uint32_t k = r.id - 0x100U;
    if (r.id < 0x100U || k >= static_cast<std::uint32_t>(kOpeners) || r.data[0] != static_cast<std::uint8_t>(round) ||
        seen[k])
      _exit(6);
    seen[k] = true;
    ++got;
  }
  g_shared->done.fetch_add(1);
  // Stay on the channel until every opener has its frames (a channel nobody holds may be
  // initialised again by design: that is the stale-file case, not this test's).
  if (!wait_for(g_shared->done, kOpeners)) _exit(3);
  _exit(0);
}

class UbusOpenRace : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("GREENWAVE_UBUS_DIR", ::testing::TempDir().c_str(), 1);
    void* p = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    ASSERT_NE(p, MAP_FAILED);
    g_shared = new (p) Shared{};
  }
  void TearDown() override {
    ubus_test::set_before_downgrade_hook(nullptr);
    munmap(g_shared, sizeof(Shared));
    g_shared = nullptr;
  }

  // `rounds` rounds of kOpeners processes on a fresh channel each, opener k starting
  // k × `stagger_us` after the others' start; the hook holds the initialiser `hold_us` before
  // its lock turns shared. Returns the rounds that went wrong.
  static int run_rounds(int rounds, unsigned hold_us, unsigned stagger_us) {
    g_hold_us = hold_us;
    ubus_test::set_before_downgrade_hook(count_and_hold);
    int bad_rounds = 0;
    for (int round = 0; round < rounds; ++round) {
      const std::string channel =
          "race" + std::to_string(getpid()) + "-" + std::to_string(hold_us) + "-" + std::to_string(round);
      ubus_remove(channel);
      g_shared->inits = 0;
      g_shared->joined = 0;
      g_shared->done = 0;
      int start[2];
      if (pipe(start) != 0) {
        ADD_FAILURE() << "pipe";
        return rounds;
      }
      std::vector<pid_t> pids;
      for (int me = 0; me < kOpeners; ++me) {
        const pid_t pid = fork();
        if (pid == 0) {
          close(start[1]);
          opener(channel, me, round, start[0], stagger_us);
        }
        pids.push_back(pid);
      }
      close(start[0]);
      close(start[1]);  // all go
      std::uint64_t uids = 0;
      if (wait_for(g_shared->joined, kOpeners)) {
        std::ifstream in(ubus_path(channel), std::ios::binary);
        ring::RingHeader h;
        in.read(reinterpret_cast<char*>(&h), sizeof h);
        uids = h.next_node_uid.load();
      }
      std::vector<int> codes;
      for (pid_t pid : pids) {
        int status = 0;
        waitpid(pid, &status, 0);
        codes.push_back(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status));
      }
      const int inits = g_shared->inits.load();
      bool ok = inits == 1 && uids == kOpeners + 1U;
      std::string why;
      for (std::size_t i = 0; i < codes.size(); ++i) {
        if (codes[i] != 0) ok = false;
        why += ' ';
        why += std::to_string(codes[i]);
      }
      if (!ok) {
        ++bad_rounds;
        ADD_FAILURE() << "round " << round << ": the ring was initialised " << inits << " times (expected 1), "
                      << uids - 1 << " ports counted by its header (expected " << kOpeners
                      << "), opener exit codes" << why
                      << " (0 fine, 2 open failed, 3 barrier timeout, 5 a frame missing, 6 a foreign frame)";
      }
      ubus_remove(channel);
    }
    return bad_rounds;
  }
};

// The initialiser held 30 ms between initialising and sharing while the other seven arrive,
// one every 4 ms: not one of them may take the channel for a fresh one.
TEST_F(UbusOpenRace, OpenersArrivingWhileTheInitialiserIsHeldJoinIt) { EXPECT_EQ(run_rounds(10, 30'000, 4'000), 0); }

// No hold: the natural race, eight openers released at once, many rounds.
TEST_F(UbusOpenRace, SimultaneousOpenersInitialiseOnce) { EXPECT_EQ(run_rounds(20, 0, 0), 0); }

}  // namespace
}  // namespace gw::hal
