# SecOC-style authentication (AES-128 CMAC from mbedTLS, freshness, held-PDU verification).
gw_firmware_library(gw_secoc SOURCES cmac.cpp authenticator.cpp receiver.cpp DEPS gw_e2e gw_hal gw_dbc ${GW_MBEDCRYPTO})
