// What the run phase of a bus run (release to the last tick) costs, measured around it: the
// host process's CPU time and context switches (getrusage(RUSAGE_SELF), every host thread),
// each spawned ECU process's CPU time and context switches (/proc/PID/stat utime/stime,
// /proc/PID/status voluntary_ctxt_switches / nonvoluntary_ctxt_switches; proc(5)), and, when
// the program links an allocation counter (sim_host/heap_guard), the host thread's heap
// allocations. Written into bus_report.json as "run_phase", per run and per tick.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gw::sim {

// The allocation counter of the program (greenwave links sim_host/heap_guard and passes one);
// the meter arms it on the host thread for the run phase.
class HeapProbe {
 public:
  virtual ~HeapProbe() = default;
  virtual void arm() = 0;
  virtual void disarm() = 0;
  virtual std::uint64_t allocations() const = 0;
  virtual std::uint64_t bytes() const = 0;
  virtual std::string first_allocation() const = 0;
};

struct ProcessCost {
  double user_s = 0.0, sys_s = 0.0;
  std::uint64_t voluntary = 0, involuntary = 0;  // context switches
  bool known = false;
};

// The cost of this process (all threads) so far.
ProcessCost self_cost();
// The cost of process `pid` so far, from /proc (known = false if it is gone).
ProcessCost process_cost(pid_t pid);

class RunPhaseMeter {
 public:
  // probe: null = allocations are not counted. ecu_pids: the spawned ECU processes (none for
  // the in-process transport, whose nodes run on the host thread).
  RunPhaseMeter(HeapProbe* probe, std::vector<pid_t> ecu_pids);
  // Called on the host thread at the release and after the last run tick.
  void begin();
  void end();
  // {"ticks", "host": {...}, "ecus": {...}, "host_allocations", ...}; null if never begun.
  nlohmann::json report(long run_ticks) const;

 private:
  HeapProbe* probe_;
  std::vector<pid_t> pids_;
  bool begun_ = false, ended_ = false;
  std::uint64_t allocs0_ = 0, bytes0_ = 0, allocs_ = 0, bytes_ = 0;
  std::string first_;
  ProcessCost host0_, host1_;
  std::vector<ProcessCost> ecu0_, ecu1_;
  double wall0_ = 0.0, wall1_ = 0.0;
};

}  // namespace gw::sim
