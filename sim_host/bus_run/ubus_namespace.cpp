#include "sim_host/bus_run/ubus_namespace.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "hal/ringbus/ubus.hpp"

namespace gw::sim {

UbusNamespace::~UbusNamespace() {
  if (fd_ < 0) return;
  for (const auto& c : channels_) hal::ubus_remove(c);
  hal::ubus_remove(wake_group_);
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

std::string UbusNamespace::claim(const std::string& ns, int n) {
  for (int k = 1; k <= n; ++k) channels_.push_back(fmt::format("{}{:02}", ns, k));
  lock_path_ = hal::ubus_path(ns + "lock");
  wake_group_ = ns + "wake";
  if (lock_path_.empty() || hal::ubus_path(channels_.back()).empty())
    return fmt::format("--bus ubus:{}: invalid channel namespace (letters, digits, _ - ., at most 60)", ns);
  fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd_ < 0)
    return fmt::format("ubus namespace '{}': cannot open its lock {}: {}", ns, lock_path_, std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const ssize_t got = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    channels_.clear();
    wake_group_.clear();
    return fmt::format("ubus namespace '{}' (channels {}01..{}{:02}) is in use by a live run{}; choose another "
                       "with --bus ubus:NAME",
                       ns, ns, ns, n, got > 0 ? fmt::format(" (pid {})", std::string(pid, static_cast<std::size_t>(got))) : "");
  }
  const std::string me = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
    return fmt::format("ubus namespace '{}': cannot write its lock {}: {}", ns, lock_path_, std::strerror(errno));
  return {};
}

}  // namespace gw::sim
