// The ubus channels of one run: <namespace><NN>, the run's wake group <namespace>wake (the
// host wakes every ECU of a tick with one call: hal/ringbus/wake_group.hpp), and a lock file
// held for the whole run so a second run on the same names is refused instead of mixed in.
// At exit the channels, the wake group and the lock go (a run killed with SIGKILL leaves
// them; the next run finds the lock free and the channels unused, so it initialises them
// again — hal/ringbus/ubus.hpp).
#pragma once

#include <string>
#include <vector>

namespace gw::sim {

class UbusNamespace {
 public:
  UbusNamespace() = default;
  ~UbusNamespace();
  UbusNamespace(const UbusNamespace&) = delete;
  UbusNamespace& operator=(const UbusNamespace&) = delete;

  // "" on success, else why the namespace cannot be used.
  std::string claim(const std::string& ns, int n);
  const std::string& channel(int k) const { return channels_[static_cast<std::size_t>(k - 1)]; }
  const std::string& wake_group() const { return wake_group_; }

 private:
  int fd_ = -1;
  std::string lock_path_;
  std::string wake_group_;
  std::vector<std::string> channels_;
};

}  // namespace gw::sim
