# SecOC: unit tests of firmware/secoc, and the attack tests (an attacker process on ubus).
gw_test(secoc_test SOURCES secoc_test.cpp DEPS gw_secoc gw_scenario)
target_compile_definitions(secoc_test PRIVATE GW_SECOC_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/secoc_short.toml")
