// The pool that services an inproc run's nodes in parallel: every index exactly once per
// round, rounds that follow each other at once (the workers spin) or after a pause (the
// workers sleep and are woken), a job on each worker, and a pool without workers.
#include <time.h>

#include <atomic>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "sim_host/bus_run/node_pool.hpp"

namespace gw::sim {
namespace {

struct Counts {
  std::vector<std::atomic<int>> calls;
  explicit Counts(std::size_t n) : calls(n) {}
  static void bump(void* self, std::size_t i) { static_cast<Counts*>(self)->calls[i].fetch_add(1); }
};

void pause_ms(long ms) {
  const timespec ts{0, ms * 1'000'000};
  nanosleep(&ts, nullptr);
}

TEST(NodePool, EveryIndexRunsExactlyOncePerRound) {
  for (std::size_t workers : {0U, 1U, 3U}) {
    NodePool pool(workers);
    EXPECT_EQ(pool.workers(), workers);
    Counts c(20);
    for (int round = 1; round <= 3000; ++round) {
      pool.run(c.calls.size(), &Counts::bump, &c);
      // run() returned: every call of the round has returned too.
      for (std::size_t i = 0; i < c.calls.size(); ++i) ASSERT_EQ(c.calls[i].load(), round) << workers << " " << i;
    }
  }
}

TEST(NodePool, SleepingWorkersAreWokenForTheNextRound) {
  NodePool pool(2);
  Counts c(7);
  for (int round = 1; round <= 5; ++round) {
    pause_ms(5);  // longer than the spin: the workers are asleep when the round starts
    pool.run(c.calls.size(), &Counts::bump, &c);
    for (std::size_t i = 0; i < c.calls.size(); ++i) ASSERT_EQ(c.calls[i].load(), round) << i;
  }
}

TEST(NodePool, TheCallerWaitsForTheSlowestWorker) {
  NodePool pool(2);
  std::atomic<int> finished{0};
  auto slow = [](void* f, std::size_t) {
    pause_ms(3);  // longer than the caller's spin: it must sleep and be woken
    static_cast<std::atomic<int>*>(f)->fetch_add(1);
  };
  for (int round = 1; round <= 4; ++round) {
    pool.run(6, slow, &finished);
    EXPECT_EQ(finished.load(), 6 * round);
  }
}

TEST(NodePool, OnEachWorkerRunsOnceOnEveryWorkerThread) {
  NodePool pool(3);
  Counts c(3);
  pool.on_each_worker(&Counts::bump, &c);
  pool.on_each_worker(&Counts::bump, &c);
  for (std::size_t w = 0; w < 3; ++w) EXPECT_EQ(c.calls[w].load(), 2) << w;
  Counts r(4);
  pool.run(4, &Counts::bump, &r);  // rounds and per-worker jobs mix
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(r.calls[i].load(), 1) << i;
}

}  // namespace
}  // namespace gw::sim
