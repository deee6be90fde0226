#include "hal/ringbus/ubus.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "hal/factory/bus_uri.hpp"
#include "hal/ringbus/ring_layout.hpp"
#include "hal/ringbus/ring_port.hpp"
#include "hal/ringbus/ubus_test_hook.hpp"

namespace gw::hal {
namespace {

// The mapping and the open file that holds this port's shared lock on the channel: every
// live port holds one, so "nobody holds a lock" means every user of the file has gone.
class MappedRing final : public ring::RingMemory {
 public:
  MappedRing(void* base, std::size_t bytes, int fd) : bytes_(bytes), fd_(fd) {
    header_ = static_cast<ring::RingHeader*>(base);
    process_shared_ = true;
  }
  ~MappedRing() override {
    munmap(header_, bytes_);
    close(fd_);  // drops the shared lock
  }
  MappedRing(const MappedRing&) = delete;
  MappedRing& operator=(const MappedRing&) = delete;

 private:
  std::size_t bytes_;
  int fd_;
};

std::string sys_error(const std::string& what, const std::string& path) {
  return "ubus: " + what + " " + path + ": " + std::strerror(errno);
}

// Closes on every failure path (which drops any lock taken on it); release() hands the
// descriptor to the mapping on success.
struct FdGuard {
  int fd;
  ~FdGuard() {
    if (fd >= 0) close(fd);
  }
  int release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

// A whole-file open-file-description lock (fcntl(2) F_OFD_SETLK / F_OFD_SETLKW, Linux ≥ 3.15):
// like flock(2) it belongs to the open file description, so it lasts as long as the port's
// descriptor (and any fork of it) and goes when the last one closes, whoever dies how; unlike
// flock(2), changing its type is atomic (fcntl(2): an existing lock is converted), so an
// initialiser moving from F_WRLCK to F_RDLCK never leaves the file unlocked in between.
// `wait`: block until granted (retrying on EINTR); otherwise fail at once with EACCES or
// EAGAIN when another open file holds a conflicting lock.
int ofd_lock(int fd, short type, bool wait) {
  struct flock lock {};
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = 0;
  lock.l_len = 0;  // to the end of the file, however it grows
  int rc = 0;
  while ((rc = fcntl(fd, wait ? F_OFD_SETLKW : F_OFD_SETLK, &lock)) != 0 && wait && errno == EINTR) {
  }
  return rc;
}

void (*g_before_downgrade)() = nullptr;

}  // namespace

namespace ubus_test {
void set_before_downgrade_hook(void (*hook)()) { g_before_downgrade = hook; }
}  // namespace ubus_test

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
  FdGuard fd{open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  struct stat st {};
  if (fd.fd < 0 || fstat(fd.fd, &st) != 0 || static_cast<std::size_t>(st.st_size) < sizeof(ring::RingHeader)) return -1;
  void* base = mmap(nullptr, sizeof(ring::RingHeader), PROT_READ, MAP_SHARED, fd.fd, 0);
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
  const std::string path = ubus_path(channel);
  if (path.empty()) {
    error = "ubus: invalid channel name '" + channel + "' (allowed: letters, digits, _ - ., at most 64)";
    return nullptr;
  }
  const std::uint32_t capacity = ring::kDefaultCapacity;
  const std::size_t bytes = ring::ring_bytes(capacity);
  // 0600: a channel is private to the user who created it (frames steer vehicles).
  FdGuard fd{open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600)};
  if (fd.fd < 0) {
    struct stat other {};
    if (errno == EACCES && stat(path.c_str(), &other) == 0 && other.st_uid != geteuid()) {
      error = "ubus: " + path + " belongs to another user (uid " + std::to_string(other.st_uid) +
              "): choose another channel name or GREENWAVE_UBUS_DIR";
      return nullptr;
    }
    error = sys_error("cannot open", path);
    return nullptr;
  }
  struct stat st {};
  if (fstat(fd.fd, &st) != 0) {
    error = sys_error("cannot stat", path);
    return nullptr;
  }
  if (st.st_uid != geteuid()) {
    error = "ubus: " + path + " belongs to another user (uid " + std::to_string(st.st_uid) +
            "): choose another channel name or GREENWAVE_UBUS_DIR";
    return nullptr;
  }
  // Every live port holds a shared (read) lock on the whole file. Whoever gets the exclusive
  // (write) lock is alone on the channel: a fresh file is initialised, and a file left by a
  // run whose processes have all gone is recognised as stale and initialised again (its
  // nodes, cursor and frames mean nothing now). Everyone else waits for the shared lock,
  // which the initialiser's lock becomes, atomically, once the ring is ready (ofd_lock), and
  // joins at the current end. So exactly one opener initialises a channel nobody is using.
  bool alone = ofd_lock(fd.fd, F_WRLCK, false) == 0;
  if (!alone && errno != EACCES && errno != EAGAIN) {
    error = sys_error("cannot lock", path);
    return nullptr;
  }
  if (!alone && ofd_lock(fd.fd, F_RDLCK, true) != 0) {
    error = sys_error("cannot lock", path);
    return nullptr;
  }
  if (fstat(fd.fd, &st) != 0) {
    error = sys_error("cannot stat", path);
    return nullptr;
  }
  if (alone && static_cast<std::size_t>(st.st_size) != bytes) {
    // Fresh (size 0), or stale with another layout: size it anew (contents zeroed).
    if (ftruncate(fd.fd, 0) != 0 || ftruncate(fd.fd, static_cast<off_t>(bytes)) != 0) {
      error = sys_error("cannot size", path);
      return nullptr;
    }
  } else if (static_cast<std::size_t>(st.st_size) != bytes) {
    error = "ubus: " + path + " has size " + std::to_string(st.st_size) + ", expected " + std::to_string(bytes) +
            " while in use (another greenwave version on the same channel?)";
    return nullptr;
  }
  void* base = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd.fd, 0);
  if (base == MAP_FAILED) {
    error = sys_error("cannot map", path);
    return nullptr;
  }
  const int lock_fd = fd.fd;
  auto memory = std::make_shared<MappedRing>(base, bytes, fd.release());
  if (alone) {
    ring::ring_init(base, capacity, true);
    if (g_before_downgrade != nullptr) g_before_downgrade();
    // Down to the shared lock every live port holds, in one step (no instant without a lock):
    // the openers waiting for it proceed.
    if (ofd_lock(lock_fd, F_RDLCK, false) != 0) {
      error = sys_error("cannot lock", path);
      return nullptr;
    }
  }
  const std::string problem = ring::ring_check(*memory->header(), bytes);
  if (!problem.empty()) {
    error = "ubus: " + path + ": " + problem;
    return nullptr;
  }
  return std::make_unique<ring::RingPort>(memory);  // the lock goes with the mapping's descriptor
}

}  // namespace gw::hal
