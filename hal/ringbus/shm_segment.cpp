#include "hal/ringbus/shm_segment.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/ringbus/ubus_test_hook.hpp"

namespace gw::hal::ring {
namespace {

std::string sys_error(const std::string& what, const std::string& path) {
  return "ubus: " + what + " " + path + ": " + std::strerror(errno);
}

std::string other_user(const std::string& path, uid_t uid) {
  return "ubus: " + path + " belongs to another user (uid " + std::to_string(uid) +
         "): choose another name or GREENWAVE_UBUS_DIR";
}

// Closes on every failure path (which drops any lock taken on it); release() hands the
// descriptor to the segment on success.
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
// like flock(2) it belongs to the open file description, so it lasts as long as the segment's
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

ShmSegment::~ShmSegment() {
  munmap(base_, bytes_);
  close(fd_);  // drops the shared lock
}

std::unique_ptr<ShmSegment> open_shm_segment(const std::string& path, std::size_t bytes, void (*init)(void* base),
                                             std::string& error) {
  // 0600: a segment is private to the user who created it (frames steer vehicles).
  FdGuard fd{open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600)};
  if (fd.fd < 0) {
    struct stat other {};
    if (errno == EACCES && stat(path.c_str(), &other) == 0 && other.st_uid != geteuid()) {
      error = other_user(path, other.st_uid);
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
    error = other_user(path, st.st_uid);
    return nullptr;
  }
  // Every live user holds a shared (read) lock on the whole file. Whoever gets the exclusive
  // (write) lock is alone: a fresh file is initialised, and a file left by a run whose
  // processes have all gone is recognised as stale and initialised again (what it holds
  // means nothing now). Everyone else waits for the shared lock, which the initialiser's
  // lock becomes, atomically, once the contents are ready (ofd_lock). So exactly one opener
  // initialises a file nobody is using.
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
            " while in use (another greenwave version, or a channel and a wake group of the same name?)";
    return nullptr;
  }
  void* base = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd.fd, 0);
  if (base == MAP_FAILED) {
    error = sys_error("cannot map", path);
    return nullptr;
  }
  const int lock_fd = fd.fd;
  auto segment = std::make_unique<ShmSegment>(base, bytes, fd.release());
  if (alone) {
    init(base);
    if (g_before_downgrade != nullptr) g_before_downgrade();
    // Down to the shared lock every live user holds, in one step (no instant without a lock):
    // the openers waiting for it proceed.
    if (ofd_lock(lock_fd, F_RDLCK, false) != 0) {
      error = sys_error("cannot lock", path);
      return nullptr;
    }
  }
  return segment;
}

}  // namespace gw::hal::ring

namespace gw::hal::ubus_test {
void set_before_downgrade_hook(void (*hook)()) { ring::g_before_downgrade = hook; }
}  // namespace gw::hal::ubus_test
