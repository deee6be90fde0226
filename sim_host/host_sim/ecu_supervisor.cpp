#include "sim_host/host_sim/ecu_supervisor.hpp"

#include <cmath>

#include <fmt/format.h>

namespace gw::sim {

EcuSupervisor::EcuSupervisor(std::size_t vehicles, bool realtime, double heartbeat_timeout_s, FrameFaults* faults,
                             const HostHooks& hooks, const hal::Clock& clock)
    : n_(vehicles),
      realtime_(realtime),
      heartbeat_timeout_s_(heartbeat_timeout_s),
      faults_(faults),
      hooks_(hooks),
      clock_(clock),
      last_seen_ns_(vehicles, 0),
      exempt_until_ns_(vehicles, 0) {}

void EcuSupervisor::start() {
  const std::uint64_t now = clock_.now_ns();
  for (auto& t : last_seen_ns_) t = now;
}

void EcuSupervisor::between_ticks(double t_s, const std::vector<EcuReport>& reports) {
  if (!faults_) return;
  restart_if_due(t_s, reports);
  stall_if_due(t_s);
}

// An ECU power cycle, between ticks (the node then sees its first SimSync as a fresh image:
// Run, mid-route).
void EcuSupervisor::restart_if_due(double t_s, const std::vector<EcuReport>& reports) {
  const int node = faults_->restart_due(t_s);
  if (node < 1 || node > static_cast<int>(n_) || !hooks_.restart_node) return;
  hooks_.restart_node(node);
  // Real time: the new image needs its start-up time; it is not "silent" meanwhile.
  const auto k = static_cast<std::size_t>(node - 1);
  if (realtime_) exempt_until_ns_[k] = clock_.now_ns() + static_cast<std::uint64_t>(kRestartGraceS * 1e9);
  restarts_.push_back({node, t_s, reports[k].mode, -1.0, -1.0, -1.0});
}

// An ECU stall: SIGSTOP when the fault seam asks for it, SIGCONT once its real time has passed.
void EcuSupervisor::stall_if_due(double t_s) {
  if (stalled_node_ == 0) {
    const int node = faults_->stall_due(t_s);
    if (node < 1 || node > static_cast<int>(n_) || !hooks_.pause_node) return;
    hooks_.pause_node(node, true);
    stalled_node_ = node;
    stall_start_ns_ = clock_.now_ns();
    stall_end_ns_ = stall_start_ns_ + static_cast<std::uint64_t>(faults_->stall_ms() * 1e6);
    StallRecord r;
    r.node = node;
    r.t_s = t_s;
    r.ms = faults_->stall_ms();
    stalls_.push_back(r);
    return;
  }
  const std::uint64_t now = clock_.now_ns();
  if (now < stall_end_ns_) return;
  hooks_.pause_node(stalled_node_, false);
  auto& r = stalls_.back();
  r.stopped_ms = static_cast<double>(now - stall_start_ns_) / 1e6;
  r.resumed_t_s = t_s;
  last_seen_ns_[static_cast<std::size_t>(stalled_node_ - 1)] = now;  // a fresh heartbeat window from here
  stalled_node_ = 0;
}

void EcuSupervisor::finish() {
  if (stalled_node_ == 0) return;
  hooks_.pause_node(stalled_node_, false);
  stalls_.back().stopped_ms = static_cast<double>(clock_.now_ns() - stall_start_ns_) / 1e6;
  stalled_node_ = 0;
}

void EcuSupervisor::on_tick_done(std::size_t k, double t_s, double period_s) {
  // The heartbeat is watched in real time only (silent()); a lockstep tick reads no clock.
  if (realtime_) last_seen_ns_[k] = clock_.now_ns();
  exempt_until_ns_[k] = 0;
  for (auto& st : stalls_)
    if (st.node == static_cast<int>(k) + 1 && st.resumed_t_s >= 0.0 && st.back_t_s < 0.0) {
      st.back_t_s = t_s;
      st.missed_ticks = std::lround((st.back_t_s - st.t_s) / period_s);
    }
}

void EcuSupervisor::on_status(std::size_t k, dbc::Mode mode, double t_s) {
  for (auto& r : restarts_) {
    if (r.node != static_cast<int>(k) + 1) continue;
    if (r.first_status_t_s < 0) r.first_status_t_s = t_s;
    const bool controlled = mode == dbc::Mode::acc || mode == dbc::Mode::cacc ||
                            mode == dbc::Mode::dp_tracking;
    if (controlled && r.controlled_t_s < 0) r.controlled_t_s = t_s;
    if (mode == dbc::Mode::dp_tracking && r.plan_t_s < 0) r.plan_t_s = t_s;
  }
}

std::vector<NodeFailure> EcuSupervisor::silent() const {
  std::vector<NodeFailure> silent;
  if (!realtime_) return silent;
  const std::uint64_t now = clock_.now_ns();
  const auto limit = static_cast<std::uint64_t>(heartbeat_timeout_s_ * 1e9);
  for (std::size_t k = 0; k < n_; ++k)
    if (static_cast<int>(k) + 1 != stalled_node_ && now >= exempt_until_ns_[k] && now - last_seen_ns_[k] > limit)
      silent.push_back({static_cast<int>(k) + 1, fmt::format("no EcuTickDone for {:.1f} s", heartbeat_timeout_s_)});
  return silent;
}

std::vector<NodeFailure> EcuSupervisor::dead() const { return hooks_.check_nodes ? hooks_.check_nodes() : std::vector<NodeFailure>{}; }

}  // namespace gw::sim
