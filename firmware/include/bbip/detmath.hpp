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

// P(x) = c0 + x (c1 + x (c2 + ...)), Horner from the highest term (a fixed operation order).
template <typename T, int N>
T horner(const Coefficients<T, N>& k, T x) {
  T acc = T(0);
  for (int i = N - 1; i >= 0; --i)
    acc = k.c[i] + x * acc;
  return acc;
}

// sin(r) for |r| <= pi/4: r + r^3 * P(r^2).
template <typename T>
T sin_kernel(T r) {
  constexpr int kN = Constants<T>::kSinTerms;
  static constexpr Coefficients<T, kN> kC = taylor_coefficients<T, kN>(3, 2, true);
  const T r2 = r * r;
  return r + (r * r2) * horner(kC, r2);
}

// cos(r) for |r| <= pi/4: 1 + r^2 * P(r^2).
template <typename T>
T cos_kernel(T r) {
  constexpr int kN = Constants<T>::kCosTerms;
  static constexpr Coefficients<T, kN> kC = taylor_coefficients<T, kN>(2, 2, true);
  const T r2 = r * r;
  return T(1) + r2 * horner(kC, r2);
}

template <typename T>
bool finite(T x) {
  return x == x && x - x == T(0);
}

// floor of |v| < 2^23 (float) or 2^31 (double) as an int, with the same work for every v: the
// truncation, one down when it was above v.
template <typename T>
int floor_small(T v) {
  const int t = static_cast<int>(v);
  return t - (static_cast<T>(t) > v ? 1 : 0);
}

// 2^n as a T from its bits, for n in the normal range (-126..127 float, -1022..1023 double).
template <typename T>
T pow2(int n);
template <>
inline float pow2<float>(int n) {
  return std::bit_cast<float>(static_cast<std::uint32_t>(n + 127) << 23);
}
template <>
inline double pow2<double>(int n) {
  return std::bit_cast<double>(static_cast<std::uint64_t>(n + 1023) << 52);
}

// x = k * pi/2 + r with |r| <= ~pi/4; returns k mod 4 in quadrant.
template <typename T>
T reduce_half_pi(T x, int& quadrant) {
  using C = Constants<T>;
  const T k = std::floor(x * C::kTwoOverPi + T(0.5));
  const T r = ((x - k * C::kPio2Hi) - k * C::kPio2Mid) - k * C::kPio2Lo;
  // k is integral (exact in T on the documented domain); k mod 4 picks the quadrant.
  const T k4 = k - T(4) * std::floor(k * T(0.25));
  quadrant = static_cast<int>(k4);
  return r;
}

}  // namespace detail

namespace detail {
// sin of k pi/2 + r by quadrant: sin r, cos r, -sin r, -cos r.
template <typename T>
T sin_by_quadrant(T r, int quadrant) {
  switch (quadrant & 3) {
    case 0:
      return sin_kernel(r);
    case 1:
      return cos_kernel(r);
    case 2:
      return -sin_kernel(r);
    default:
      return -cos_kernel(r);
  }
}
}  // namespace detail

template <typename T>
T sin(T x) {
  if (!detail::finite(x)) return std::numeric_limits<T>::quiet_NaN();
  int q = 0;
  const T r = detail::reduce_half_pi(x, q);
  return detail::sin_by_quadrant(r, q);
}

// cos x = sin(x + pi/2): the same reduced argument, one quadrant on.
template <typename T>
T cos(T x) {
  if (!detail::finite(x)) return std::numeric_limits<T>::quiet_NaN();
  int q = 0;
  const T r = detail::reduce_half_pi(x, q);
  return detail::sin_by_quadrant(r, q + 1);
}

// exp does the same work for every finite argument (constant work per tick, docs/performance.md):
// the argument is clamped into the representable range, the whole evaluation runs, and only then
// is an argument beyond the range given 0 or +inf. 2^k is applied as two exact powers of two
// (k/2 and the rest), so the result is e_r 2^k rounded once, as ldexp gives it (IEEE 754), and
// subnormal results round the same on every target.
template <typename T>
T exp(T x) {
  using C = detail::Constants<T>;
  if (!(x == x)) return x;
  const T xc =
      x < C::kExpUnderflow ? C::kExpUnderflow : (x > C::kExpOverflow ? C::kExpOverflow : x);
  const int k = detail::floor_small(xc * C::kInvLn2 + T(0.5));
  const T kf = static_cast<T>(k);
  const T r = (xc - kf * C::kLn2Hi) - kf * C::kLn2Lo;
  static constexpr detail::Coefficients<T, C::kExpTerms> kC =
      detail::taylor_coefficients<T, C::kExpTerms>(1, 1, false);
  const T er = T(1) + r * detail::horner(kC, r);
  const int k1 = k / 2;
  const T e = (er * detail::pow2<T>(k1)) * detail::pow2<T>(k - k1);
  return x < C::kExpUnderflow ? T(0)
                              : (x > C::kExpOverflow ? std::numeric_limits<T>::infinity() : e);
}

// Natural logarithm: x = m 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh((m-1)/(m+1))
// by its odd series. log(0) = -inf, log(x < 0) = NaN, log(+inf) = +inf.
template <typename T>
T log(T x) {
  if (!(x == x) || x < T(0)) return std::numeric_limits<T>::quiet_NaN();
  if (x == T(0)) return -std::numeric_limits<T>::infinity();
  if (x == std::numeric_limits<T>::infinity()) return x;
  using C = detail::Constants<T>;
  int e = 0;
  T m = std::frexp(x, &e);  // m in [0.5, 1), exact
  if (m < T(0.70710678118654752440)) {
    m = m * T(2);
    e -= 1;
  }
  const T s = (m - T(1)) / (m + T(1));
  const T s2 = s * s;
  constexpr int kN = C::kLogTerms;
  static constexpr detail::Coefficients<T, kN> kC = [] {
    detail::Coefficients<T, kN> c{};
    for (int i = 0; i < kN; ++i)
      c.c[i] = T(1) / T(2 * i + 3);  // s^3/3, s^5/5, ...
    return c;
  }();
  const T log_m = T(2) * (s + s * s2 * detail::horner(kC, s2));
  const T ef = static_cast<T>(e);
  return ef * C::kLn2Hi + (ef * C::kLn2Lo + log_m);
}

template <typename T>
T sqrt(T x) {
  return std::sqrt(x);  // IEEE 754 requires the correctly rounded result: the same everywhere
}

}  // namespace bbip::detmath
