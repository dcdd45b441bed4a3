// Proof of "no heap after init": strong replacements of every C allocator (malloc, calloc,
// realloc, aligned_alloc, posix_memalign, memalign, valloc, pvalloc) and every operator new
// (plain, array, nothrow, aligned) in this test binary count allocations (DESIGN.md section 5:
// --wrap=malloc misses libstdc++'s own calls in a dynamic link; EIGEN_RUNTIME_NO_MALLOC is silent
// under NDEBUG).
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "bbip/fw/collision.hpp"
#include "bbip/fw/controller.hpp"
#include "bbip/fw/safety_gate.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

// This file replaces the allocators and calls each of them: manual memory management is its point.
// NOLINTBEGIN(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)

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

namespace {

using Dims = bbip::model::hug_default::Dims;
using Filter = bbip::fw::Controller<bbip::fw::ExactShape<Dims>, float>;

// Static storage, as on the board.
Filter g_filter;

int* volatile g_sink_new = nullptr;
void* volatile g_sink_malloc = nullptr;

struct alignas(64) OverAligned {
  float v[16];
};
OverAligned* volatile g_sink_aligned = nullptr;
OverAligned* volatile g_sink_aligned_array = nullptr;

// Each allocator once, counted one by one: a replacement that is not linked in (or an allocator
// that bypasses them) leaves its count at 0.
TEST(NoHeap, TheCounterSeesEveryAllocator) {
  // Through volatile sinks, so the compiler cannot elide the pairs.
  const auto counted = [](auto&& allocate) {
    g_allocations = 0;
    g_counting = true;
    allocate();
    g_counting = false;
    return g_allocations.load();
  };
  EXPECT_EQ(counted([] { g_sink_new = new int(3); }), 1) << "operator new";
  delete g_sink_new;
  EXPECT_EQ(counted([] { g_sink_new = new int[4]; }), 1) << "operator new[]";
  delete[] g_sink_new;
  EXPECT_EQ(counted([] { g_sink_new = new (std::nothrow) int(3); }), 1) << "nothrow new";
  delete g_sink_new;
  EXPECT_EQ(counted([] { g_sink_aligned = new OverAligned(); }), 1) << "aligned operator new";
  delete g_sink_aligned;
  EXPECT_EQ(counted([] { g_sink_aligned_array = new OverAligned[3]; }), 1) << "aligned new[]";
  delete[] g_sink_aligned_array;
  EXPECT_EQ(counted([] { g_sink_aligned = new (std::nothrow) OverAligned(); }), 1)
      << "aligned nothrow new";
  delete g_sink_aligned;
  EXPECT_EQ(counted([] { g_sink_malloc = std::malloc(10); }), 1) << "malloc";
  std::free(g_sink_malloc);
  EXPECT_EQ(counted([] { g_sink_malloc = std::calloc(2, 10); }), 1) << "calloc";
  EXPECT_EQ(counted([] { g_sink_malloc = std::realloc(g_sink_malloc, 100); }), 1) << "realloc";
  std::free(g_sink_malloc);
  EXPECT_EQ(counted([] { g_sink_malloc = std::aligned_alloc(64, 128); }), 1) << "aligned_alloc";
  std::free(g_sink_malloc);
  EXPECT_EQ(counted([] {
              void* p = nullptr;
              if (posix_memalign(&p, 64, 100) == 0) g_sink_malloc = p;
            }),
            1)
      << "posix_memalign";
  std::free(g_sink_malloc);
  EXPECT_EQ(counted([] { g_sink_malloc = memalign(64, 100); }), 1) << "memalign";
  std::free(g_sink_malloc);
  EXPECT_EQ(counted([] { g_sink_malloc = valloc(100); }), 1) << "valloc";
  std::free(g_sink_malloc);
  EXPECT_EQ(counted([] { g_sink_malloc = pvalloc(100); }), 1) << "pvalloc";
  std::free(g_sink_malloc);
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
  const auto& g = g_filter.gate().counters();  // every tick went through the safety gate
  EXPECT_EQ(g.passed + g.limited + g.braking + g.held + g.escaping, 10000u);
}

bbip::fw::SafetyGate<bbip::fw::ExactShape<Dims>> g_gate;

TEST(NoHeap, TheGateBrakingAndHoldingAllocatesNothing) {
  // Predictions that jump across the joint ranges every second land in collisions: the gate
  // brakes and holds, and resumes, with no allocation.
  static float workspace[Dims::kObserved * Dims::kObserved];
  bbip::blob::ModelView v;
  ASSERT_EQ(bbip::blob::verify(bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize,
                               nullptr, workspace, sizeof workspace / sizeof workspace[0], &v),
            bbip::blob::Status::kOk);
  ASSERT_TRUE(v.has_safety());
  g_gate.configure(v, v.tick_rate_hz);
  float pred[Dims::kControlled] = {};
  const float y[Dims::kObserved] = {0.7f, 0.0f, 0.9f, 0.5f, -0.2f, 0.2f, 0.5f, 0.2f, 0.2f};
  bbip::fw::GateOutput<bbip::fw::ExactShape<Dims>> out;
  std::uint32_t state = 12345;
  g_allocations = 0;
  g_counting = true;
  for (int t = 0; t < 4000; ++t) {
    if (t % 120 == 0) {
      for (float& p : pred) {
        state = state * 1664525u + 1013904223u;  // a fixed LCG: the same jumps every run
        p = -2.0f + 4.0f * static_cast<float>(state >> 8) / 16777216.0f;
      }
    }
    (void)g_gate.step(pred, y, &out);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in 4000 gate steps";
  EXPECT_GT(g_gate.counters().braking + g_gate.counters().held, 0u);
  EXPECT_GT(g_gate.counters().limited + g_gate.counters().escaping, 0u);  // and it moves again
}

TEST(NoHeap, CapsuleChecksAllocateNothing) {
  // The safety gate's libccd path (ccdGJKIntersect through fw::check_capsules): libccd is a shared
  // library, so its calls to malloc reach the counting replacement above too.
  const bbip::fw::PlacedCapsule a{{0, 0, 0}, {1, 0, 0}, 0.03};
  const bbip::fw::PlacedCapsule near{{0.5, -1, 0.05}, {0.5, 1, 0.05}, 0.03};
  const bbip::fw::PlacedCapsule far{{0, 0.2, 0}, {1, 0.2, 0}, 0.03};
  int collisions = 0;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 1000; ++i) {
    collisions +=
        bbip::fw::check_capsules(a, near, 0.02, 64) == bbip::fw::PairCheck::kCollision ? 1 : 0;
    collisions +=
        bbip::fw::check_capsules(a, far, 0.02, 64) == bbip::fw::PairCheck::kCollision ? 1 : 0;
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "heap allocations in 2000 capsule checks";
  EXPECT_EQ(collisions, 1000);
}

}  // namespace
// NOLINTEND(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
