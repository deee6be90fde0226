// The ECU processes of a bus run: spawned with posix_spawn (one per vehicle), watched with
// waitpid(WNOHANG) so a crashed ECU is named by node id at once, and reaped at the end
// (a grace period after SimSync Stop, then SIGTERM, then SIGKILL).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

struct EcuProcess {
  int node = 0;
  pid_t pid = -1;
  bool exited = false;
  int status = 0;  // waitpid status once exited
};

class EcuProcesses {
 public:
  EcuProcesses() = default;
  ~EcuProcesses();  // kills and reaps whatever is still running
  EcuProcesses(const EcuProcesses&) = delete;
  EcuProcesses& operator=(const EcuProcesses&) = delete;

  // Starts `binary args...` for `node`; stdout and stderr go to log_path ("" = inherited).
  // Returns false with `error` set when posix_spawn fails.
  bool spawn(int node, const std::string& binary, const std::vector<std::string>& args, const std::string& log_path,
             std::string& error);
  // SIGKILL of node's process, reaped here (poll_exited does not report it), then the same
  // command started again for the node. Returns false with `error` set if the new one
  // cannot be started.
  bool respawn(int node, const std::string& binary, const std::vector<std::string>& args, const std::string& log_path,
               std::string& error);
  // SIGSTOP (stop) or SIGCONT of node's process; false if it has none or it has exited.
  bool pause(int node, bool stop);
  // Nodes whose process has exited since the last call, with how it ended.
  std::vector<NodeFailure> poll_exited();
  // Waits up to grace_s for every process to exit by itself, then SIGTERM, then SIGKILL.
  void reap_all(double grace_s);

  const std::vector<EcuProcess>& processes() const { return procs_; }
  pid_t pid_of(int node) const;

 private:
  std::vector<EcuProcess> procs_;
};

// "exited with status 3", "killed by signal 9 (Killed)".
std::string describe_wait_status(int status);
// The greenwave-ecu to start: next to the running executable, else in the build tree's
// sim_host/ecu_main/ beside sim_host/cli/; "" if none is found.
std::string default_ecu_binary();

}  // namespace gw::sim
