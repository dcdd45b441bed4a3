// Instructions of single controller ticks on the Cortex-M7, under QEMU's instruction counting
// (qemu-system-arm -M mps2-an500 -icount shift=0: 1 ns of virtual time per instruction): SysTick
// times each tick of the golden demo (compiled in, tests/tools/demo_table.py), calibrated on a
// loop of known length, and the image prints the first tick, the second and the last, and the
// update ticks' range. It fails when the most is more than 10 % above the committed baseline
// (BBIP_M7_TICK_BASELINE, tests/golden/tick_instructions.txt). docs/performance.md has what it
// predicts for a 600 MHz M7.
#include <cstdint>
#include <cstring>

#include "bbip/hal/cortex_m/semihosting.hpp"
#include "bbip/hal/cortex_m/systick.hpp"
#include "golden_demo.hpp"
#include "golden_hash.hpp"

namespace {

namespace sh = bbip::hal::semihosting;
namespace st = bbip::hal::systick;
namespace demo = bbip::test::demo;

float g_values[demo::kRows * demo::kColumns];
#ifndef BBIP_M7_TICKS
#define BBIP_M7_TICKS demo::kRows
#endif
constexpr int kTicks = BBIP_M7_TICKS < demo::kRows ? BBIP_M7_TICKS : demo::kRows;

void put_number(std::uint64_t v) {
  char s[24];
  int i = 23;
  s[i] = '\0';
  do {
    s[--i] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v > 0 && i > 0);
  sh::write(s + i);
}

// A loop of exactly 2 x n instructions (subs, bne), timed: instructions per SysTick count.
__attribute__((noinline)) std::uint32_t loop_counts(std::uint32_t n) {
  const std::uint32_t t0 = st::now();
  __asm__ volatile(
      "1:\n\t"
      "subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(n)
      :
      : "cc");
  return st::elapsed(t0, st::now());
}

}  // namespace

extern "C" int image_main() {
  std::memcpy(g_values, demo::kBits, sizeof g_values);
  bbip::fw::DefaultController& c = bbip::fw::default_controller();
  if (c.init(bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize, {}) !=
      bbip::blob::Status::kOk) {
    sh::write("tick_instructions_image: the default model does not load\n");
    return 1;
  }
  st::start();
  constexpr std::uint32_t kLoop = 1000000;
  const std::uint32_t loop = loop_counts(kLoop);
  if (loop == 0) {
    sh::write("tick_instructions_image: SysTick does not count (run QEMU with -icount shift=0)\n");
    return 1;
  }
  // Instructions per count, x1000 (the loop is 2 x kLoop instructions).
  const std::uint64_t per_count_milli = 2ull * kLoop * 1000 / loop;
  const auto& v = c.filter().model();
  int col[bbip::fw::DefaultShape::kMaxObserved];
  for (std::uint32_t i = 0; i < v.dims.observed; ++i) {
    col[i] = 0;
    for (int j = 0; j < demo::kColumns; ++j)
      if (std::strcmp(demo::kNames[j], v.dof_names.at(i)) == 0) col[i] = j;
  }
  bbip::fw::DefaultController::Output out;
  float y[bbip::fw::DefaultShape::kMaxObserved];
  std::uint64_t lo = ~0ull, hi = 0, first = 0, second = 0, last = 0;
  for (int k = 0; k < kTicks; ++k) {
    for (int i = 0; i < bbip::fw::DefaultShape::kMaxObserved; ++i)
      y[i] = g_values[k * demo::kColumns + col[i]];
    const std::uint32_t t0 = st::now();
    const bbip::fw::TickStatus s = bbip::fw::default_controller_tick(y, &out);
    const std::uint64_t n = st::elapsed(t0, st::now()) * per_count_milli / 1000;
    if (s != bbip::fw::TickStatus::kUpdated) {
      sh::write("tick_instructions_image: a tick did not update\n");
      return 1;
    }
    if (k == 0) first = n;
    if (k == 1) second = n;
    last = n;
    if (k > 0 && n < lo) lo = n;
    if (k > 0 && n > hi) hi = n;
  }
  sh::write("cortex-m7 instructions per tick (QEMU icount, ");
  put_number(per_count_milli);
  sh::write("/1000 per SysTick count): first ");
  put_number(first);
  sh::write(", second ");
  put_number(second);
  sh::write(", last ");
  put_number(last);
  sh::write("; update ticks 2..");
  put_number(static_cast<std::uint64_t>(kTicks));
  sh::write(": ");
  put_number(lo);
  sh::write(" .. ");
  put_number(hi);
  sh::write("\n");
  constexpr std::uint64_t kBaseline = BBIP_M7_TICK_BASELINE;
  sh::write("baseline ");
  put_number(kBaseline);
  if (hi * 10 > kBaseline * 11) {
    sh::write(": FAIL, the most is more than 10 % above it\n");
    return 1;
  }
  sh::write(": within 10 %\n");
  return 0;
}
