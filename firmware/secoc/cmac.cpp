#include "firmware/secoc/cmac.hpp"

#include <mbedtls/cmac.h>

namespace gw::fw::secoc {

Cmac::Cmac() { mbedtls_cipher_init(&ctx_); }

Cmac::~Cmac() { release(); }

void Cmac::release() {
  mbedtls_cipher_free(&ctx_);  // frees the AES and CMAC state mbedTLS allocated at setup
  mbedtls_cipher_init(&ctx_);
  setup_ = false;
  ready_ = false;
}

bool Cmac::set_key(const Key& key) {
  release();
  const mbedtls_cipher_info_t* info = mbedtls_cipher_info_from_type(MBEDTLS_CIPHER_AES_128_ECB);
  if (info == nullptr || mbedtls_cipher_setup(&ctx_, info) != 0) return false;
  setup_ = true;
  if (mbedtls_cipher_cmac_starts(&ctx_, key.bytes, 128) != 0) return false;
  ready_ = true;
  return true;
}

bool Cmac::mac(const std::uint8_t* msg, std::size_t len, std::uint8_t out[16]) {
  if (!ready_) return false;
  if (mbedtls_cipher_cmac_reset(&ctx_) != 0) return false;
  if (len > 0 && mbedtls_cipher_cmac_update(&ctx_, msg, len) != 0) return false;  // mbedTLS refuses a null input
  return mbedtls_cipher_cmac_finish(&ctx_, out) == 0;
}

}  // namespace gw::fw::secoc
