#include "sim_host/bus_run/run_phase_meter.hpp"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace gw::sim {

namespace {

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double tv_s(const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; }

nlohmann::json cost_json(const ProcessCost& a, const ProcessCost& b, long ticks, std::size_t processes) {
  const double cpu = (b.user_s - a.user_s) + (b.sys_s - a.sys_s);
  const double vol = static_cast<double>(b.voluntary - a.voluntary);
  const double inv = static_cast<double>(b.involuntary - a.involuntary);
  const double t = ticks > 0 ? static_cast<double>(ticks) : 1.0;
  return {{"processes", processes},
          {"user_s", b.user_s - a.user_s},
          {"sys_s", b.sys_s - a.sys_s},
          {"cpu_s", cpu},
          {"cpu_us_per_tick", cpu * 1e6 / t},
          {"voluntary_ctxt_switches", b.voluntary - a.voluntary},
          {"involuntary_ctxt_switches", b.involuntary - a.involuntary},
          {"voluntary_per_tick", vol / t},
          {"involuntary_per_tick", inv / t}};
}

ProcessCost sum(const std::vector<ProcessCost>& v) {
  ProcessCost s;
  s.known = true;
  for (const auto& c : v) {
    s.user_s += c.user_s;
    s.sys_s += c.sys_s;
    s.voluntary += c.voluntary;
    s.involuntary += c.involuntary;
    s.known = s.known && c.known;
  }
  return s;
}

}  // namespace

ProcessCost self_cost() {
  rusage ru{};
  ProcessCost c;
  if (getrusage(RUSAGE_SELF, &ru) != 0) return c;
  c.user_s = tv_s(ru.ru_utime);
  c.sys_s = tv_s(ru.ru_stime);
  c.voluntary = static_cast<std::uint64_t>(ru.ru_nvcsw);
  c.involuntary = static_cast<std::uint64_t>(ru.ru_nivcsw);
  c.known = true;
  return c;
}

ProcessCost process_cost(pid_t pid) {
  ProcessCost c;
  char path[64];
  std::snprintf(path, sizeof path, "/proc/%d/stat", static_cast<int>(pid));
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) return c;
  char buf[1024];
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  // proc(5): fields after the ")" that closes comm; utime and stime are fields 14 and 15.
  const char* p = std::strrchr(buf, ')');
  if (p == nullptr) return c;
  unsigned long utime = 0, stime = 0;
  if (std::sscanf(p + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &utime, &stime) != 2) return c;
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  c.user_s = static_cast<double>(utime) / hz;
  c.sys_s = static_cast<double>(stime) / hz;
  std::snprintf(path, sizeof path, "/proc/%d/status", static_cast<int>(pid));
  f = std::fopen(path, "r");
  if (f == nullptr) return c;
  char line[256];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    unsigned long long v = 0;
    if (std::sscanf(line, "voluntary_ctxt_switches: %llu", &v) == 1) c.voluntary = v;
    if (std::sscanf(line, "nonvoluntary_ctxt_switches: %llu", &v) == 1) c.involuntary = v;
  }
  std::fclose(f);
  c.known = true;
  return c;
}

RunPhaseMeter::RunPhaseMeter(HeapProbe* probe, std::vector<pid_t> ecu_pids)
    : probe_(probe), pids_(std::move(ecu_pids)), ecu0_(pids_.size()), ecu1_(pids_.size()) {}

void RunPhaseMeter::begin() {
  begun_ = true;
  for (std::size_t i = 0; i < pids_.size(); ++i) ecu0_[i] = process_cost(pids_[i]);
  host0_ = self_cost();
  wall0_ = mono_s();
  if (probe_ != nullptr) {
    allocs0_ = probe_->allocations();
    bytes0_ = probe_->bytes();
    probe_->arm();
  }
}

void RunPhaseMeter::end() {
  if (!begun_ || ended_) return;
  ended_ = true;
  if (probe_ != nullptr) {
    probe_->disarm();
    allocs_ = probe_->allocations() - allocs0_;
    bytes_ = probe_->bytes() - bytes0_;
    first_ = probe_->first_allocation();
  }
  wall1_ = mono_s();
  host1_ = self_cost();
  for (std::size_t i = 0; i < pids_.size(); ++i) ecu1_[i] = process_cost(pids_[i]);
}

nlohmann::json RunPhaseMeter::report(long run_ticks) const {
  if (!begun_ || !ended_) return nullptr;
  nlohmann::json j;
  j["ticks"] = run_ticks;
  j["wall_s"] = wall1_ - wall0_;
  j["host"] = cost_json(host0_, host1_, run_ticks, 1);
  const ProcessCost e0 = sum(ecu0_), e1 = sum(ecu1_);
  j["ecus"] = pids_.empty() ? nlohmann::json() : cost_json(e0, e1, run_ticks, pids_.size());
  if (!pids_.empty() && !(e0.known && e1.known)) j["ecus"]["incomplete"] = true;
  if (probe_ != nullptr) {
    j["host_allocations"] = allocs_;
    j["host_allocated_bytes"] = bytes_;
    j["host_first_allocation"] = first_;
  } else {
    j["host_allocations"] = nullptr;
  }
  return j;
}

}  // namespace gw::sim
