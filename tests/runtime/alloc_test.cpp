// Proof of "no heap after init": strong replacements of malloc/calloc/realloc and every
// operator new in this test binary count allocations (DESIGN.md section 5: --wrap=malloc misses
// libstdc++'s own calls in a dynamic link; EIGEN_RUNTIME_NO_MALLOC is silent under NDEBUG).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "bbip/blended_filter.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void note() {
  if (g_counting.load(std::memory_order_relaxed))
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
using MallocFn = void* (*)(std::size_t);
using CallocFn = void* (*)(std::size_t, std::size_t);
using ReallocFn = void* (*)(void*, std::size_t);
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

namespace {

using Dims = bbip::model::hug_default::Dims;
using Filter = bbip::fw::BlendedFilter<Dims, float>;

// Static storage, as on the board.
Filter g_filter;

int* volatile g_sink_new = nullptr;
void* volatile g_sink_malloc = nullptr;

TEST(NoHeap, TheCounterSeesAllocations) {
  // Through volatile sinks, so the compiler cannot elide the pairs.
  g_allocations = 0;
  g_counting = true;
  g_sink_new = new int(3);
  g_sink_malloc = std::malloc(10);
  g_counting = false;
  delete g_sink_new;
  std::free(g_sink_malloc);
  EXPECT_EQ(g_allocations.load(), 2);
}

TEST(NoHeap, TenThousandTicksAfterInitAllocateNothing) {
  ASSERT_EQ(g_filter.init(bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize, {}),
            bbip::blob::Status::kOk);
  float y[Dims::kObserved] = {0.7f, 0.0f, 0.1f, 0.5f, -0.2f, 0.0f, 0.5f, 0.2f, 0.0f};
  Filter::Output out;
  g_allocations = 0;
  g_counting = true;
  for (int t = 0; t < 10000; ++t) {
    // A slow synthetic motion with every kind of tick: updates, missing and rejected frames,
    // and a reset every hug-length.
    y[5] = 0.1f + 0.4f * static_cast<float>(t % 480) / 480.0f;
    const float* obs = (t % 97 == 0) ? nullptr : y;
    if (t % 131 == 0) y[0] = __builtin_nanf("");
    (void)g_filter.tick(obs, &out);
    y[0] = 0.7f;
    if (t % 480 == 479) g_filter.reset();
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations during 10000 ticks";
  EXPECT_EQ(g_filter.counters().ticks, 10000u);
  EXPECT_GT(g_filter.counters().predict_only, 0u);
  EXPECT_GT(g_filter.counters().rejected_non_finite, 0u);
}

}  // namespace
