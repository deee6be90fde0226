// A fixed output buffer drained with fwrite: the trace commands write millions of short
// lines, so they format into this buffer (no iostream, no allocation per line).
#pragma once

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

namespace gw::tools {

class OutBuffer {
 public:
  static constexpr std::size_t kBytes = 1 << 18;
  static constexpr std::size_t kReserve = 8192;  // room one record may take before a drain

  explicit OutBuffer(std::FILE* f) : file_(f) {}
  ~OutBuffer() { flush(); }
  OutBuffer(const OutBuffer&) = delete;
  OutBuffer& operator=(const OutBuffer&) = delete;

  // Call once per record: drains when fewer than kReserve bytes are left.
  void reserve() {
    if (n_ + kReserve > kBytes) flush();
  }
  bool flush() {
    if (n_ > 0 && std::fwrite(buf_, 1, n_, file_) != n_) failed_ = true;
    n_ = 0;
    return !failed_ && std::fflush(file_) == 0;
  }
  bool failed() const { return failed_; }

  void put(char c) { buf_[n_++] = c; }
  void put(std::string_view s) {
    const std::size_t k = s.size() < kReserve / 2 ? s.size() : kReserve / 2;
    std::memcpy(buf_ + n_, s.data(), k);
    n_ += k;
  }
  void pad_to(std::size_t start, std::size_t width) {
    while (n_ - start < width) buf_[n_++] = ' ';
  }
  std::size_t size() const { return n_; }
  void put_uint(std::uint64_t v) {
    auto r = std::to_chars(buf_ + n_, buf_ + kBytes, v);
    n_ = static_cast<std::size_t>(r.ptr - buf_);
  }
  void put_int(std::int64_t v) {
    auto r = std::to_chars(buf_ + n_, buf_ + kBytes, v);
    n_ = static_cast<std::size_t>(r.ptr - buf_);
  }
  // %.10g, as the decoder prints a value that has no exact decimal scaling.
  void put_double(double v) {
    auto r = std::to_chars(buf_ + n_, buf_ + kBytes, v, std::chars_format::general, 10);
    n_ = static_cast<std::size_t>(r.ptr - buf_);
  }
  // "sec.usec" with 6 digits.
  void put_time_us(std::uint64_t us) {
    put_uint(us / 1'000'000ULL);
    put('.');
    std::uint32_t f = static_cast<std::uint32_t>(us % 1'000'000ULL);
    for (int i = 5; i >= 0; --i) {
      buf_[n_ + static_cast<std::size_t>(i)] = static_cast<char>('0' + f % 10);
      f /= 10;
    }
    n_ += 6;
  }
  void put_hex(std::uint32_t v, int digits) {
    static constexpr char kHex[] = "0123456789ABCDEF";
    for (int i = digits - 1; i >= 0; --i) buf_[n_++] = kHex[(v >> (4 * i)) & 0xF];
  }

 private:
  std::FILE* file_;
  char buf_[kBytes];
  std::size_t n_ = 0;
  bool failed_ = false;
};

}  // namespace gw::tools
