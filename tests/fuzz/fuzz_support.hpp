// Shared pieces of the libFuzzer targets (tests/fuzz/README.md):
//   * FirmwareNoAlloc — the firmware's fixed-memory rule, checked while fuzzing: a scope
//     inside which any heap allocation aborts with the allocation's size (the sanitizer
//     runtime's malloc hooks see every malloc and operator new, ASan's allocator included);
//   * ByteReader — consumes the fuzzer's bytes as fixed-size fields, zero once exhausted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <sanitizer/allocator_interface.h>

namespace gw::fuzz {

inline bool& in_firmware() {
  static bool flag = false;
  return flag;
}

inline void on_malloc(const volatile void*, std::size_t size) {
  if (in_firmware()) {
    in_firmware() = false;  // the report itself may allocate
    std::fprintf(stderr, "fuzz: heap allocation of %zu bytes inside firmware code (fixed-memory rule)\n", size);
    std::abort();
  }
}
inline void on_free(const volatile void*) {}

// Installs the hooks once (static init of the first scope) and marks the firmware section.
class FirmwareNoAlloc {
 public:
  FirmwareNoAlloc() {
    static const bool installed = [] {
      return __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
    }();
    (void)installed;
    in_firmware() = true;
  }
  ~FirmwareNoAlloc() { in_firmware() = false; }
  FirmwareNoAlloc(const FirmwareNoAlloc&) = delete;
  FirmwareNoAlloc& operator=(const FirmwareNoAlloc&) = delete;
};

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool empty() const { return n_ == 0; }
  std::size_t left() const { return n_; }
  std::uint8_t u8() {
    if (n_ == 0) return 0;
    --n_;
    return *p_++;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  // Copies up to n bytes (zero-filled past the end).
  void bytes(std::uint8_t* out, std::size_t n) {
    const std::size_t k = n < n_ ? n : n_;
    std::memcpy(out, p_, k);
    std::memset(out + k, 0, n - k);
    p_ += k;
    n_ -= k;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// Aborts with a message: a broken invariant is a finding, like a sanitizer report.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "fuzz: invariant broken: %s\n", what);
  std::abort();
}

}  // namespace gw::fuzz
