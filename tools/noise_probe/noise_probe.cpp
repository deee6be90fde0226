// greenwave-noise-probe: how much time does this machine take from a running thread without
// the thread being able to tell? One thread per CPU, pinned, reads CLOCK_MONOTONIC_RAW in a
// tight loop for SECONDS (the hwlatdetect / sysjitter method). Every step between two reads
// longer than --threshold-us is a gap: the thread did not run its code for that long. Each
// gap gets the label the ECU's task profiler gives a release (Scheduler::end): "labelled"
// (preempted) if the thread's CPU time (CLOCK_THREAD_CPUTIME_ID) fell behind the host clock
// by more than kStolenTimeThresholdNs, as it does while the thread is switched out. A gap
// without the label is time the guest kernel charges to the thread although its code did not
// run: interrupts, and the hypervisor holding the vCPU (a VM that reports no steal time). A task release that overlaps such a gap is measured
// that much longer and is not labelled preempted: the probe's figure is the floor under the
// profile's "max, not preempted" on the same machine. Prints figures, asserts nothing.
//   greenwave-noise-probe [--seconds S] [--threshold-us T]
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "firmware/scheduler/scheduler.hpp"

namespace {

std::uint64_t read_ns(clockid_t c) {
  timespec ts{};
  clock_gettime(c, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

// Gap lengths are counted in these bins (µs, lower edges).
constexpr std::array<std::uint64_t, 6> kBinsUs = {10, 20, 50, 100, 1000, 10000};

struct CpuResult {
  int cpu = 0;
  bool pinned = false;
  std::uint64_t loops = 0;
  std::uint64_t gaps = 0;
  std::array<std::uint64_t, kBinsUs.size()> unlabelled{};
  std::array<std::uint64_t, kBinsUs.size()> labelled{};
  std::uint64_t unlabelled_max_ns = 0;
  std::uint64_t labelled_max_ns = 0;
  std::uint64_t unlabelled_total_ns = 0;
};

void bin(std::array<std::uint64_t, kBinsUs.size()>& b, std::uint64_t gap_ns) {
  for (std::size_t i = kBinsUs.size(); i-- > 0;)
    if (gap_ns >= kBinsUs[i] * 1000) {
      ++b[i];
      return;
    }
}

void probe(CpuResult& r, double seconds, std::uint64_t threshold_ns) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(r.cpu, &set);
  r.pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
  const std::uint64_t end = read_ns(CLOCK_MONOTONIC_RAW) + static_cast<std::uint64_t>(seconds * 1e9);
  std::uint64_t last_cpu = read_ns(CLOCK_THREAD_CPUTIME_ID);
  std::uint64_t last_wall = read_ns(CLOCK_MONOTONIC_RAW);
  std::uint64_t prev = last_wall;
  while (prev < end) {
    const std::uint64_t now = read_ns(CLOCK_MONOTONIC_RAW);
    ++r.loops;
    const std::uint64_t gap = now - prev;
    if (gap > threshold_ns) {
      ++r.gaps;
      const std::uint64_t cpu = read_ns(CLOCK_THREAD_CPUTIME_ID);
      const std::uint64_t wall = read_ns(CLOCK_MONOTONIC_RAW);
      // Since the previous check the thread only spun: wall time it did not get as CPU time
      // was taken from it where the kernel could see it.
      const std::uint64_t off_cpu = (wall - last_wall) > (cpu - last_cpu) ? (wall - last_wall) - (cpu - last_cpu) : 0;
      const bool labelled = off_cpu > gw::fw::kStolenTimeThresholdNs;
      if (labelled) {
        bin(r.labelled, gap);
        r.labelled_max_ns = std::max(r.labelled_max_ns, gap);
      } else {
        bin(r.unlabelled, gap);
        r.unlabelled_max_ns = std::max(r.unlabelled_max_ns, gap);
        r.unlabelled_total_ns += gap;
      }
      last_cpu = cpu;
      last_wall = wall;
      prev = read_ns(CLOCK_MONOTONIC_RAW);
      continue;
    }
    prev = now;
  }
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "greenwave-noise-probe: %s\nusage: greenwave-noise-probe [--seconds S] [--threshold-us T]\n", why);
  std::exit(2);
}

double number_arg(int argc, char** argv, int& i, const char* name) {
  if (i + 1 >= argc) usage((std::string(name) + " needs a value").c_str());
  char* endp = nullptr;
  const double v = std::strtod(argv[++i], &endp);
  if (endp == argv[i] || *endp != '\0' || !(v > 0.0)) usage((std::string(name) + ": expected a number > 0").c_str());
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 20.0;
  double threshold_us = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds") {
      seconds = number_arg(argc, argv, i, "--seconds");
    } else if (a == "--threshold-us") {
      threshold_us = number_arg(argc, argv, i, "--threshold-us");
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  const unsigned cpus = std::max(1U, std::thread::hardware_concurrency());
  std::vector<CpuResult> results(cpus);
  std::vector<std::thread> threads;
  for (unsigned c = 0; c < cpus; ++c) {
    results[c].cpu = static_cast<int>(c);
    threads.emplace_back(probe, std::ref(results[c]), seconds, static_cast<std::uint64_t>(threshold_us * 1000.0));
  }
  for (auto& t : threads) t.join();
  double load[3] = {0, 0, 0};
  (void)getloadavg(load, 3);
  std::printf("noise probe: %.0f s per CPU, %u CPU(s), gaps > %.0f us between two clock reads (load at the end %.2f)\n",
              seconds, cpus, threshold_us, load[0]);
  std::printf("unlabelled = the thread's CPU time kept up with the clock: invisible to the task profiler's preemption label\n");
  std::printf("%4s %7s %9s |", "cpu", "pinned", "gaps");
  for (std::uint64_t b : kBinsUs) std::printf(" %8s", (">=" + std::to_string(b) + "us").c_str());
  std::printf(" | %12s %14s %14s\n", "max [us]", "per minute", "time lost [%]");
  for (const CpuResult& r : results) {
    for (int kind = 0; kind < 2; ++kind) {
      const auto& b = kind == 0 ? r.unlabelled : r.labelled;
      std::uint64_t n = 0;
      for (std::uint64_t x : b) n += x;
      std::printf("%4d %7s %9s |", r.cpu, r.pinned ? "yes" : "no", kind == 0 ? "unlabel." : "labelled");
      for (std::uint64_t x : b) std::printf(" %8llu", static_cast<unsigned long long>(x));
      const std::uint64_t mx = kind == 0 ? r.unlabelled_max_ns : r.labelled_max_ns;
      std::printf(" | %12.1f %14.1f", static_cast<double>(mx) / 1e3, static_cast<double>(n) * 60.0 / seconds);
      if (kind == 0) {
        std::printf(" %14.4f\n", 100.0 * static_cast<double>(r.unlabelled_total_ns) / (seconds * 1e9));
      } else {
        std::printf(" %14s\n", "");
      }
    }
  }
  return 0;
}
