#include "hal/ringbus/inproc_bus.hpp"

#include <cstdlib>
#include <map>
#include <mutex>

#include "hal/factory/bus_uri.hpp"
#include "hal/ringbus/ring_port.hpp"
#include "hal/ringbus/wake_group.hpp"

namespace gw::hal {
namespace {

class HeapRing final : public ring::RingMemory {
 public:
  explicit HeapRing(std::uint32_t capacity)
      : storage_(static_cast<unsigned char*>(std::aligned_alloc(64, ring::ring_bytes(capacity)))) {
    ring::ring_init(storage_, capacity, /*process_shared=*/false);
    header_ = reinterpret_cast<ring::RingHeader*>(storage_);
  }
  ~HeapRing() override {
    pthread_mutex_destroy(&header_->write_mutex);
    std::free(storage_);
  }
  HeapRing(const HeapRing&) = delete;
  HeapRing& operator=(const HeapRing&) = delete;

 private:
  unsigned char* storage_;
};

class HeapWakeGroup final : public ring::WakeGroup {
 public:
  HeapWakeGroup() : storage_(static_cast<unsigned char*>(std::aligned_alloc(64, sizeof(ring::WakeGroupHeader)))) {
    ring::wake_group_init(storage_, ring::new_wake_group_token(), /*process_shared=*/false);
    header_ = reinterpret_cast<ring::WakeGroupHeader*>(storage_);
  }
  ~HeapWakeGroup() override { std::free(storage_); }
  HeapWakeGroup(const HeapWakeGroup&) = delete;
  HeapWakeGroup& operator=(const HeapWakeGroup&) = delete;

 private:
  unsigned char* storage_;
};

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::weak_ptr<HeapRing>>& registry() {
  static std::map<std::string, std::weak_ptr<HeapRing>> r;
  return r;
}
std::map<std::string, std::weak_ptr<HeapWakeGroup>>& group_registry() {
  static std::map<std::string, std::weak_ptr<HeapWakeGroup>> r;
  return r;
}

}  // namespace

std::unique_ptr<CanPort> open_inproc_port(const std::string& channel, std::string& error) {
  return open_inproc_port(channel, "", error);
}

std::unique_ptr<CanPort> open_inproc_port(const std::string& channel, const std::string& wake_group,
                                          std::string& error) {
  if (channel.empty()) {
    error = "inproc: empty channel name";
    return nullptr;
  }
  if (!wake_group.empty() && !valid_ubus_channel(wake_group)) {
    error = "inproc: invalid wake group name '" + wake_group + "' (allowed: letters, digits, _ - ., at most 64)";
    return nullptr;
  }
  std::lock_guard lock(registry_mutex());
  std::shared_ptr<HeapWakeGroup> group;
  if (!wake_group.empty()) {
    auto& g = group_registry()[wake_group];
    group = g.lock();
    if (!group) {
      group = std::make_shared<HeapWakeGroup>();
      g = group;
    }
  }
  auto& slot = registry()[channel];
  std::shared_ptr<HeapRing> ring = slot.lock();
  if (!ring) {  // the channel lives while any port holds it, like a vcan interface
    ring = std::make_shared<HeapRing>(ring::kDefaultCapacity);
    slot = ring;
  }
  return std::make_unique<ring::RingPort>(ring, std::move(group));
}

}  // namespace gw::hal
