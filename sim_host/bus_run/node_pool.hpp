// The EcuNodes of an inproc lockstep run, serviced in parallel. Each tick the host thread and
// the pool's worker threads take the nodes one at a time from a shared counter until every
// node has run once; run() returns when all have. A node reads and writes only its own
// channel (its own ring) and its own image, and the host touches neither while they run, so
// the order and the threads they run on change nothing they compute: results and traces
// are those of one thread servicing the nodes in turn (tests/bus_run/node_threads_test.py).
//
// Hand-off: between two ticks a worker spins on the tick counter for up to kNodePoolSpinNs
// before it sleeps on it (a futex), and the host spins as long for the last worker. Waking a
// sleeping thread costs a system call and a scheduler round trip, more than a tick's node
// work on a virtual machine; a spinning worker instead costs CPU time while the host does
// its own part of the tick (docs/throughput.md "Node threads").
//
// Each thread takes its share of a tick inside one hal::CpuWindow: one CPU-time read per
// thread and tick for the nodes' execution-time labels, not one per measured span.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

namespace gw::sim {

// How long a waiting side spins before it sleeps: about ten ticks of the host's own work at
// x300 real time with 20 vehicles.
inline constexpr std::uint64_t kNodePoolSpinNs = 200'000;

class NodePool {
 public:
  using Job = void (*)(void* ctx, std::size_t index);

  // workers: threads besides the caller's (0: run() calls every job on the caller's thread).
  explicit NodePool(std::size_t workers);
  ~NodePool();
  NodePool(const NodePool&) = delete;
  NodePool& operator=(const NodePool&) = delete;

  std::size_t workers() const { return threads_.size(); }
  // job(ctx, i) once for every i in [0, n), on the calling thread and the workers; returns
  // when every call has returned. Calls of one run() may run at the same time.
  void run(std::size_t n, Job job, void* ctx);
  // job(ctx, w) once on each worker w, e.g. to arm a per-thread counter; returns when done.
  void on_each_worker(Job job, void* ctx);

 private:
  void worker_loop(std::size_t w);
  // Publishes the job set up by run() / on_each_worker() and waits for every worker.
  void start();
  void take_nodes();
  void wait_workers();

  std::vector<std::thread> threads_;
  // The job of the current round (written by the caller before it bumps epoch_).
  Job job_ = nullptr;
  void* ctx_ = nullptr;
  std::size_t n_ = 0;
  bool per_worker_ = false;
  bool stop_ = false;
  std::atomic<std::size_t> next_{0};      // next node index to take
  std::atomic<std::uint32_t> epoch_{0};   // rounds started; workers sleep on it
  std::atomic<std::uint32_t> sleepers_{0};
  std::atomic<std::uint32_t> pending_{0};  // workers not done with this round
  std::atomic<std::uint32_t> done_{0};     // rounds finished by the last worker; the caller sleeps on it
  std::atomic<std::uint32_t> caller_sleeping_{0};
};

}  // namespace gw::sim
