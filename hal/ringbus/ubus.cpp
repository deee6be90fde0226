#include "hal/ringbus/ubus.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <mutex>

#include "hal/factory/bus_uri.hpp"
#include "hal/ringbus/ring_layout.hpp"
#include "hal/ringbus/ring_port.hpp"
#include "hal/ringbus/shm_segment.hpp"
#include "hal/ringbus/wake_group.hpp"

namespace gw::hal {
namespace {

class MappedRing final : public ring::RingMemory {
 public:
  explicit MappedRing(std::unique_ptr<ring::ShmSegment> segment) : segment_(std::move(segment)) {
    header_ = static_cast<ring::RingHeader*>(segment_->base());
    process_shared_ = true;
  }

 private:
  std::unique_ptr<ring::ShmSegment> segment_;  // the mapping, and the lock every live port holds
};

class MappedWakeGroup final : public ring::WakeGroup {
 public:
  explicit MappedWakeGroup(std::unique_ptr<ring::ShmSegment> segment) : segment_(std::move(segment)) {
    header_ = static_cast<ring::WakeGroupHeader*>(segment_->base());
    process_shared_ = true;
  }

 private:
  std::unique_ptr<ring::ShmSegment> segment_;
};

// One WakeGroup object per group file and process, so that every port of this process on the
// group shares its pending flag (WakeGroup::flush); it lives while a port holds it.
std::mutex& groups_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::weak_ptr<MappedWakeGroup>>& groups() {
  static std::map<std::string, std::weak_ptr<MappedWakeGroup>> g;
  return g;
}

std::shared_ptr<ring::WakeGroup> open_wake_group(const std::string& group, std::string& error) {
  const std::string path = ubus_path(group);
  if (path.empty()) {
    error = "ubus: invalid wake group name '" + group + "' (allowed: letters, digits, _ - ., at most 64)";
    return nullptr;
  }
  std::lock_guard lock(groups_mutex());
  auto& slot = groups()[path];
  if (auto g = slot.lock()) return g;
  auto segment = ring::open_shm_segment(path, sizeof(ring::WakeGroupHeader), [](void* base) {
    ring::wake_group_init(base, ring::new_wake_group_token(), /*process_shared=*/true);
  }, error);
  if (!segment) return nullptr;
  const std::string problem =
      ring::wake_group_check(*static_cast<const ring::WakeGroupHeader*>(segment->base()), segment->bytes());
  if (!problem.empty()) {
    error = "ubus: wake group " + path + ": " + problem;
    return nullptr;
  }
  auto g = std::make_shared<MappedWakeGroup>(std::move(segment));
  slot = g;
  return g;
}

}  // namespace

std::string ubus_path(const std::string& channel) {
  if (!valid_ubus_channel(channel)) return "";
  const char* dir = std::getenv("GREENWAVE_UBUS_DIR");
  return std::string(dir != nullptr && *dir != '\0' ? dir : "/dev/shm") + "/greenwave-ubus-" + channel;
}

bool ubus_remove(const std::string& channel) {
  const std::string path = ubus_path(channel);
  return !path.empty() && unlink(path.c_str()) == 0;
}

long ubus_ports_opened(const std::string& channel) {
  const std::string path = ubus_path(channel);
  if (path.empty()) return -1;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  struct stat st {};
  void* base = fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) >= sizeof(ring::RingHeader)
                   ? mmap(nullptr, sizeof(ring::RingHeader), PROT_READ, MAP_SHARED, fd, 0)
                   : MAP_FAILED;
  close(fd);  // the mapping stays valid without it
  if (base == MAP_FAILED) return -1;
  const auto* h = static_cast<const ring::RingHeader*>(base);
  // Node uids start at 1 (ring_init) and every port takes the next one (ring_port.cpp).
  const long opened = h->magic.load(std::memory_order_acquire) == ring::kMagic
                          ? static_cast<long>(h->next_node_uid.load(std::memory_order_acquire)) - 1
                          : -1;
  munmap(base, sizeof(ring::RingHeader));
  return opened;
}

std::unique_ptr<CanPort> open_ubus_port(const std::string& channel, std::string& error) {
  return open_ubus_port(channel, "", error);
}

std::unique_ptr<CanPort> open_ubus_port(const std::string& channel, const std::string& wake_group, std::string& error) {
  const std::string path = ubus_path(channel);
  if (path.empty()) {
    error = "ubus: invalid channel name '" + channel + "' (allowed: letters, digits, _ - ., at most 64)";
    return nullptr;
  }
  std::shared_ptr<ring::WakeGroup> group;
  if (!wake_group.empty() && !(group = open_wake_group(wake_group, error))) return nullptr;
  const std::uint32_t capacity = ring::kDefaultCapacity;
  const std::size_t bytes = ring::ring_bytes(capacity);
  auto segment = ring::open_shm_segment(path, bytes, [](void* base) {
    ring::ring_init(base, ring::kDefaultCapacity, /*process_shared=*/true);
  }, error);
  if (!segment) return nullptr;
  auto memory = std::make_shared<MappedRing>(std::move(segment));
  const std::string problem = ring::ring_check(*memory->header(), bytes);
  if (!problem.empty()) {
    error = "ubus: " + path + ": " + problem;
    return nullptr;
  }
  return std::make_unique<ring::RingPort>(memory, std::move(group));  // the lock goes with the segment
}

}  // namespace gw::hal
