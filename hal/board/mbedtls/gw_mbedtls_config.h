/* mbedTLS configuration of the target ECU image (MBEDTLS_CONFIG_FILE, mbedTLS 2.28's
 * config.h option names): the SecOC authenticator needs AES-128 and CMAC through the cipher
 * layer (firmware/secoc/cmac.cpp), nothing else. The AES tables live in flash (ROM tables),
 * and the cipher layer's two small contexts per key come from the board's fixed block pool
 * (hal/board/mps2_an500/crypto_pool.cpp), taken at init, so the image links no heap. */
#ifndef GW_MBEDTLS_CONFIG_H
#define GW_MBEDTLS_CONFIG_H

#include <stddef.h>

#define MBEDTLS_AES_C
#define MBEDTLS_AES_ROM_TABLES
#define MBEDTLS_CIPHER_C
#define MBEDTLS_CMAC_C

#define MBEDTLS_PLATFORM_C
#define MBEDTLS_PLATFORM_MEMORY
#ifdef __cplusplus
extern "C" {
#endif
void* gw_crypto_pool_calloc(size_t n, size_t size);
void gw_crypto_pool_free(void* p);
#ifdef __cplusplus
}
#endif
#define MBEDTLS_PLATFORM_CALLOC_MACRO gw_crypto_pool_calloc
#define MBEDTLS_PLATFORM_FREE_MACRO gw_crypto_pool_free
/* No OS: no time(), no file system, no entropy source are used by AES or CMAC. */
#define MBEDTLS_PLATFORM_NO_STD_FUNCTIONS

#include "mbedtls/check_config.h"

#endif
