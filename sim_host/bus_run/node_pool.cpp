#include "sim_host/bus_run/node_pool.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <climits>

#include "hal/posix/posix_clock.hpp"

namespace gw::sim {
namespace {

void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t seen) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, seen, nullptr, nullptr, 0);
}

void futex_wake_all(std::atomic<std::uint32_t>& word) {
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins until `done()` or kNodePoolSpinNs have passed; true if done() became true.
template <typename Done>
bool spin_until(Done done) {
  const std::uint64_t until = hal::monotonic_raw_now_ns() + kNodePoolSpinNs;
  for (unsigned i = 0;; ++i) {
    if (done()) return true;
    cpu_relax();
    if ((i & 63U) == 63U && hal::monotonic_raw_now_ns() >= until) return done();
  }
}

}  // namespace

NodePool::NodePool(std::size_t workers) {
  threads_.reserve(workers);
  for (std::size_t w = 0; w < workers; ++w) threads_.emplace_back([this, w] { worker_loop(w); });
}

NodePool::~NodePool() {
  stop_ = true;
  start();
  for (auto& t : threads_) t.join();
}

void NodePool::run(std::size_t n, Job job, void* ctx) {
  job_ = job;
  ctx_ = ctx;
  n_ = n;
  per_worker_ = false;
  next_.store(0, std::memory_order_relaxed);
  start();
  take_nodes();
  wait_workers();
}

void NodePool::on_each_worker(Job job, void* ctx) {
  job_ = job;
  ctx_ = ctx;
  per_worker_ = true;
  start();
  wait_workers();
}

// The round's fields are written before epoch_ is bumped (seq_cst, so also a release): a
// worker that sees the new epoch sees them. Sleep protocol with the workers: a worker counts
// itself in sleepers_ before it re-reads epoch_ and sleeps on it; the caller bumps epoch_
// before it reads sleepers_. Either the caller sees the sleeper and wakes it, or the worker
// sees the new epoch (and FUTEX_WAIT, which compares the word, returns at once).
void NodePool::start() {
  if (threads_.empty()) return;
  pending_.store(static_cast<std::uint32_t>(threads_.size()), std::memory_order_relaxed);
  epoch_.fetch_add(1, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) != 0) futex_wake_all(epoch_);
}

void NodePool::take_nodes() {
  const hal::CpuWindow window;
  for (std::size_t i = next_.fetch_add(1, std::memory_order_relaxed); i < n_;
       i = next_.fetch_add(1, std::memory_order_relaxed))
    job_(ctx_, i);
}

// The same protocol the other way: the last worker bumps done_ before it reads
// caller_sleeping_; the caller sets caller_sleeping_ before it reads pending_.
void NodePool::wait_workers() {
  if (threads_.empty()) return;
  auto all_done = [this] { return pending_.load(std::memory_order_acquire) == 0; };
  if (spin_until(all_done)) return;
  caller_sleeping_.store(1, std::memory_order_seq_cst);
  for (;;) {
    const std::uint32_t seen = done_.load(std::memory_order_seq_cst);
    if (pending_.load(std::memory_order_seq_cst) == 0) break;
    futex_wait(done_, seen);
  }
  caller_sleeping_.store(0, std::memory_order_relaxed);
}

void NodePool::worker_loop(std::size_t w) {
  std::uint32_t seen = 0;
  for (;;) {
    if (!spin_until([&] { return epoch_.load(std::memory_order_acquire) != seen; })) {
      for (;;) {
        sleepers_.fetch_add(1, std::memory_order_seq_cst);
        if (epoch_.load(std::memory_order_seq_cst) != seen) {
          sleepers_.fetch_sub(1, std::memory_order_relaxed);
          break;
        }
        futex_wait(epoch_, seen);
        sleepers_.fetch_sub(1, std::memory_order_relaxed);
      }
    }
    seen = epoch_.load(std::memory_order_acquire);
    if (stop_) return;
    if (per_worker_) {
      job_(ctx_, w);
    } else {
      take_nodes();
    }
    if (pending_.fetch_sub(1, std::memory_order_seq_cst) == 1) {
      done_.fetch_add(1, std::memory_order_seq_cst);
      if (caller_sleeping_.load(std::memory_order_seq_cst) != 0) futex_wake_all(done_);
    }
  }
}

}  // namespace gw::sim
