// The soak (issue 25): the firmware's controller runs hug after hug on the simulated clock, as
// the board runs it (board_app.hpp): a hug starts from a reset where the arms are; when the person
// leaves, the mocap timeout's 30 ticks predict on, then the hold's 2 s brake the arms to rest, and
// the next person's hug starts from a reset again. The hugs loop: the golden switching demo and a
// held-out person's three classes and two switches. BBIP_SOAK_TICKS ticks (20,000 in CI; the
// full soak, 1,000,000 ticks, 2.3 hours at 120 Hz, is docs/robustness.md's command). Checked:
// - every output finite, no state fault;
// - no heap allocation from the first hug to the last (counting_allocator.cpp);
// - no drift: a reset re-seeds, so every pass over the hugs gives the same bits, outputs and
//   the ensemble at each hug's end, as the second pass (the first starts from the arms at init);
// - constant work: the median update tick's instructions in the last pass are the second
//   pass's (the CPU's counter, where the kernel gives it).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "../bench/cpu_counter.hpp"
#include "bbip/fw/controller.hpp"
#include "bbip/model/hug_default/model_dims.hpp"
#include "counting_allocator.hpp"
#include "test_hugs.hpp"

namespace {

namespace m = bbip::model::hug_default;
using Ctrl = bbip::fw::Controller<bbip::fw::ExactShape<m::Dims>, float>;
using bbip::fw::TickStatus;
using bbip::test::Hug;
constexpr int kJ = m::Dims::kControlled;
constexpr int kTimeoutTicks = 30;  // the board's mocap timeout, 250 ms
constexpr int kHoldTicks = 240;    // its hold before the interaction ends, 2 s

// Static storage, as on the board.
Ctrl g_ctrl;

std::uint64_t fnv(std::uint64_t h, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i)
    h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

long soak_ticks() {
  const char* s = std::getenv("BBIP_SOAK_TICKS");
  if (s == nullptr) return 20000;
  char* end = nullptr;
  const long n = std::strtol(s, &end, 10);
  EXPECT_TRUE(end != s && *end == '\0' && n > 0) << "BBIP_SOAK_TICKS=" << s;
  return n > 0 ? n : 20000;
}

double median(std::vector<std::uint64_t> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return static_cast<double>(v[v.size() / 2]);
}

TEST(Soak, HugAfterHugStaysFiniteAllocatesNothingAndRepeatsItsBits) {
  const std::vector<Hug> hugs = {
      bbip::test::golden_hug(),
      bbip::test::held_out_hug("held-out left_high", "soak", 0, 0, 0),
      bbip::test::held_out_hug("held-out middle", "soak", 1, 1, 1),
      bbip::test::held_out_hug("held-out right_high", "soak", 2, 2, 2),
      bbip::test::held_out_hug("held-out left_high to right_high", "soak", 3, 0, 2),
      bbip::test::held_out_hug("held-out right_high to middle", "soak", 4, 2, 1)};
  const long total = soak_ticks();
  ASSERT_EQ(g_ctrl.init(m::kBlob, m::kBlobSize, {}), bbip::blob::Status::kOk);
  // Storage for what the soak records, sized before it starts: no allocation inside.
  long per_pass = 0;
  for (const Hug& h : hugs)
    per_pass += static_cast<long>(h.y.size()) + kTimeoutTicks + kHoldTicks;
  const long passes = total / per_pass + 1;
  std::vector<std::uint64_t> hash(static_cast<std::size_t>(passes) * hugs.size(), 0);
  std::vector<std::uint64_t> instr_second, instr_last;
  instr_second.reserve(static_cast<std::size_t>(per_pass));
  instr_last.reserve(static_cast<std::size_t>(per_pass));
  const bbip::test::CpuCounter counter;
  float rest[kJ] = {};
  float q_last[kJ] = {};
  bool have_q = false;
  long ticks = 0, non_finite = 0, complete_passes = 0;
  float spread_min = 1e9f, spread_max = 0;
  Ctrl::Output out;
  const auto t0 = std::chrono::steady_clock::now();
  bbip::test::reset_allocations();
  bbip::test::count_allocations(true);
  for (long pass = 0; pass < passes && ticks < total; ++pass) {
    auto& instr = pass == 1 ? instr_second : instr_last;
    if (pass >= 2) instr_last.clear();  // clear() keeps the capacity
    bool whole = true;
    for (std::size_t i = 0; i < hugs.size() && whole; ++i) {
      const Hug& h = hugs[i];
      std::uint64_t hh = 1469598103934665603ull;
      const auto step = [&](const float* y, bool hold) {
        const std::uint64_t c0 = counter.read_count();
        const TickStatus st = hold ? g_ctrl.tick_hold(rest, &out) : g_ctrl.tick(y, &out);
        const std::uint64_t c1 = counter.read_count();
        if (st == TickStatus::kUpdated && counter.ok()) instr.push_back(c1 - c0);
        bool finite =
            std::isfinite(out.prediction.phase) && std::isfinite(out.prediction.phase_spread);
        for (int j = 0; j < kJ; ++j) {
          const auto u = static_cast<std::size_t>(j);
          finite = finite && std::isfinite(out.prediction.controlled[u]) &&
                   std::isfinite(out.gate.command[u]) && std::isfinite(out.gate.velocity[u]);
        }
        non_finite += finite ? 0 : 1;
        spread_min = std::min(spread_min, out.prediction.phase_spread);
        spread_max = std::max(spread_max, out.prediction.phase_spread);
        hh = fnv(hh, &out, sizeof out);
        ++ticks;
      };
      g_ctrl.reset(have_q ? q_last : nullptr);  // a hug starts where the arms are
      for (std::size_t k = 0; k < h.y.size() && ticks < total; ++k)
        step(h.y[k].data(), false);
      for (int k = 0; k < kTimeoutTicks && ticks < total; ++k)  // the person gone
        step(nullptr, false);
      g_ctrl.begin_hold(rest);
      for (int k = 0; k < kHoldTicks && ticks < total; ++k)
        step(nullptr, true);
      for (int j = 0; j < m::Dims::kMembers; ++j)
        hh = fnv(hh, g_ctrl.filter().member(j), sizeof(float) * m::Dims::kState);
      for (int j = 0; j < kJ; ++j)
        q_last[j] = out.gate.command[static_cast<std::size_t>(j)];
      have_q = true;
      whole = ticks < total || (i + 1 == hugs.size() && ticks == total);
      if (whole) hash[static_cast<std::size_t>(pass) * hugs.size() + i] = hh;
    }
    if (whole) complete_passes = pass + 1;
  }
  bbip::test::count_allocations(false);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long allocations = bbip::test::allocations();

  EXPECT_EQ(ticks, total);
  EXPECT_EQ(allocations, 0) << "heap allocations during the soak";
  EXPECT_EQ(non_finite, 0);
  EXPECT_EQ(g_ctrl.counters().state_faults, 0u);
  EXPECT_EQ(g_ctrl.counters().ticks, static_cast<std::uint32_t>(total));
  EXPECT_GE(spread_min, 0.0f);
  EXPECT_LE(spread_max, 1.0f);
  ASSERT_GE(complete_passes, 3) << "too short a soak to compare passes";
  int differ = 0;
  for (long p = 2; p < complete_passes; ++p)
    for (std::size_t i = 0; i < hugs.size(); ++i)
      differ +=
          hash[static_cast<std::size_t>(p) * hugs.size() + i] != hash[hugs.size() + i] ? 1 : 0;
  EXPECT_EQ(differ, 0) << "hugs whose bits differ from the second pass's";
  const double second = median(instr_second), last = median(instr_last);
  if (counter.ok()) {
    EXPECT_LE(std::abs(last - second), 0.01 * second)
        << "median update tick: " << second << " then " << last << " instructions";
  }
  std::printf(
      "soak: %ld ticks (%.2f h at 120 Hz), %ld whole passes over %zu hugs (%ld ticks a pass), %ld "
      "allocations, %ld "
      "non-finite ticks, %u state faults, phase spread %.4f - %.4f; median update tick %.0f "
      "(second pass) and %.0f (last) instructions%s; %.0f s\n",
      ticks, static_cast<double>(ticks) / 120.0 / 3600.0, complete_passes, hugs.size(), per_pass,
      allocations, non_finite, g_ctrl.counters().state_faults, static_cast<double>(spread_min),
      static_cast<double>(spread_max), second, last, counter.ok() ? "" : " (no CPU counter here)",
      seconds);
}

}  // namespace
