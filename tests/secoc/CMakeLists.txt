# SecOC: unit tests of firmware/secoc, and the attack tests (an attacker process on ubus).
gw_test(secoc_test SOURCES secoc_test.cpp DEPS gw_secoc gw_scenario)
target_compile_definitions(secoc_test PRIVATE GW_SECOC_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/secoc_short.toml")
gw_test(attack_run_clock_test SOURCES attack_run_clock_test.cpp DEPS gw_dbc)
# Attack tests: greenwave run on ubus with greenwave-attack on the same channels. The attacker
# is paced in bus time (every Run tick it overhears), so a run of any speed draws the same attack.
foreach(_atk forge-spat replay-spat forge-beacon flood)
  set(_extra)
  if(_atk STREQUAL "forge-beacon")
    # An insider: vehicle 5's own key, signing beacons on the channels of vehicles 2..4.
    set(_extra --channels 2,3,4 -- --key-file ${CMAKE_CURRENT_SOURCE_DIR}/secoc_short.keys --sign-as ecu05 --every-ticks 1)
  elseif(_atk STREQUAL "replay-spat")
    set(_extra -- --record-pairs 20 --every-ticks 1)
  else()
    set(_extra -- --every-ticks 1)
  endif()
  add_test(NAME secoc.attack_${_atk}
    COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/attack_test.py --greenwave $<TARGET_FILE:greenwave>
            --attacker $<TARGET_FILE:greenwave-attack> --scenario ${CMAKE_CURRENT_SOURCE_DIR}/secoc_short.toml
            --attack ${_atk} ${_extra})
  set_tests_properties(secoc.attack_${_atk} PROPERTIES TIMEOUT 600 LABELS secoc)
endforeach()
# The same forged SPaT against the unauthenticated scenario: it must work there.
add_test(NAME secoc.attack_forge-spat_unprotected
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/attack_test.py --greenwave $<TARGET_FILE:greenwave>
          --attacker $<TARGET_FILE:greenwave-attack> --scenario ${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml
          --attack forge-spat --expect-unprotected -- --every-ticks 1)
set_tests_properties(secoc.attack_forge-spat_unprotected PROPERTIES TIMEOUT 600 LABELS secoc)
# The attack test's checks on made-up results (a missing ECU report, an attacker late for the release).
add_test(NAME secoc.attack_judge COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/attack_judge_test.py)
set_tests_properties(secoc.attack_judge PROPERTIES TIMEOUT 60 LABELS secoc)
