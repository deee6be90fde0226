# Bad input and interruption: docs/errors.md row by row, and "nothing lost" on SIGINT,
# SIGTERM, an ECU crash and a full disk (ubus runs with greenwave-ecu processes).
add_test(NAME errors.table
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_errors_md.py --bin-dir ${PROJECT_BINARY_DIR}
          --src ${PROJECT_SOURCE_DIR})
set_tests_properties(errors.table PROPERTIES TIMEOUT 600 LABELS errors)
foreach(c sigint sigterm ecu_crash disk_full)
  add_test(NAME errors.nothing_lost.${c}
    COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interruption_test.py --bin-dir ${PROJECT_BINARY_DIR}
            --case ${c})
  set_tests_properties(errors.nothing_lost.${c} PROPERTIES TIMEOUT 400 LABELS errors)
endforeach()
gw_test(outputs_test SOURCES outputs_test.cpp DEPS gw_cli nlohmann_json::nlohmann_json fmt::fmt)
gw_test(staged_folder_test SOURCES staged_folder_test.cpp DEPS gw_results fmt::fmt)
# A results folder replaced whole or not at all: a refused, a failed and a killed run leave an
# earlier result byte-identical; a 5-vehicle run into a 20-vehicle folder leaves no stale file.
foreach(c refused failed sigterm stale)
  add_test(NAME errors.results_folder.${c}
    COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/results_folder_test.py --bin-dir ${PROJECT_BINARY_DIR}
            --case ${c})
  set_tests_properties(errors.results_folder.${c} PROPERTIES TIMEOUT 400 LABELS errors)
endforeach()
