// Strong replacements of every C allocator (malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign, valloc, pvalloc) and every operator new (plain, array, nothrow,
// aligned) that count allocations while counting is on (counting_allocator.hpp). Linked into a
// test binary, they see every allocation of its process (DESIGN.md section 5: --wrap=malloc
// misses libstdc++'s own calls in a dynamic link; EIGEN_RUNTIME_NO_MALLOC is silent under
// NDEBUG).
#include "counting_allocator.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

// This file replaces the allocators: manual memory management is its point.
// NOLINTBEGIN(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

namespace bbip::test {
void count_allocations(bool on) {
  g_counting.store(on);
}
long allocations() {
  return g_allocations.load();
}
void reset_allocations() {
  g_allocations.store(0);
}
}  // namespace bbip::test

namespace {
void note() {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
using MallocFn = void* (*)(std::size_t);
using CallocFn = void* (*)(std::size_t, std::size_t);
using ReallocFn = void* (*)(void*, std::size_t);
using AlignedFn = void* (*)(std::size_t, std::size_t);
using PosixMemalignFn = int (*)(void**, std::size_t, std::size_t);
using PageFn = void* (*)(std::size_t);
template <typename Fn>
Fn next_definition(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}
}  // namespace

void* real_malloc(std::size_t n) {
  static MallocFn real = reinterpret_cast<MallocFn>(dlsym(RTLD_NEXT, "malloc"));
  return real(n);
}

// The C allocator: forward to the next definition (glibc's) after counting.
extern "C" void* malloc(std::size_t n) {
  note();
  return real_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  static CallocFn real = nullptr;
  if (real == nullptr) {
    // dlsym itself may calloc: serve that one call from a static buffer.
    static bool resolving = false;
    alignas(16) static unsigned char early[256];
    if (resolving) return early;
    resolving = true;
    real = reinterpret_cast<CallocFn>(dlsym(RTLD_NEXT, "calloc"));
    resolving = false;
  }
  note();
  return real(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  static ReallocFn real = reinterpret_cast<ReallocFn>(dlsym(RTLD_NEXT, "realloc"));
  note();
  return real(p, n);
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t n) {
  static const auto real = next_definition<AlignedFn>("aligned_alloc");
  note();
  return real(alignment, n);
}
extern "C" int posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  static const auto real = next_definition<PosixMemalignFn>("posix_memalign");
  note();
  return real(p, alignment, n);
}
extern "C" void* memalign(std::size_t alignment, std::size_t n) {
  static const auto real = next_definition<AlignedFn>("memalign");
  note();
  return real(alignment, n);
}
extern "C" void* valloc(std::size_t n) {
  static const auto real = next_definition<PageFn>("valloc");
  note();
  return real(n);
}
extern "C" void* pvalloc(std::size_t n) {
  static const auto real = next_definition<PageFn>("pvalloc");
  note();
  return real(n);
}
void* aligned_new(std::size_t n, std::align_val_t a) noexcept {
  static const auto real = next_definition<AlignedFn>("aligned_alloc");
  note();
  const auto align = static_cast<std::size_t>(a);
  // aligned_alloc wants a size that is a multiple of the alignment.
  return real(align, ((n == 0 ? 1 : n) + align - 1) / align * align);
}
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = aligned_new(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return aligned_new(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return aligned_new(n, a);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void* operator new(std::size_t n) {
  note();
  if (void* p = real_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return real_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

// NOLINTEND(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
