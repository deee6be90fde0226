#include "sim_host/host_sim/ecu_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

extern char** environ;

namespace gw::sim {

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exited with status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("ended (wait status {:#x})", status);
}

std::string default_ecu_binary() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const auto dir = self.parent_path();
  for (const auto& c : {dir / "greenwave-ecu", dir.parent_path() / "ecu_main" / "greenwave-ecu"})
    if (::access(c.c_str(), X_OK) == 0) return c.string();
  return {};
}

EcuProcesses::~EcuProcesses() { reap_all(0.0); }

bool EcuProcesses::spawn(int node, const std::string& binary, const std::vector<std::string>& args,
                         const std::string& log_path, std::string& error) {
  std::vector<std::string> all{binary};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  }
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    error = fmt::format("cannot start ECU node {} ({}): {}", node, binary, std::strerror(rc));
    return false;
  }
  procs_.push_back({node, pid, false, 0});
  return true;
}

std::vector<NodeFailure> EcuProcesses::poll_exited() {
  std::vector<NodeFailure> out;
  for (auto& p : procs_) {
    if (p.exited) continue;
    int st = 0;
    if (::waitpid(p.pid, &st, WNOHANG) == p.pid) {
      p.exited = true;
      p.status = st;
      out.push_back({p.node, fmt::format("(pid {}) {}", p.pid, describe_wait_status(st))});
    }
  }
  return out;
}

void EcuProcesses::reap_all(double grace_s) {
  auto running = [&] {
    poll_exited();
    for (const auto& p : procs_)
      if (!p.exited) return true;
    return false;
  };
  auto wait_for = [&](double s) {
    const timespec step{0, 10'000'000};
    for (double t = 0.0; t < s && running(); t += 0.01) nanosleep(&step, nullptr);
  };
  wait_for(grace_s);
  for (int sig : {SIGTERM, SIGKILL}) {
    if (!running()) break;
    for (const auto& p : procs_)
      if (!p.exited) ::kill(p.pid, sig);
    wait_for(sig == SIGTERM ? 1.0 : 5.0);
  }
}

bool EcuProcesses::respawn(int node, const std::string& binary, const std::vector<std::string>& args,
                           const std::string& log_path, std::string& error) {
  for (auto it = procs_.begin(); it != procs_.end(); ++it) {
    if (it->node != node || it->exited) continue;
    ::kill(it->pid, SIGKILL);
    int st = 0;
    while (::waitpid(it->pid, &st, 0) < 0 && errno == EINTR) {
    }
    procs_.erase(it);
    break;
  }
  return spawn(node, binary, args, log_path, error);
}

bool EcuProcesses::pause(int node, bool stop) {
  for (const auto& p : procs_)
    if (p.node == node && !p.exited) return ::kill(p.pid, stop ? SIGSTOP : SIGCONT) == 0;
  return false;
}

pid_t EcuProcesses::pid_of(int node) const {
  for (const auto& p : procs_)
    if (p.node == node) return p.pid;
  return -1;
}

}  // namespace gw::sim
