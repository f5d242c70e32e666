#pragma once
// Branch-free elementary functions that GCC can vectorise inside `#pragma omp simd` loops.
// Why hand-rolled: glibc's vector math (libmvec) is only used under -ffast-math, which this
// project forbids (bitwise determinism, IEEE semantics), so std::exp / std::cbrt in a simd loop
// would block vectorisation of the whole element kernel. Both functions are deterministic
// (same bits for the same input on every thread and code path) and accurate to a few ulp,
// which is all the model needs: they enter only smooth constitutive/growth expressions.
// always_inline: the AVX2 kernel build is compiled with other optimisation options
// (solver.cpp), and GCC does not inline a plain inline function across differing options,
// which leaves the call in the loop and the loop scalar.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "kernels/types.hpp"

namespace cf {

/// exp(x) for x in [-700, 700] (clamped outside), relative error < 1e-15.
/// Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, degree-13 Taylor polynomial for e^r,
/// 2^n built from the exponent bits.
CF_SIMD_INLINE real_t exp_vec(real_t x) {
  x = x < -700.0 ? -700.0 : (x > 700.0 ? 700.0 : x);
  constexpr real_t kLog2e = 1.4426950408889634074;
  constexpr real_t kLn2Hi = 6.93147180369123816490e-01;
  constexpr real_t kLn2Lo = 1.90821492927058770002e-10;
  constexpr real_t kShift = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const real_t kd = x * kLog2e + kShift;
  const real_t nf = kd - kShift;
  const real_t r = (x - nf * kLn2Hi) - nf * kLn2Lo;
  real_t p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // The low mantissa bits of kd hold n (two's complement); kShift's low 12 bits are 0, so
  // (bits(kd) + 1023) << 52 is the biased exponent of 2^n (n in [-1010, 1010]). Integer adds
  // and shifts only: vectorisable without AVX-512DQ conversions.
  std::uint64_t kbits;
  std::memcpy(&kbits, &kd, sizeof kbits);
  const std::uint64_t bits = (kbits + 1023) << 52;
  real_t scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

/// The 5 Newton steps of inv_cbrt_vec on y^-3 = x from the guess y.
CF_SIMD_INLINE real_t inv_cbrt_newton(real_t x, real_t y) {
  constexpr real_t kThird = 1.0 / 3.0;
  // written out: an inner loop would stop the vectoriser ("control flow in loop")
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  y = y * (4.0 - x * y * y * y) * kThird;
  return y;
}

/// The magic constant of the x^-1/3 guess: bits(x^-1/3) ~ 4/3 * bits(1.0) - bits(x)/3, with
/// 4/3 * 0x3FF0000000000000 rounded to this integer.
inline constexpr std::uint64_t kInvCbrtMagic = 0x553EF0FF289DD796ULL;

/// x^(-1/3) for finite x > 0 (normal range), relative error ~1 ulp.
/// Initial guess from the exponent bits (error < 10%), then 5 Newton steps on y^-3 = x,
/// y <- y (4 - x y^3) / 3, which converge quadratically and need no division.
/// The division of the bits by 3 goes through double (int64 -> double, * 1/3, truncation back
/// to int64): one instruction each way on scalar x86-64, AVX-512DQ and NEON. AVX2 has neither
/// conversion; inv_cbrt_vec_avx2 computes the same guess without them.
CF_SIMD_INLINE real_t inv_cbrt_vec(real_t x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // (signed conversions: bits of a positive double are < 2^63)
  bits = kInvCbrtMagic - static_cast<std::uint64_t>(static_cast<std::int64_t>(
                             static_cast<real_t>(static_cast<std::int64_t>(bits)) * (1.0 / 3.0)));
  real_t y;
  std::memcpy(&y, &bits, sizeof y);
  return inv_cbrt_newton(x, y);
}

/// The bits of a double and back (functions, not lambdas: a lambda is not reliably inlined
/// before the vectoriser runs).
CF_SIMD_INLINE std::uint64_t as_bits(real_t d) {
  std::uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
CF_SIMD_INLINE real_t as_real(std::uint64_t u) {
  real_t d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

/// Bit-for-bit inv_cbrt_vec for finite x > 0 (tested on every exponent and random mantissas),
/// with both int64 <-> double conversions of the guess done exactly in double arithmetic and
/// 64-bit integer lane operations, which AVX2 has (GCC cannot vectorise the conversions for
/// AVX2 and leaves the whole force loop scalar). std::trunc needs SSE4.1 (roundpd) to stay
/// inline: for the AVX2 kernel build only.
///  * int64 -> double, round to nearest (what cvtsi2sd does): with b = hi 2^32 + lo,
///    (bits(2^84 + hi 2^32) - (2^84 + 2^52)) is hi 2^32 - 2^52 exactly, adding the exact
///    2^52 + lo rounds once, to the correctly rounded b (the classic uint64 -> double sequence).
///  * double -> int64, truncation, for 0 <= d < 2^63: t = trunc(d) is an integer with at most 53
///    significant bits; h = trunc(t 2^-32) < 2^31 and l = t - h 2^32 in [0, 2^32) are exact
///    integers, and each v < 2^52 is read off as bits(v + 2^52) - bits(2^52).
CF_SIMD_INLINE real_t inv_cbrt_vec_avx2(real_t x) {
  constexpr real_t k2p52 = 4503599627370496.0;  // 2^52
  constexpr std::uint64_t kBits2p52 = 0x4330000000000000ULL, kBits2p84 = 0x4530000000000000ULL;
  const std::uint64_t b = as_bits(x);
  const real_t hi = as_real((b >> 32) | kBits2p84) - 0x1.00000001p+84;  // - (2^84 + 2^52)
  const real_t bd = hi + as_real((b & 0xFFFFFFFFULL) | kBits2p52);
  const real_t t = std::trunc(bd * (1.0 / 3.0));
  const real_t th = std::trunc(t * (1.0 / 4294967296.0));  // 2^-32
  const real_t tl = t - th * 4294967296.0;
  const std::uint64_t q = ((as_bits(th + k2p52) - kBits2p52) << 32) + (as_bits(tl + k2p52) - kBits2p52);
  return inv_cbrt_newton(x, as_real(kInvCbrtMagic - q));
}

}  // namespace cf
