#include "sim_host/trace/line_source.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

namespace gw::sim::trace {

LineSource::LineSource(const std::string& path) : buf_(new char[kBufferBytes]) {
  int fd = 0;
  if (path != "-") {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      error_ = path + ": cannot open: " + std::strerror(errno);
      return;
    }
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
      ::close(fd);
      error_ = path + ": is a directory, not a trace file";
      return;
    }
  } else {
    fd = ::dup(0);
  }
  gz_ = gzdopen(fd, "rb");
  if (gz_ == nullptr) {
    ::close(fd);
    error_ = path + ": cannot read";
    return;
  }
  gzbuffer(static_cast<gzFile>(gz_), 1 << 18);
}

LineSource::~LineSource() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool LineSource::fill() {
  if (eof_ || gz_ == nullptr) return false;
  if (begin_ > 0) {
    std::memmove(buf_.get(), buf_.get() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const int n = gzread(static_cast<gzFile>(gz_), buf_.get() + end_, static_cast<unsigned>(kBufferBytes - end_));
  if (n < 0) {
    int code = 0;
    error_ = std::string("read error: ") + gzerror(static_cast<gzFile>(gz_), &code);
    eof_ = true;
    return false;
  }
  if (n == 0) {
    eof_ = true;
    // A truncated gzip stream reads as end of input with Z_BUF_ERROR.
    int code = 0;
    gzerror(static_cast<gzFile>(gz_), &code);
    if (code != Z_OK && code != Z_STREAM_END) error_ = "truncated or corrupt compressed input";
    return false;
  }
  end_ += static_cast<std::size_t>(n);
  return true;
}

bool LineSource::next(std::string_view& line, bool& too_long) {
  too_long = false;
  for (;;) {
    const char* start = buf_.get() + begin_;
    const auto* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (nl != nullptr) {
      const std::size_t len = static_cast<std::size_t>(nl - start);
      too_long = len >= kMaxLineBytes;
      line = too_long ? std::string_view() : std::string_view(start, len);
      begin_ += len + 1;
      ++line_;
      return true;
    }
    if (end_ - begin_ >= kMaxLineBytes) {
      // Drop an overlong line whole: it is reported, never parsed.
      line = std::string_view();
      too_long = true;
      ++line_;
      // Skip to the next newline.
      begin_ = end_;
      for (;;) {
        if (!fill()) return true;
        const auto* nl2 = static_cast<const char*>(std::memchr(buf_.get(), '\n', end_));
        if (nl2 != nullptr) {
          begin_ = static_cast<std::size_t>(nl2 - buf_.get()) + 1;
          return true;
        }
        begin_ = end_;
      }
    }
    if (!fill()) {
      if (end_ > begin_) {  // last line without '\n'
        line = std::string_view(buf_.get() + begin_, end_ - begin_);
        begin_ = end_;
        ++line_;
        return true;
      }
      return false;
    }
  }
}

}  // namespace gw::sim::trace
