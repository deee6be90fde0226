// AES-128 CMAC (NIST SP 800-38B, RFC 4493) from mbedTLS: the cipher context is a member
// (fixed size); mbedTLS allocates its AES and CMAC state once, in set_key() at init. mac()
// resets, updates and finishes that state: no allocation per frame.
#pragma once

#include <cstddef>
#include <cstdint>

#include <mbedtls/cipher.h>

#include "firmware/secoc/secoc_config.hpp"

namespace gw::fw::secoc {

class Cmac {
 public:
  Cmac();
  ~Cmac();
  Cmac(const Cmac&) = delete;
  Cmac& operator=(const Cmac&) = delete;

  // Init only: (re)keys the context. False if mbedTLS refuses (then mac() fails too).
  bool set_key(const Key& key);
  bool ready() const { return ready_; }
  // Full 16-byte CMAC of msg[0..len) into out. False if not keyed or mbedTLS fails.
  bool mac(const std::uint8_t* msg, std::size_t len, std::uint8_t out[16]);

 private:
  void release();
  mbedtls_cipher_context_t ctx_{};
  bool setup_ = false;
  bool ready_ = false;
};

}  // namespace gw::fw::secoc
