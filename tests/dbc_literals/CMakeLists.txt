# No number of the DBC retyped by hand in firmware/ or sim_host/ (generated limits instead).
add_test(NAME dbc_literals
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc_literals.py ${PROJECT_SOURCE_DIR})
# The checker itself finds a retyped limit (a fixture tree with one).
add_test(NAME dbc_literals_finds_retyped
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_dbc_literals.py ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/retyped)
set_tests_properties(dbc_literals_finds_retyped PROPERTIES
  PASS_REGULAR_EXPRESSION "retyped.cpp:2: error: literal 40.95 is the DBC's .*Speed max")
