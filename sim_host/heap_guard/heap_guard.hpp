// Heap accounting of an ECU image (the greenwave-ecu process, and tests that run EcuNodes):
// this translation unit replaces the global operator new / delete (all the replaceable forms,
// ISO C++ [new.delete]) and interposes malloc / calloc / realloc / free / aligned_alloc /
// posix_memalign / memalign (glibc manual "Replacing malloc"), forwarding every call to the
// next allocator in the link map (libc's, or the sanitizer's) found by dlsym(RTLD_NEXT).
// While the calling thread is armed (after init) each allocation is counted; the first one is
// named — size, function and a backtrace — so a test fails on it saying where it came from.
// Sanitizer builds keep the sanitizer's allocator and count through its allocation hook
// (__sanitizer_install_malloc_and_free_hooks) instead: the same counts, named "allocation".
// Linked only into executables (a replacement must be in the program); one copy per program.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gw::sim::heap_guard {

// Starts counting allocations made by the calling thread (e.g. after the ECU's init). The
// first counted one is also written to stderr at once, with its backtrace, unless
// `report_on_stderr` is false: for a caller that reports it itself (the host, in
// bus_report.json), where the allocation of a failure that ends the run (its message) must not
// print a backtrace that reads like a crash.
void arm(bool report_on_stderr = true);
// Stops counting on the calling thread (e.g. around host-side work in a test).
void disarm();
bool armed();
// Allocations (new, malloc, calloc, realloc, aligned forms) made by armed threads since the
// program started, and the bytes they asked for.
std::uint64_t allocations();
std::uint64_t bytes();
// The first counted allocation: "malloc(64)" and its backtrace, one frame a line
// (function names need the program linked with -rdynamic). Empty while none was counted.
std::string first_allocation();
// Resets the counters and the first allocation (tests).
void reset();

}  // namespace gw::sim::heap_guard
