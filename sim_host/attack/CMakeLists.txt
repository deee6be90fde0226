# greenwave-attack: the attacker node of the SecOC attack tests (docs/secoc.md).
gw_executable(greenwave-attack SOURCES attack_main.cpp DEPS gw_secoc gw_scenario gw_hal_factory gw_hal_ubus fmt::fmt)
