#include "hal/ringbus/ubus.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "hal/ringbus/ring_port.hpp"

namespace gw::hal {
namespace {

class MappedRing final : public ring::RingMemory {
 public:
  MappedRing(void* base, std::size_t bytes) : bytes_(bytes) {
    header_ = static_cast<ring::RingHeader*>(base);
    process_shared_ = true;
  }
  ~MappedRing() override { munmap(header_, bytes_); }
  MappedRing(const MappedRing&) = delete;
  MappedRing& operator=(const MappedRing&) = delete;

 private:
  std::size_t bytes_;
};

bool valid_channel(const std::string& c) {
  if (c.empty() || c.size() > 64) return false;
  for (char ch : c) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return c != "." && c != "..";
}

std::string sys_error(const std::string& what, const std::string& path) {
  return "ubus: " + what + " " + path + ": " + std::strerror(errno);
}

// Unlocks and closes on every exit path. The explicit LOCK_UN matters: the mapping keeps
// the open file description alive, so close() alone would leave the flock held.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) {
      flock(fd, LOCK_UN);
      close(fd);
    }
  }
};

}  // namespace

std::string ubus_path(const std::string& channel) {
  if (!valid_channel(channel)) return "";
  const char* dir = std::getenv("GREENWAVE_UBUS_DIR");
  return std::string(dir != nullptr && *dir != '\0' ? dir : "/dev/shm") + "/greenwave-ubus-" + channel;
}

bool ubus_remove(const std::string& channel) {
  const std::string path = ubus_path(channel);
  return !path.empty() && unlink(path.c_str()) == 0;
}

std::unique_ptr<CanPort> open_ubus_port(const std::string& channel, std::string& error) {
  const std::string path = ubus_path(channel);
  if (path.empty()) {
    error = "ubus: invalid channel name '" + channel + "' (allowed: letters, digits, _ - ., at most 64)";
    return nullptr;
  }
  const std::uint32_t capacity = ring::kDefaultCapacity;
  const std::size_t bytes = ring::ring_bytes(capacity);
  FdGuard fd{open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666)};
  if (fd.fd < 0) {
    error = sys_error("cannot open", path);
    return nullptr;
  }
  if (flock(fd.fd, LOCK_EX) != 0) {
    error = sys_error("cannot lock", path);
    return nullptr;
  }
  struct stat st {};
  if (fstat(fd.fd, &st) != 0) {
    error = sys_error("cannot stat", path);
    return nullptr;
  }
  const bool fresh = st.st_size == 0;
  if (fresh && ftruncate(fd.fd, static_cast<off_t>(bytes)) != 0) {
    error = sys_error("cannot size", path);
    return nullptr;
  }
  if (!fresh && static_cast<std::size_t>(st.st_size) != bytes) {
    error = "ubus: " + path + " has size " + std::to_string(st.st_size) + ", expected " + std::to_string(bytes) +
            " (left by another greenwave version? remove it)";
    return nullptr;
  }
  void* base = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd.fd, 0);
  if (base == MAP_FAILED) {
    error = sys_error("cannot map", path);
    return nullptr;
  }
  auto memory = std::make_shared<MappedRing>(base, bytes);
  // magic == 0 with the right size: a creator died before finishing; we hold the lock, so
  // no one else can be using it yet — initialise it again.
  if (memory->header()->magic.load(std::memory_order_acquire) == 0) ring::ring_init(base, capacity, true);
  const std::string problem = ring::ring_check(*memory->header(), bytes);
  if (!problem.empty()) {
    error = "ubus: " + path + ": " + problem;
    return nullptr;
  }
  return std::make_unique<ring::RingPort>(memory);  // flock released by FdGuard
}

}  // namespace gw::hal
