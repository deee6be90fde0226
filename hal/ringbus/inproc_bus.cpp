#include "hal/ringbus/inproc_bus.hpp"

#include <cstdlib>
#include <map>
#include <mutex>

#include "hal/ringbus/ring_port.hpp"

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

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, std::weak_ptr<HeapRing>>& registry() {
  static std::map<std::string, std::weak_ptr<HeapRing>> r;
  return r;
}

}  // namespace

std::unique_ptr<CanPort> open_inproc_port(const std::string& channel, std::string& error) {
  if (channel.empty()) {
    error = "inproc: empty channel name";
    return nullptr;
  }
  std::lock_guard lock(registry_mutex());
  auto& slot = registry()[channel];
  std::shared_ptr<HeapRing> ring = slot.lock();
  if (!ring) {  // the channel lives while any port holds it, like a vcan interface
    ring = std::make_shared<HeapRing>(ring::kDefaultCapacity);
    slot = ring;
  }
  return std::make_unique<ring::RingPort>(ring);
}

}  // namespace gw::hal
