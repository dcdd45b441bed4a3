#include "bbip/detmath.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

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

}  // namespace
