# Heap accounting for ECU images: replaced operator new/delete and interposed malloc family.
# An OBJECT library: the replacements must be linked into the program itself.
add_library(gw_heap_guard OBJECT heap_guard.cpp)
target_include_directories(gw_heap_guard PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(gw_heap_guard PRIVATE ${GW_COMMON_WARNINGS})
target_link_libraries(gw_heap_guard PUBLIC ${CMAKE_DL_LIBS})
# The allocator entry points run before the sanitizer runtime has mapped its shadow memory
# (the sanitizer's own init allocates through them): they must not be instrumented.
target_compile_options(gw_heap_guard PRIVATE -fno-sanitize=all)
# Sanitizer builds: the sanitizer's allocator is kept and reports to the guard by its hook.
if(GREENWAVE_SANITIZE)
  target_compile_definitions(gw_heap_guard PRIVATE GW_HEAP_GUARD_SANITIZED)
endif()
