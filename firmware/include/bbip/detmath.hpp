// Deterministic elementary functions for the firmware.
//
// libm's exp/sin/cos differ in their last bits between glibc and newlib, so every transcendental
// the firmware evaluates goes through these: argument reduction with split constants (Cody-Waite)
// and a fixed Horner evaluation of the Taylor polynomial, in a fixed operation order. With
// -ffp-contract=off (see cmake/BbipCompileOptions.cmake) they give the same bits on x86-64,
// aarch64 and Cortex-M. Only std::floor and std::frexp are used from <cmath>; IEEE 754 defines
// both results exactly.
//
// Accuracy (measured in tests/firmware/detmath_test.cpp against long double libm): double exp,
// sin, cos within 1 ulp and log within 2 ulp on the working domain; float within 3e-7 relative.
// Domain: sin/cos are meant for |x| <= 1e5 (joint angles, phases); beyond that the reduction
// loses accuracy but stays deterministic. Non-finite input gives NaN (exp(-inf) = 0,
// exp(+inf) = +inf).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <immintrin.h>
#elif defined(__aarch64__) && defined(__ARM_NEON)
#include <arm_neon.h>
#endif

namespace bbip::detmath {

namespace detail {

template <typename T>
struct Constants;

template <>
struct Constants<double> {
  // pi/2 split into three parts of 33 significant bits (fdlibm's pio2_1, pio2_2, pio2_2t).
  static constexpr double kPio2Hi = 1.57079632673412561417e+00;
  static constexpr double kPio2Mid = 6.07710050630396597660e-11;
  static constexpr double kPio2Lo = 2.02226624879595063154e-21;
  static constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  // ln 2 split (fdlibm's ln2_hi, ln2_lo).
  static constexpr double kLn2Hi = 6.93147180369123816490e-01;
  static constexpr double kLn2Lo = 1.90821492927058770002e-10;
  static constexpr double kInvLn2 = 1.44269504088896338700e+00;
  static constexpr double kExpOverflow = 709.782712893383973096;
  static constexpr double kExpUnderflow = -745.13321910194110842;
  static constexpr int kSinTerms = 8;   // r^3 ... r^17
  static constexpr int kCosTerms = 9;   // r^2 ... r^18
  static constexpr int kExpTerms = 13;  // r^1 ... r^13
  static constexpr int kLogTerms = 10;  // s^3 ... s^21
};

template <>
struct Constants<float> {
  // pi/2 as 1.5703125 + 4.837512969970703125e-4 + 7.549789954891882e-8 (exact in float).
  static constexpr float kPio2Hi = 1.5703125f;
  static constexpr float kPio2Mid = 4.837512969970703125e-4f;
  static constexpr float kPio2Lo = 7.54978995489188216e-8f;
  static constexpr float kTwoOverPi = 0.636619772367581343f;
  static constexpr float kLn2Hi = 0.693145751953125f;
  static constexpr float kLn2Lo = 1.428606765330187045e-6f;
  static constexpr float kInvLn2 = 1.44269504088896341f;
  static constexpr float kExpOverflow = 88.7228317f;
  static constexpr float kExpUnderflow = -103.972084f;
  static constexpr int kSinTerms = 5;  // r^3 ... r^11
  static constexpr int kCosTerms = 6;  // r^2 ... r^12
  static constexpr int kExpTerms = 8;  // r^1 ... r^8
  static constexpr int kLogTerms = 5;  // s^3 ... s^11
};

// Polynomial coefficients, built at compile time in T itself: n! is exact in T for every n
// used (double: n <= 22, float: n <= 13), so 1/n! is one correctly rounded division and the
// same bits on every target (no long double, whose width differs between targets).
template <typename T, int N>
struct Coefficients {
  T c[N];
};

template <typename T, int N>
consteval Coefficients<T, N> taylor_coefficients(int first, int step, bool alternate) {
  Coefficients<T, N> out{};
  for (int i = 0; i < N; ++i) {
    const int n = first + step * i;
    T f = T(1);
    for (int m = 2; m <= n; ++m)
      f = f * T(m);
    const T sign = (alternate && (i % 2 == 0)) ? T(-1) : T(1);
    out.c[i] = sign * (T(1) / f);
  }
  return out;
}

// A value of the functions below is one T (float or double) or a GCC/Clang vector of them
// (bbip/fw/lanes.hpp): every function is written once over Lane<V>, without branches on the
// value, so each lane of a vector runs exactly the operations of the scalar evaluation and
// gives its bits. Special inputs (NaN, infinities, out of range) are computed through with a
// harmless stand-in and selected at the end: the same work for every argument.
template <typename V, typename = void>
struct Lane {  // one T
  using T = V;
  using I = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;
  using IV = I;
  static V splat(T c) { return c; }
  static IV isplat(I c) { return c; }
  static IV to_int(V v) { return static_cast<I>(v); }  // truncation; v within I's range
  static V to_real(IV i) { return static_cast<T>(i); }
  static IV bits(V v) { return std::bit_cast<I>(v); }
  static V from_bits(IV i) { return std::bit_cast<T>(i); }
  static V sqrt(V v) { return std::sqrt(v); }
};

template <typename V>
struct Lane<V, std::void_t<decltype(std::declval<V>()[0])>> {  // a vector of T
  using T = std::remove_cvref_t<decltype(std::declval<V>()[0])>;
  using I = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;
  typedef I IV __attribute__((vector_size(sizeof(V))));
  static constexpr int kCount = static_cast<int>(sizeof(V) / sizeof(T));
  static V splat(T c) { return fill<V>(c, std::make_integer_sequence<int, kCount>{}); }
  static IV isplat(I c) { return fill<IV>(c, std::make_integer_sequence<int, kCount>{}); }
  static IV to_int(V v) { return __builtin_convertvector(v, IV); }
  static V to_real(IV i) { return __builtin_convertvector(i, V); }
  static IV bits(V v) { return std::bit_cast<IV>(v); }
  static V from_bits(IV i) { return std::bit_cast<V>(i); }
  // The target's vector square root where it has one (correctly rounded, as the scalar's: the
  // same bits); else lane by lane, which GCC keeps scalar, with a test per lane for errno.
  static V sqrt(V v) {
    constexpr bool kF = sizeof(T) == 4;
#if defined(__AVX512F__)
    if constexpr (sizeof(V) == 64) {  // zero-masked with every lane kept: GCC 12 warns about the
                                      // unmasked form's undefined source
      if constexpr (kF)
        return std::bit_cast<V>(_mm512_maskz_sqrt_ps(0xffff, std::bit_cast<__m512>(v)));
      else
        return std::bit_cast<V>(_mm512_maskz_sqrt_pd(0xff, std::bit_cast<__m512d>(v)));
    }
#endif
#if defined(__AVX__)
    if constexpr (sizeof(V) == 32) {
      if constexpr (kF)
        return std::bit_cast<V>(_mm256_sqrt_ps(std::bit_cast<__m256>(v)));
      else
        return std::bit_cast<V>(_mm256_sqrt_pd(std::bit_cast<__m256d>(v)));
    }
#endif
#if defined(__SSE2__)
    if constexpr (sizeof(V) == 16) {
      if constexpr (kF)
        return std::bit_cast<V>(_mm_sqrt_ps(std::bit_cast<__m128>(v)));
      else
        return std::bit_cast<V>(_mm_sqrt_pd(std::bit_cast<__m128d>(v)));
    }
#elif defined(__aarch64__) && defined(__ARM_NEON)
    if constexpr (sizeof(V) == 16) {
      if constexpr (kF)
        return std::bit_cast<V>(vsqrtq_f32(std::bit_cast<float32x4_t>(v)));
      else
        return std::bit_cast<V>(vsqrtq_f64(std::bit_cast<float64x2_t>(v)));
    }
#endif
    for (int i = 0; i < kCount; ++i)
      v[i] = std::sqrt(v[i]);
    return v;
  }

 private:
  template <typename W, typename E, int... K>
  static W fill(E c, std::integer_sequence<int, K...>) {
    return W{(static_cast<void>(K), c)...};
  }
};

// P(x) = c0 + x (c1 + x (c2 + ...)), Horner from the highest term (a fixed operation order).
template <typename V, typename T, int N>
V horner(const Coefficients<T, N>& k, V x) {
  using L = Lane<V>;
  V acc = L::splat(T(0));
  for (int i = N - 1; i >= 0; --i)
    acc = L::splat(k.c[i]) + x * acc;
  return acc;
}

// sin(r) for |r| <= pi/4: r + r^3 * P(r^2).
template <typename V>
V sin_kernel(V r) {
  using T = typename Lane<V>::T;
  constexpr int kN = Constants<T>::kSinTerms;
  static constexpr Coefficients<T, kN> kC = taylor_coefficients<T, kN>(3, 2, true);
  const V r2 = r * r;
  return r + (r * r2) * horner(kC, r2);
}

// cos(r) for |r| <= pi/4: 1 + r^2 * P(r^2).
template <typename V>
V cos_kernel(V r) {
  using T = typename Lane<V>::T;
  constexpr int kN = Constants<T>::kCosTerms;
  static constexpr Coefficients<T, kN> kC = taylor_coefficients<T, kN>(2, 2, true);
  const V r2 = r * r;
  return Lane<V>::splat(T(1)) + r2 * horner(kC, r2);
}

template <typename T>
bool finite(T x) {
  return x == x && x - x == T(0);
}

// floor of |v| < 2^23 (float) or 2^31 (double) as an integer, with the same work for every v:
// the truncation, one down when it was above v.
template <typename V>
typename Lane<V>::IV floor_small(V v) {
  using L = Lane<V>;
  const typename L::IV t = L::to_int(v);
  return t - (L::to_real(t) > v ? L::isplat(1) : L::isplat(0));
}

// std::floor, exactly (the sign of a zero too): below 2^23 (float) or 2^52 (double) in
// magnitude the truncation, one down when it was above v; beyond, v is already integral (or
// not finite).
template <typename V>
V floor(V v) {
  using L = Lane<V>;
  using T = typename L::T;
  const V big = L::splat(sizeof(T) == 4 ? T(8388608.0) : T(4503599627370496.0));
  const V zero = L::splat(T(0));
  const auto small = (v < zero ? zero - v : v) < big;
  const V in = small ? v : zero;
  const V t = L::to_real(L::to_int(in));
  V f = t > in ? t - L::splat(T(1)) : t;
  f = f == zero ? in * zero : f;  // floor(-0) = -0, floor(0.5) = +0
  return small ? f : v;
}

// 2^n from its bits, for n in the normal range (-126..127 float, -1022..1023 double).
template <typename V>
V pow2(typename Lane<V>::IV n) {
  using L = Lane<V>;
  constexpr int kMantissa = sizeof(typename L::T) == 4 ? 23 : 52;
  constexpr int kBias = sizeof(typename L::T) == 4 ? 127 : 1023;
  return L::from_bits((n + L::isplat(kBias)) << kMantissa);
}

// x = k * pi/2 + r with |r| <= ~pi/4 for finite x (0 stands in for the rest); k mod 4 in
// quadrant.
template <typename V>
V reduce_half_pi(V x, typename Lane<V>::IV& quadrant) {
  using L = Lane<V>;
  using T = typename L::T;
  using C = Constants<T>;
  const V xin = ((x == x) & (x - x == L::splat(T(0)))) ? x : L::splat(T(0));
  const V k = floor(xin * L::splat(C::kTwoOverPi) + L::splat(T(0.5)));
  const V r =
      ((xin - k * L::splat(C::kPio2Hi)) - k * L::splat(C::kPio2Mid)) - k * L::splat(C::kPio2Lo);
  // k is integral (exact in T on the documented domain); k mod 4 picks the quadrant.
  const V k4 = k - L::splat(T(4)) * floor(k * L::splat(T(0.25)));
  quadrant = L::to_int(k4);
  return r;
}

// sin of k pi/2 + r by quadrant, from both kernels: sin r, cos r, -sin r, -cos r.
template <typename V>
V by_quadrant(V sin_r, V cos_r, typename Lane<V>::IV quadrant) {
  using L = Lane<V>;
  const V base = (quadrant & L::isplat(1)) != L::isplat(0) ? cos_r : sin_r;
  return (quadrant & L::isplat(2)) != L::isplat(0) ? -base : base;
}

}  // namespace detail

// sin x and cos x = sin(x + pi/2) from one reduction: the same reduced argument, the quadrant
// and the next one. Non-finite x gives NaN.
template <typename V>
void sincos(V x, V* sin_out, V* cos_out) {
  using L = detail::Lane<V>;
  using T = typename L::T;
  typename L::IV q{};
  const V r = detail::reduce_half_pi(x, q);
  const V sk = detail::sin_kernel(r);
  const V ck = detail::cos_kernel(r);
  const auto ok = (x == x) & (x - x == L::splat(T(0)));
  const V nan = L::splat(std::numeric_limits<T>::quiet_NaN());
  *sin_out = ok ? detail::by_quadrant(sk, ck, q) : nan;
  *cos_out = ok ? detail::by_quadrant(sk, ck, q + L::isplat(1)) : nan;
}

template <typename V>
V sin(V x) {
  V s, c;
  sincos(x, &s, &c);
  return s;
}

template <typename V>
V cos(V x) {
  V s, c;
  sincos(x, &s, &c);
  return c;
}

// exp does the same work for every argument (constant work per tick, docs/performance.md):
// the argument is clamped into the representable range, the whole evaluation runs, and only then
// is an argument beyond the range given 0 or +inf (NaN itself). 2^k is applied as two exact
// powers of two (k/2 and the rest), so the result is e_r 2^k rounded once, as ldexp gives it
// (IEEE 754), and subnormal results round the same on every target.
template <typename V>
V exp(V x) {
  using L = detail::Lane<V>;
  using T = typename L::T;
  using C = detail::Constants<T>;
  const V lo = L::splat(C::kExpUnderflow), hi = L::splat(C::kExpOverflow);
  const V xc = x < lo ? lo : (x > hi ? hi : (x == x ? x : L::splat(T(0))));
  const typename L::IV k = detail::floor_small(xc * L::splat(C::kInvLn2) + L::splat(T(0.5)));
  const V kf = L::to_real(k);
  const V r = (xc - kf * L::splat(C::kLn2Hi)) - kf * L::splat(C::kLn2Lo);
  static constexpr detail::Coefficients<T, C::kExpTerms> kC =
      detail::taylor_coefficients<T, C::kExpTerms>(1, 1, false);
  const V er = L::splat(T(1)) + r * detail::horner(kC, r);
  const typename L::IV k1 = k / L::isplat(2);
  const V e = (er * detail::pow2<V>(k1)) * detail::pow2<V>(k - k1);
  return x < lo ? L::splat(T(0))
                : (x > hi ? L::splat(std::numeric_limits<T>::infinity()) : (x == x ? e : x));
}

// Natural logarithm: x = m 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh((m-1)/(m+1))
// by its odd series; m and e from x's bits (a subnormal x scaled up exactly first). log(0) =
// -inf, log(x < 0) = NaN, log(+inf) = +inf.
template <typename V>
V log(V x) {
  using L = detail::Lane<V>;
  using T = typename L::T;
  using IV = typename L::IV;
  using C = detail::Constants<T>;
  constexpr bool kFloat = sizeof(T) == 4;
  constexpr int kMantissa = kFloat ? 23 : 52;
  constexpr int kScale = kFloat ? 24 : 54;  // 2^kScale takes a subnormal to a normal number
  const V zero = L::splat(T(0));
  const auto tiny = x < L::splat(std::numeric_limits<T>::min());
  const V xs = tiny ? x * L::splat(kFloat ? T(16777216.0) : T(18014398509481984.0)) : x;
  const IV b = L::bits(xs);
  const IV biased = (b >> kMantissa) & L::isplat(kFloat ? 0xff : 0x7ff);
  // frexp: m in [0.5, 1), x = m 2^e.
  IV e = biased - L::isplat(kFloat ? 126 : 1022) - (tiny ? L::isplat(kScale) : L::isplat(0));
  const IV mant_mask =
      L::isplat(static_cast<typename L::I>(kFloat ? 0x007fffffLL : 0x000fffffffffffffLL));
  V m = L::from_bits((b & mant_mask) | L::bits(L::splat(T(0.5))));
  const auto low = m < L::splat(T(0.70710678118654752440));
  m = low ? m * L::splat(T(2)) : m;
  e = e - (low ? L::isplat(1) : L::isplat(0));
  const V s = (m - L::splat(T(1))) / (m + L::splat(T(1)));
  const V s2 = s * s;
  constexpr int kN = C::kLogTerms;
  static constexpr detail::Coefficients<T, kN> kC = [] {
    detail::Coefficients<T, kN> c{};
    for (int i = 0; i < kN; ++i)
      c.c[i] = T(1) / T(2 * i + 3);  // s^3/3, s^5/5, ...
    return c;
  }();
  const V log_m = L::splat(T(2)) * (s + s * s2 * detail::horner(kC, s2));
  const V ef = L::to_real(e);
  const V v = ef * L::splat(C::kLn2Hi) + (ef * L::splat(C::kLn2Lo) + log_m);
  const V inf = L::splat(std::numeric_limits<T>::infinity());
  const V nan = L::splat(std::numeric_limits<T>::quiet_NaN());
  return ((x != x) | (x < zero)) ? nan : (x == zero ? -inf : (x == inf ? inf : v));
}

// IEEE 754 requires the correctly rounded result: the same everywhere.
template <typename V>
V sqrt(V x) {
  return detail::Lane<V>::sqrt(x);
}

}  // namespace bbip::detmath
