// One fixed-size file under $GREENWAVE_UBUS_DIR mapped shared by every process that opens it,
// with the ubus locking scheme that tells a live segment from a stale one (ubus.hpp): every
// open holds a shared open-file-description lock on the whole file; an opener that gets the
// exclusive lock instead is alone, (re)sizes and initialises the contents, and turns its lock
// shared atomically, so exactly one opener initialises a file nobody is using and no other
// opener can find it unlocked in between. The bus channels (ubus.cpp) and the wake groups
// (wake_group.cpp) are such segments. Host code.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace gw::hal::ring {

// The mapping and the open file that holds its shared lock: "nobody holds a lock" means every
// user of the file has gone.
class ShmSegment {
 public:
  ShmSegment(void* base, std::size_t bytes, int fd) : base_(base), bytes_(bytes), fd_(fd) {}
  ~ShmSegment();
  ShmSegment(const ShmSegment&) = delete;
  ShmSegment& operator=(const ShmSegment&) = delete;
  void* base() const { return base_; }
  std::size_t bytes() const { return bytes_; }

 private:
  void* base_;
  std::size_t bytes_;
  int fd_;
};

// Opens `path` (0600, refused when another user owns it) as a segment of `bytes`; the opener
// that is alone on it calls init(base) on the zeroed mapping before anyone else may map it.
// The caller checks the contents (magic, version) afterwards. nullptr and `error` (prefixed
// "ubus: ", naming the path) on failure.
std::unique_ptr<ShmSegment> open_shm_segment(const std::string& path, std::size_t bytes, void (*init)(void* base),
                                             std::string& error);

}  // namespace gw::hal::ring
