// mbedTLS's calloc/free on the target (hal/board/mbedtls/gw_mbedtls_config.h): a fixed pool
// of equal blocks in .bss. The cipher layer takes two blocks per key (its AES context and its
// CMAC state) when a key is set, at init, and gives them back when it is set again (an ECU
// restart). A request larger than a block, or one with the pool used up, fails (mbedTLS then
// returns MBEDTLS_ERR_CIPHER_ALLOC_FAILED and the SecOC key setup reports it), never grows.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace {

// Block size: the largest context the image's ciphers allocate (mbedtls_aes_context: 276 B
// on a 32-bit core, mbedtls_cmac_context_t: 36 B), rounded up.
constexpr std::size_t kBlockBytes = 320;
// Keys set at once: the SPaT key, the ECU's own beacon key, the predecessor's, each with a
// generator and a verifier context at most: 6 keys, 2 blocks each.
constexpr std::size_t kBlocks = 12;

alignas(8) std::uint8_t g_pool[kBlocks][kBlockBytes];
bool g_used[kBlocks];

}  // namespace

extern "C" void* gw_crypto_pool_calloc(std::size_t n, std::size_t size) {
  if (n == 0 || size == 0 || n > kBlockBytes / size) return nullptr;
  for (std::size_t i = 0; i < kBlocks; ++i) {
    if (!g_used[i]) {
      g_used[i] = true;
      std::memset(g_pool[i], 0, kBlockBytes);
      return g_pool[i];
    }
  }
  return nullptr;
}

extern "C" void gw_crypto_pool_free(void* p) {
  if (p == nullptr) return;
  for (std::size_t i = 0; i < kBlocks; ++i) {
    if (p == g_pool[i]) g_used[i] = false;
  }
}
