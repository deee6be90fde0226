# SLCAN interop on the host: greenwave-trace record/replay and greenwave-ecu on slcan:<pty>
# against python-can's slcan interface (python3-can + python3-serial), joined by pty_relay.py.
add_test(NAME slcan.python_can_interop
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_can_interop.py
          --trace $<TARGET_FILE:greenwave-trace> --ecu $<TARGET_FILE:greenwave-ecu> --src ${PROJECT_SOURCE_DIR}
          --out ${CMAKE_CURRENT_BINARY_DIR}/python_can_interop)
set_tests_properties(slcan.python_can_interop PROPERTIES LABELS slcan TIMEOUT 300)
