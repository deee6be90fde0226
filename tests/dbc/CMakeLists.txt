gw_test(gw_dbc_test SOURCES dbc_bits_test.cpp dbc_bit_runs_test.cpp dbc_roundtrip_test.cpp dbc_range_test.cpp DEPS gw_dbc)
target_compile_definitions(gw_dbc_test PRIVATE
  GW_GENERATED_DBC_HEADER="${PROJECT_BINARY_DIR}/generated/can_dbc/greenwave_dbc.hpp")
gw_test(gw_frame_decoder_test SOURCES frame_decoder_test.cpp frame_decoder_fuzz_test.cpp frame_encoder_test.cpp DEPS gw_can_codec)

# C++ <-> python3-canmatrix cross-check of every message, both directions.
gw_executable(gw_dbc_crosscheck_tool SOURCES dbc_crosscheck_tool.cpp DEPS gw_dbc)
add_test(NAME dbc.canmatrix_crosscheck
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/canmatrix_crosscheck.py
          --tool $<TARGET_FILE:gw_dbc_crosscheck_tool> --dbc ${PROJECT_SOURCE_DIR}/can_dbc/greenwave.dbc)

# A broken DBC fails the generator with file:line: error: ...
add_test(NAME dbc.generator_rejects_bad_dbc
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_dbc.py
          ${PROJECT_SOURCE_DIR}/tools/dbc_codegen/dbc_codegen.py)

gw_test(gw_busload_test SOURCES busload_test.cpp DEPS gw_busload)

gw_benchmark(gw_dbc_codec_benchmark SOURCES codec_benchmark.cpp DEPS gw_can_codec)

# Message families: one struct template and one set of codecs per family (greenwave.dbc and
# the fixture families/families.dbc, whose header is compiled with the firmware warnings and run).
add_test(NAME dbc.generator_families
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/families/run_families_test.py
          ${PROJECT_SOURCE_DIR}/tools/dbc_codegen/dbc_codegen.py ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
