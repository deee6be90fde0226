#include "sim_host/heap_guard/heap_guard.hpp"

#include <dlfcn.h>
#include <execinfo.h>
#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#if defined(GW_HEAP_GUARD_SANITIZED)
// compiler-rt sanitizer/allocator_interface.h (GCC does not install the header).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {

#if !defined(GW_HEAP_GUARD_SANITIZED)
using MallocFn = void* (*)(std::size_t);
using CallocFn = void* (*)(std::size_t, std::size_t);
using ReallocFn = void* (*)(void*, std::size_t);
using FreeFn = void (*)(void*);
using AlignedAllocFn = void* (*)(std::size_t, std::size_t);
using PosixMemalignFn = int (*)(void**, std::size_t, std::size_t);

MallocFn next_malloc = nullptr;
CallocFn next_calloc = nullptr;
ReallocFn next_realloc = nullptr;
FreeFn next_free = nullptr;
AlignedAllocFn next_aligned_alloc = nullptr;
AlignedAllocFn next_memalign = nullptr;
PosixMemalignFn next_posix_memalign = nullptr;

// dlsym may allocate (its error buffer) before the next allocator is known: those few early
// requests come from this arena and are never freed to the real allocator.
alignas(std::max_align_t) unsigned char g_boot_arena[16 * 1024];
std::size_t g_boot_used = 0;
bool g_resolving = false;

bool in_boot_arena(const void* p) {
  const auto* c = static_cast<const unsigned char*>(p);
  return c >= g_boot_arena && c < g_boot_arena + sizeof(g_boot_arena);
}

void* boot_alloc(std::size_t n) {
  const std::size_t a = alignof(std::max_align_t);
  const std::size_t off = (g_boot_used + a - 1) / a * a;
  if (off + n > sizeof(g_boot_arena)) return nullptr;
  g_boot_used = off + n;
  return g_boot_arena + off;
}

void resolve() {
  if (next_malloc != nullptr || g_resolving) return;
  g_resolving = true;
  next_calloc = reinterpret_cast<CallocFn>(dlsym(RTLD_NEXT, "calloc"));
  next_realloc = reinterpret_cast<ReallocFn>(dlsym(RTLD_NEXT, "realloc"));
  next_free = reinterpret_cast<FreeFn>(dlsym(RTLD_NEXT, "free"));
  next_aligned_alloc = reinterpret_cast<AlignedAllocFn>(dlsym(RTLD_NEXT, "aligned_alloc"));
  next_memalign = reinterpret_cast<AlignedAllocFn>(dlsym(RTLD_NEXT, "memalign"));
  next_posix_memalign = reinterpret_cast<PosixMemalignFn>(dlsym(RTLD_NEXT, "posix_memalign"));
  next_malloc = reinterpret_cast<MallocFn>(dlsym(RTLD_NEXT, "malloc"));
  g_resolving = false;
  if (next_malloc == nullptr || next_free == nullptr) {
    static const char msg[] = "heap_guard: dlsym(RTLD_NEXT, malloc/free) failed\n";
    (void)!write(2, msg, sizeof(msg) - 1);
    std::abort();
  }
}

#endif  // !GW_HEAP_GUARD_SANITIZED

thread_local bool t_armed = false;
thread_local bool t_report = true;    // the first counted allocation also goes to stderr
thread_local bool t_in_hook = false;  // backtrace() itself may allocate: not counted
std::atomic<std::uint64_t> g_allocs{0};
std::atomic<std::uint64_t> g_bytes{0};

// The first counted allocation, written once without allocating.
std::atomic<bool> g_first_taken{false};
std::atomic<bool> g_first_ready{false};
char g_first_what[64] = {};
void* g_first_frames[32] = {};
int g_first_depth = 0;

void count(const char* what, std::size_t n) {
  if (!t_armed || t_in_hook) return;
  t_in_hook = true;
  g_allocs.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(n, std::memory_order_relaxed);
  bool expected = false;
  if (g_first_taken.compare_exchange_strong(expected, true)) {
    std::snprintf(g_first_what, sizeof(g_first_what), "%s(%zu)", what, n);
    g_first_depth = backtrace(g_first_frames, 32);
    g_first_ready.store(true);
    // Also at once on stderr, without allocating: the process may not live to report it.
    if (t_report) {
      static const char head[] = "heap_guard: allocation after init: ";
      (void)!write(2, head, sizeof(head) - 1);
      (void)!write(2, g_first_what, std::strlen(g_first_what));
      (void)!write(2, "\n", 1);
      backtrace_symbols_fd(g_first_frames, g_first_depth, 2);
    }
  }
  t_in_hook = false;
}

#if defined(GW_HEAP_GUARD_SANITIZED)
// Sanitizer builds: the sanitizer runtime owns malloc and operator new; it calls this hook for
// every allocation it makes for the program (sanitizer/allocator_interface.h).
extern "C" void gw_heap_guard_malloc_hook(const volatile void*, std::size_t n) { count("allocation", n); }
extern "C" void gw_heap_guard_free_hook(const volatile void*) {}
struct InstallHook {
  InstallHook() {
    // Both hooks are required (the runtime refuses a null one).
    if (__sanitizer_install_malloc_and_free_hooks(gw_heap_guard_malloc_hook, gw_heap_guard_free_hook) == 0) {
      static const char msg[] = "heap_guard: the sanitizer refused the allocation hooks\n";
      (void)!write(2, msg, sizeof(msg) - 1);
      std::abort();
    }
  }
} g_install_hook;
#else
void* do_malloc(std::size_t n) {
  resolve();
  if (next_malloc == nullptr) return boot_alloc(n);
  return next_malloc(n);
}

void do_free(void* p) {
  if (p == nullptr || in_boot_arena(p)) return;
  resolve();
  next_free(p);
}

// operator new: the standard's loop (ISO C++ [new.delete.single]): retry through the
// new_handler, throw bad_alloc when there is none.
void* new_impl(std::size_t n, const char* what) {
  count(what, n);
  if (n == 0) n = 1;
  for (;;) {
    if (void* p = do_malloc(n)) return p;
    std::new_handler h = std::get_new_handler();
    if (h == nullptr) throw std::bad_alloc();
    h();
  }
}

void* new_aligned_impl(std::size_t n, std::align_val_t al, const char* what) {
  count(what, n);
  if (n == 0) n = 1;
  resolve();
  const auto a = static_cast<std::size_t>(al);
  for (;;) {
    void* p = nullptr;
    if (next_posix_memalign(&p, a < sizeof(void*) ? sizeof(void*) : a, n) == 0) return p;
    std::new_handler h = std::get_new_handler();
    if (h == nullptr) throw std::bad_alloc();
    h();
  }
}

#endif  // GW_HEAP_GUARD_SANITIZED

}  // namespace

namespace gw::sim::heap_guard {

void arm(bool report_on_stderr) {
  // backtrace() loads libgcc's unwinder on first use (an allocation): do it now, unarmed.
  void* frames[2];
  (void)backtrace(frames, 2);
  t_report = report_on_stderr;
  t_armed = true;
}
void disarm() { t_armed = false; }
bool armed() { return t_armed; }
std::uint64_t allocations() { return g_allocs.load(); }
std::uint64_t bytes() { return g_bytes.load(); }

std::string first_allocation() {
  if (!g_first_ready.load()) return {};
  const bool was = t_armed;
  t_armed = false;  // building the text allocates
  std::string s = g_first_what;
  char** syms = backtrace_symbols(g_first_frames, g_first_depth);
  for (int i = 0; i < g_first_depth; ++i) {
    s += "\n  ";
    s += syms != nullptr ? syms[i] : "?";
  }
  std::free(syms);
  t_armed = was;
  return s;
}

void reset() {
  g_allocs.store(0);
  g_bytes.store(0);
  g_first_ready.store(false);
  g_first_depth = 0;
  g_first_what[0] = '\0';
  g_first_taken.store(false);
}

}  // namespace gw::sim::heap_guard

#if !defined(GW_HEAP_GUARD_SANITIZED)
// ---- C allocator interposition (glibc: a program may define these; all are forwarded) ----
extern "C" {

void* malloc(std::size_t n) {
  count("malloc", n);
  return do_malloc(n);
}

void free(void* p) { do_free(p); }

void* calloc(std::size_t k, std::size_t n) {
  count("calloc", k * n);
  if (next_calloc == nullptr) {
    resolve();
    if (next_calloc == nullptr) {  // inside dlsym: zeroed boot memory
      if (n != 0 && k > static_cast<std::size_t>(-1) / n) return nullptr;
      return boot_alloc(k * n);
    }
  }
  return next_calloc(k, n);
}

void* realloc(void* p, std::size_t n) {
  count("realloc", n);
  if (p != nullptr && in_boot_arena(p)) {
    void* q = do_malloc(n);
    if (q != nullptr) {
      const auto* c = static_cast<const unsigned char*>(p);
      const std::size_t avail = static_cast<std::size_t>(g_boot_arena + sizeof(g_boot_arena) - c);
      std::memcpy(q, p, n < avail ? n : avail);
    }
    return q;
  }
  resolve();
  return next_realloc(p, n);
}

void* aligned_alloc(std::size_t a, std::size_t n) {
  count("aligned_alloc", n);
  resolve();
  return next_aligned_alloc(a, n);
}

void* memalign(std::size_t a, std::size_t n) {
  count("memalign", n);
  resolve();
  return next_memalign(a, n);
}

int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count("posix_memalign", n);
  resolve();
  return next_posix_memalign(out, a, n);
}

}  // extern "C"

// ---- replaceable global operator new / delete (ISO C++ [new.delete]) ----
void* operator new(std::size_t n) { return new_impl(n, "operator new"); }
void* operator new[](std::size_t n) { return new_impl(n, "operator new[]"); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return new_impl(n, "operator new(nothrow)");
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return new_impl(n, "operator new[](nothrow)");
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return new_aligned_impl(n, a, "operator new(aligned)"); }
void* operator new[](std::size_t n, std::align_val_t a) { return new_aligned_impl(n, a, "operator new[](aligned)"); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return new_aligned_impl(n, a, "operator new(aligned, nothrow)");
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return new_aligned_impl(n, a, "operator new[](aligned, nothrow)");
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { do_free(p); }
void operator delete[](void* p) noexcept { do_free(p); }
void operator delete(void* p, std::size_t) noexcept { do_free(p); }
void operator delete[](void* p, std::size_t) noexcept { do_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { do_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { do_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { do_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { do_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { do_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { do_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { do_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { do_free(p); }
#endif  // !GW_HEAP_GUARD_SANITIZED
