// An in-memory ByteStream pair for the SLCAN tests: what one end writes, the other reads.
// Single-threaded: read() never waits (the timeout is ignored), an empty pipe reads 0, and a
// pipe whose writer has closed reads -1 once it is empty.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "hal/byte_stream.hpp"

namespace gw::test {

class MemoryByteStream final : public hal::ByteStream {
 public:
  struct Pipe {
    std::deque<std::uint8_t> bytes;
    bool writer_closed = false;
  };

  MemoryByteStream(std::shared_ptr<Pipe> in, std::shared_ptr<Pipe> out) : in_(std::move(in)), out_(std::move(out)) {}

  long read(std::uint8_t* buf, std::size_t n, std::uint64_t timeout_us) override {
    last_timeout_us = timeout_us;
    ++reads;
    if (failed_) return -1;
    if (n > max_read) n = max_read;
    std::size_t k = 0;
    while (k < n && !in_->bytes.empty()) {
      buf[k++] = in_->bytes.front();
      in_->bytes.pop_front();
    }
    if (k == 0 && in_->writer_closed) {
      failed_ = true;
      return -1;
    }
    return static_cast<long>(k);
  }

  bool write(const std::uint8_t* buf, std::size_t n) override {
    if (out_->writer_closed || write_fails) return false;
    out_->bytes.insert(out_->bytes.end(), buf, buf + n);
    return true;
  }

  // Puts text on this end's input as if the peer had written it.
  void inject(const std::string& s) { in_->bytes.insert(in_->bytes.end(), s.begin(), s.end()); }
  // Takes everything this end has written and the peer has not read.
  std::string take_written() {
    std::string s(out_->bytes.begin(), out_->bytes.end());
    out_->bytes.clear();
    return s;
  }
  // This end hangs up: the peer reads what is left, then -1.
  void close() { out_->writer_closed = true; }
  // The peer hung up: this end reads what is left, then -1.
  void peer_closes() { in_->writer_closed = true; }

  std::size_t max_read = static_cast<std::size_t>(-1);  // bytes per read() at most
  bool write_fails = false;
  std::uint64_t last_timeout_us = 0;
  int reads = 0;

 private:
  std::shared_ptr<Pipe> in_, out_;
  bool failed_ = false;
};

// Two connected ends.
struct MemoryLink {
  std::shared_ptr<MemoryByteStream::Pipe> ab = std::make_shared<MemoryByteStream::Pipe>();
  std::shared_ptr<MemoryByteStream::Pipe> ba = std::make_shared<MemoryByteStream::Pipe>();
  MemoryByteStream a{ba, ab};
  MemoryByteStream b{ab, ba};
};

}  // namespace gw::test
