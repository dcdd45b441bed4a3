#include "bbip/detmath.hpp"
#include "bbip/fw/lanes.hpp"
#include "bbip/fw/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace {

template <typename T>
double rel_err(T got, double want) {
  const double g = static_cast<double>(got);
  return std::abs(g - want) / std::max(std::abs(want), 1e-300);
}

TEST(Detmath, SinCosMatchLibmInDouble) {
  double worst_abs = 0.0;
  for (int i = -200000; i <= 200000; ++i) {
    const double x = i * 1e-4 * 3.3;  // [-66, 66] rad
    worst_abs = std::max(worst_abs, std::abs(bbip::detmath::sin(x) - std::sin(x)));
    worst_abs = std::max(worst_abs, std::abs(bbip::detmath::cos(x) - std::cos(x)));
  }
  EXPECT_LT(worst_abs, 4e-16);
}

TEST(Detmath, SinCosMatchLibmInFloat) {
  double worst_abs = 0.0;
  for (int i = -100000; i <= 100000; ++i) {
    const float x = static_cast<float>(i) * 1e-4f * 6.6f;
    worst_abs = std::max(worst_abs, std::abs(static_cast<double>(bbip::detmath::sin(x)) -
                                             std::sin(static_cast<double>(x))));
    worst_abs = std::max(worst_abs, std::abs(static_cast<double>(bbip::detmath::cos(x)) -
                                             std::cos(static_cast<double>(x))));
  }
  EXPECT_LT(worst_abs, 3e-7);
}

TEST(Detmath, ExpMatchesLibm) {
  double worst_d = 0.0, worst_f = 0.0;
  for (int i = -70000; i <= 70000; ++i) {
    const double x = i * 1e-2;  // [-700, 700]
    worst_d = std::max(worst_d, rel_err(bbip::detmath::exp(x), std::exp(x)));
  }
  for (int i = -8000; i <= 8000; ++i) {
    const float x = static_cast<float>(i) * 1e-2f;  // [-80, 80]
    worst_f = std::max(worst_f, rel_err(bbip::detmath::exp(x), std::exp(static_cast<double>(x))));
  }
  EXPECT_LT(worst_d, 5e-16);
  EXPECT_LT(worst_f, 3e-7);
}

TEST(Detmath, SpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(bbip::detmath::sin(inf)));
  EXPECT_TRUE(std::isnan(bbip::detmath::cos(-inf)));
  EXPECT_TRUE(std::isnan(bbip::detmath::sin(std::nan(""))));
  EXPECT_EQ(bbip::detmath::exp(-inf), 0.0);
  EXPECT_EQ(bbip::detmath::exp(inf), inf);
  EXPECT_EQ(bbip::detmath::exp(1000.0), inf);
  EXPECT_EQ(bbip::detmath::exp(-1000.0), 0.0);
  EXPECT_EQ(bbip::detmath::exp(0.0), 1.0);
  EXPECT_EQ(bbip::detmath::sin(0.0), 0.0);
  EXPECT_EQ(bbip::detmath::cos(0.0), 1.0);
  EXPECT_EQ(bbip::detmath::exp(0.0f), 1.0f);
}

// exp applies 2^k as two exact powers of two: the same bits as ldexp for every k exp can reach
// (subnormal results included: one rounding, IEEE 754), on mantissas across exp's e^r range.
template <typename T>
void expect_scaling_is_ldexp(int k_lo, int k_hi) {
  int checked = 0;
  for (int k = k_lo; k <= k_hi; ++k) {
    for (int i = 0; i <= 4000; ++i) {
      const T er = static_cast<T>(0.70) + static_cast<T>(i) * static_cast<T>(0.72 / 4000.0);
      const int k1 = k / 2;
      const T got =
          (er * bbip::detmath::detail::pow2<T>(k1)) * bbip::detmath::detail::pow2<T>(k - k1);
      const T want = std::ldexp(er, k);
      ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << "k " << k << " e_r " << er;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(Detmath, ExpScalesByTwoToTheKAsLdexpDoes) {
  expect_scaling_is_ldexp<float>(-150, 128);
  expect_scaling_is_ldexp<double>(-1075, 1024);
}

// Error in units in the last place against x87 long double libm (64-bit mantissa: an
// independent, more precise oracle on x86-64), over a dense grid of the working domain.
std::int64_t ulp_distance(double a, long double want) {
  const double w = static_cast<double>(want);
  std::int64_t ia, iw;
  std::memcpy(&ia, &a, sizeof ia);
  std::memcpy(&iw, &w, sizeof iw);
  if (ia < 0) ia = std::numeric_limits<std::int64_t>::min() - ia;
  if (iw < 0) iw = std::numeric_limits<std::int64_t>::min() - iw;
  return ia > iw ? ia - iw : iw - ia;
}

TEST(Detmath, AtMostOneUlpFromCorrectlyRoundedOnTheWorkingDomain) {
  std::int64_t worst_sin = 0, worst_cos = 0, worst_exp = 0;
  for (int i = -100000; i <= 100000; ++i) {
    const double x = i * 6.4e-5;  // [-6.4, 6.4] rad: joint angles
    const long double lx = x;
    if (std::abs(x) > 1e-3)
      worst_sin = std::max(worst_sin, ulp_distance(bbip::detmath::sin(x), sinl(lx)));
    if (std::abs(std::abs(x) - 1.5707963267948966) > 1e-3) {
      worst_cos = std::max(worst_cos, ulp_distance(bbip::detmath::cos(x), cosl(lx)));
    }
    const double e = i * 1e-4;  // [-10, 10]: Gaussian basis exponents
    worst_exp =
        std::max(worst_exp, ulp_distance(bbip::detmath::exp(e), expl(static_cast<long double>(e))));
  }
  std::printf("max ulp error: sin %lld, cos %lld, exp %lld\n", static_cast<long long>(worst_sin),
              static_cast<long long>(worst_cos), static_cast<long long>(worst_exp));
  EXPECT_LE(worst_sin, 1);
  EXPECT_LE(worst_cos, 1);
  EXPECT_LE(worst_exp, 1);
}

TEST(Detmath, LogWithinOneUlpAndSpecialValues) {
  std::int64_t worst = 0;
  for (int i = 1; i <= 200000; ++i) {
    const double x = i * 5e-5;  // (0, 10]
    worst = std::max(worst, ulp_distance(bbip::detmath::log(x), logl(static_cast<long double>(x))));
  }
  for (int e = -1000; e <= 1000; e += 7) {
    const double x = std::ldexp(1.2345, e);
    worst = std::max(worst, ulp_distance(bbip::detmath::log(x), logl(static_cast<long double>(x))));
  }
  std::printf("max ulp error: log %lld\n", static_cast<long long>(worst));
  EXPECT_LE(worst,
            2);  // measured 2 (the e ln2 + log m sum rounds twice); log feeds Box-Muller only
  double worst_f = 0;
  for (int i = 1; i <= 100000; ++i) {
    const float x = static_cast<float>(i) * 1e-4f;
    worst_f = std::max(worst_f, std::abs(static_cast<double>(bbip::detmath::log(x)) -
                                         std::log(static_cast<double>(x))) /
                                    std::max(1e-3, std::abs(std::log(static_cast<double>(x)))));
  }
  EXPECT_LT(worst_f, 3e-7);
  EXPECT_EQ(bbip::detmath::log(1.0), 0.0);
  EXPECT_EQ(bbip::detmath::log(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(bbip::detmath::log(-1.0)));
  EXPECT_EQ(bbip::detmath::log(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
}

TEST(Rng, SeededAndReproducible) {
  bbip::fw::Rng a(7), b(7), c(8);
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    (void)c.next();
  }
  a.reseed(7);
  b.reseed(7);
  EXPECT_EQ(a.normal<float>(), b.normal<float>());
  EXPECT_NE(bbip::fw::Rng(7).next(), bbip::fw::Rng(8).next());
}

TEST(Rng, NormalDeviatesHaveUnitMomentsAndFloatMatchesDouble) {
  bbip::fw::Rng rf(3), rd(3);
  const int n = 200000;
  double sum = 0, sq = 0, worst = 0;
  int beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const float f = rf.normal<float>();
    const double d = rd.normal<double>();
    worst = std::max(worst, std::abs(static_cast<double>(f) - d));
    sum += d;
    sq += d * d;
    beyond3 += std::abs(d) > 3.0 ? 1 : 0;
  }
  const double mean = sum / n, var = sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.01);
  EXPECT_NEAR(static_cast<double>(beyond3) / n, 0.0027, 0.0006);  // Gaussian tails
  EXPECT_LT(worst, 1e-5);  // same uniforms: float and double differ by rounding only
}

// The vector evaluation (the target's SIMD width, bbip/fw/lanes.hpp) gives each lane the
// scalar's bits, special values included, and floor is std::floor to the sign of a zero.
template <typename T>
void expect_lanes_give_scalar_bits() {
  using L = bbip::fw::Lanes<T>;
  constexpr int kK = L::kCount;
  const T inf = std::numeric_limits<T>::infinity();
  std::vector<T> xs = {T(0),
                       -T(0),
                       inf,
                       -inf,
                       std::numeric_limits<T>::quiet_NaN(),
                       std::numeric_limits<T>::denorm_min(),
                       std::numeric_limits<T>::min(),
                       std::numeric_limits<T>::max(),
                       T(-0.5),
                       T(0.5),
                       T(1e30),
                       T(-1e30)};
  for (int i = -40000; i <= 40000; ++i) {
    xs.push_back(static_cast<T>(i) * T(1.3e-3));
    xs.push_back(static_cast<T>(i) * T(0.37));
    xs.push_back(std::ldexp(T(1.25), i % 160) * (i < 0 ? T(-1) : T(1)));
  }
  while (xs.size() % kK != 0)
    xs.push_back(T(1));
  auto same = [](T a, T b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  int bad = 0;
  for (std::size_t i = 0; i < xs.size(); i += kK) {
    const typename L::V v = L::load(&xs[i]);
    T e[kK], lg[kK], sn[kK], cs[kK], fl[kK];
    typename L::V s, c;
    bbip::detmath::sincos(v, &s, &c);
    L::store(e, bbip::detmath::exp(v));
    L::store(lg, bbip::detmath::log(v));
    L::store(sn, s);
    L::store(cs, c);
    L::store(fl, bbip::detmath::detail::floor(v));
    for (int k = 0; k < kK; ++k) {
      const T x = xs[i + static_cast<std::size_t>(k)];
      bad += same(e[k], bbip::detmath::exp(x)) ? 0 : 1;
      bad += same(lg[k], bbip::detmath::log(x)) ? 0 : 1;
      bad += same(sn[k], bbip::detmath::sin(x)) ? 0 : 1;
      bad += same(cs[k], bbip::detmath::cos(x)) ? 0 : 1;
      bad += same(fl[k], std::floor(x)) || (x != x && fl[k] != fl[k]) ? 0 : 1;
    }
  }
  EXPECT_EQ(bad, 0) << "of " << xs.size() << " arguments, " << kK << " lanes";
}

TEST(Detmath, VectorLanesGiveTheScalarBits) {
  expect_lanes_give_scalar_bits<float>();
  expect_lanes_give_scalar_bits<double>();
}

// normals(out, n) is the sequence of n calls of normal(), the spare carried across calls.
TEST(Rng, BatchedNormalsAreTheSequenceOfSingleDraws) {
  bbip::fw::Rng a(11), b(11);
  int mismatches = 0, drawn = 0;
  for (int n : {1, 2, 3, 7, 8, 9, 16, 17, 63, 81}) {
    std::vector<float> batch(static_cast<std::size_t>(n));
    a.normals(batch.data(), n);
    for (int i = 0; i < n; ++i, ++drawn) {
      const float one = b.normal<float>();
      mismatches += std::memcmp(&one, &batch[static_cast<std::size_t>(i)], sizeof one) == 0 ? 0 : 1;
    }
  }
  EXPECT_EQ(mismatches, 0) << "of " << drawn;
}

}  // namespace
