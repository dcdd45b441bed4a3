// Proof of "no heap after init": counting_allocator.cpp replaces every C allocator and every
// operator new in this test binary and counts the allocations.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>
#include <memory>
#include <new>

#include "bbip/fw/collision.hpp"
#include "bbip/fw/controller.hpp"
#include "bbip/fw/safety_gate.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "counting_allocator.hpp"

// This file calls each allocator: manual memory management is its point.
// NOLINTBEGIN(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)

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
    bbip::test::reset_allocations();
    bbip::test::count_allocations(true);
    allocate();
    bbip::test::count_allocations(false);
    return bbip::test::allocations();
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
  bbip::test::reset_allocations();
  bbip::test::count_allocations(true);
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
  bbip::test::count_allocations(false);
  EXPECT_EQ(bbip::test::allocations(), 0) << "heap allocations during 10000 ticks";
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
  bbip::test::reset_allocations();
  bbip::test::count_allocations(true);
  for (int t = 0; t < 4000; ++t) {
    if (t % 120 == 0) {
      for (float& p : pred) {
        state = state * 1664525u + 1013904223u;  // a fixed LCG: the same jumps every run
        p = -2.0f + 4.0f * static_cast<float>(state >> 8) / 16777216.0f;
      }
    }
    (void)g_gate.step(pred, y, &out);
  }
  bbip::test::count_allocations(false);
  EXPECT_EQ(bbip::test::allocations(), 0) << "heap allocations in 4000 gate steps";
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
  bbip::test::reset_allocations();
  bbip::test::count_allocations(true);
  for (int i = 0; i < 1000; ++i) {
    collisions +=
        bbip::fw::check_capsules(a, near, 0.02, 64) == bbip::fw::PairCheck::kCollision ? 1 : 0;
    collisions +=
        bbip::fw::check_capsules(a, far, 0.02, 64) == bbip::fw::PairCheck::kCollision ? 1 : 0;
  }
  bbip::test::count_allocations(false);
  EXPECT_EQ(bbip::test::allocations(), 0) << "heap allocations in 2000 capsule checks";
  EXPECT_EQ(collisions, 1000);
}

}  // namespace
// NOLINTEND(cppcoreguidelines-no-malloc,cppcoreguidelines-owning-memory)
