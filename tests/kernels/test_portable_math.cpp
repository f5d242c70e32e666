// portable_cbrt (kernels/portable_math.hpp): accuracy against the long double cbrtl (x87
// 64-bit mantissa on x86-64, IEEE quad on aarch64), exact cases, and fixed bits that every
// platform must reproduce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "kernels/portable_math.hpp"

namespace cf {
namespace {

std::int64_t bits(double d) {
  std::int64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
double from_bits(std::uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

TEST(PortableMath, CbrtWithinOneUlpOfLongDoubleOverTheWholeExponentRange) {
  // random bit patterns (every exponent, subnormals included) and values near 1 (where J and
  // the stretches of the solver live); both signs
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> near1(0.01, 10.0);
  long n = 0, off = 0;
  std::int64_t worst = 0;
  for (int i = 0; i < 1000000; ++i) {
    double x;
    if (i % 2 == 0) {
      const std::uint64_t b = rng() & 0x7FFFFFFFFFFFFFFFULL;
      if ((b >> 52) == 0x7FF) continue;  // inf/NaN: below
      x = from_bits(b);
    } else {
      x = near1(rng);
    }
    if (i % 4 < 2) x = -x;
    const double ref = static_cast<double>(std::cbrt(static_cast<long double>(x)));
    const double y = portable_cbrt(x);
    const std::int64_t d = std::abs(bits(y) - bits(ref));
    worst = std::max(worst, d);
    off += d != 0;
    ++n;
  }
  EXPECT_LE(worst, 1) << "max ulp distance to cbrtl over " << n << " inputs";
  // the reference is itself rounded twice (long double, then double): a few in 10^4 may differ
  EXPECT_LT(off, n / 1000) << off << " of " << n << " differ from cbrtl rounded to double";
}

TEST(PortableMath, CbrtIsExactOnPerfectCubesAndPowersOfTwo) {
  long bad = 0;
  for (std::int64_t k = 1; k <= 208063; ++k) {  // k^3 < 2^53: exactly representable
    const double c = static_cast<double>(k * k * k);
    if (portable_cbrt(c) != static_cast<double>(k)) ++bad;
    if (portable_cbrt(-c) != -static_cast<double>(k)) ++bad;
  }
  EXPECT_EQ(bad, 0);
  for (int k = -358; k <= 341; ++k)  // 2^(3k) over every exponent, subnormals included
    EXPECT_EQ(portable_cbrt(std::ldexp(1.0, 3 * k)), std::ldexp(1.0, k)) << k;
  EXPECT_EQ(portable_cbrt(0.125), 0.5);
  EXPECT_EQ(portable_cbrt(1e-300), 1e-100);
}

TEST(PortableMath, CbrtSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(portable_cbrt(inf), inf);
  EXPECT_EQ(portable_cbrt(-inf), -inf);
  EXPECT_TRUE(std::isnan(portable_cbrt(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(bits(portable_cbrt(0.0)), bits(0.0));
  EXPECT_EQ(bits(portable_cbrt(-0.0)), bits(-0.0));
  // extremes of the range: the smallest subnormal, the largest double
  EXPECT_EQ(portable_cbrt(std::numeric_limits<double>::denorm_min()), std::ldexp(1.0, -358));
  const double big = portable_cbrt(std::numeric_limits<double>::max());
  EXPECT_TRUE(std::isfinite(big));
  EXPECT_NEAR(big / 5.643803094122362e102, 1.0, 1e-15);
}

TEST(PortableMath, CbrtGivesTheSameBitsOnEveryPlatform) {
  // FNV-1a over the bits of 2^17 results; the constant comes from x86-64 and is checked on
  // aarch64 by scripts/test-aarch64.sh
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(1e-3, 1e3);
  std::uint64_t h = 1469598103934665603ULL;
  for (int i = 0; i < (1 << 17); ++i) {
    const double x = i % 2 ? u(rng) : from_bits(rng() & 0x7FEFFFFFFFFFFFFFULL);
    const std::int64_t b = bits(portable_cbrt(x));
    for (int k = 0; k < 8; ++k) h = (h ^ ((static_cast<std::uint64_t>(b) >> (8 * k)) & 0xFFU)) * 1099511628211ULL;
  }
  EXPECT_EQ(h, 0x326ea792962e2300ULL) << std::hex << h;
}

}  // namespace
}  // namespace cf
