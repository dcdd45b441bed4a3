// The Cortex-M SysTick timer as a free-running 24-bit down-counter on the processor clock: what
// a test image times a tick with. Under QEMU with -icount shift=0 the clock advances 1 ns per
// instruction, so counts are instructions times a constant
// (tests/firmware/tick_instructions_image.cpp calibrates it on a loop of known length).
#pragma once

#include <cstdint>

namespace bbip::hal::systick {

namespace reg {
inline volatile std::uint32_t* const kCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
inline volatile std::uint32_t* const kRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014u);
inline volatile std::uint32_t* const kCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018u);
}  // namespace reg

// Starts it counting down from 2^24 - 1 on the processor clock, no interrupt.
inline void start() {
  *reg::kCsr = 0;
  *reg::kRvr = 0x00FFFFFFu;
  *reg::kCvr = 0;               // any write clears it
  *reg::kCsr = (1u << 2) | 1u;  // CLKSOURCE = processor, ENABLE
}

inline std::uint32_t now() {
  return *reg::kCvr;
}

// Counts from `before` to `after` (both now() values), for spans under 2^24 counts.
inline std::uint32_t elapsed(std::uint32_t before, std::uint32_t after) {
  return (before - after) & 0x00FFFFFFu;
}

}  // namespace bbip::hal::systick
