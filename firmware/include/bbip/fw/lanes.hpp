// The target's SIMD width for the filter's vectorised loops (docs/performance.md).
//
// Lanes<Scalar>::V is a GCC/Clang vector of Scalar as wide as the target's SIMD registers
// (16 bytes with SSE2 or NEON, 32 with AVX, 64 with AVX-512F), or Scalar itself on a target
// without them (Cortex-M7). Its arithmetic is element-wise IEEE 754 (and with -ffp-contract=off
// never fused), so a loop that runs the same scalar operations in the same order in each lane
// gives the same bits at every width: the width changes how many members or state entries go
// at once, never the order of any sum (DESIGN.md section 8).
#pragma once

#include <cstddef>
#include <cstring>
#include <utility>

namespace bbip::fw {

#if defined(__AVX512F__)
inline constexpr int kSimdBytes = 64;
#elif defined(__AVX__)
inline constexpr int kSimdBytes = 32;
#elif defined(__SSE2__) || defined(__ARM_NEON)
inline constexpr int kSimdBytes = 16;
#else
inline constexpr int kSimdBytes = 0;  // no SIMD: one lane, Scalar itself
#endif

// The alignment of the arrays that loops read and write a vector at a time (their rows padded to
// whole vectors): a whole vector, so that no access straddles two cache lines. Unaligned by 16
// bytes, the 64-byte vectors of the widest x86-64 build took the paper-scale tick 12 % longer
// (docs/performance.md, "Speed").
template <typename Scalar>
inline constexpr std::size_t kVectorAlign = kSimdBytes > static_cast<int>(alignof(Scalar))
                                                ? kSimdBytes
                                                : alignof(Scalar);

// Before a loop over vectors whose body is short: unrolled twice where there are vectors (fewer
// loop instructions per vector, measured on x86-64), as written without them (unrolled, the
// Cortex-M7's tick took 5 % more instructions).
#if defined(__SSE2__) || defined(__ARM_NEON)
#define BBIP_UNROLL_VECTORS _Pragma("GCC unroll 2")
#else
#define BBIP_UNROLL_VECTORS
#endif

template <typename Scalar, int Bytes = kSimdBytes>
struct Lanes {
  typedef Scalar V __attribute__((vector_size(Bytes)));
  static constexpr int kCount = Bytes / static_cast<int>(sizeof(Scalar));

  static V load(const Scalar* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void store(Scalar* p, V v) { std::memcpy(p, &v, sizeof v); }
  static V splat(Scalar s) { return splat(s, std::make_integer_sequence<int, kCount>{}); }
  // n rounded up to whole vectors: the row length of arrays that loops read a vector at a time.
  static constexpr int padded(int n) { return (n + kCount - 1) / kCount * kCount; }

 private:
  template <int... I>
  static V splat(Scalar s, std::integer_sequence<int, I...>) {
    return V{(static_cast<void>(I), s)...};  // {s, s, ..., s}: one broadcast
  }
};

template <typename Scalar>
struct Lanes<Scalar, 0> {
  using V = Scalar;
  static constexpr int kCount = 1;

  static V load(const Scalar* p) { return *p; }
  static void store(Scalar* p, V v) { *p = v; }
  static V splat(Scalar s) { return s; }
  static constexpr int padded(int n) { return n; }
};

}  // namespace bbip::fw
